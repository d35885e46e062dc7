#pragma once

// gRPC adapter for the OCU-facing API (designate.v1.Orchestrator): the Designate pipeline of SPEC
// steps 1-10 over the three peer services (designation.cc), frames relayed from the gateway, Stop
// and Resume for anyone, one controlling OCU for the arm, and the SQLite audit log.
//
// The session (robot description, the arm loaded into kinematics, the workspace, and a joint
// history fed by the gateway's state stream) is set up on first use and again after a peer
// failure, so peers may start in any order.

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "absl/base/thread_annotations.h"
#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "designate/v1/kinematics.grpc.pb.h"
#include "designate/v1/orchestrator.grpc.pb.h"
#include "designate/v1/perception.grpc.pb.h"
#include "libs/common/mutex.h"
#include "libs/orchestration/arm_lease.h"
#include "libs/orchestration/designation.h"
#include "libs/orchestration/session_keeper.h"
#include "libs/robot_model/transform_buffer.h"
#include "services/chassis/peer_channels.h"
#include "services/chassis/server.h"
#include "services/chassis/stream_limiter.h"
#include "services/orchestrator/audit_log.h"
#include "services/orchestrator/watch_hub.h"

namespace designate::orchestrator_service {

struct OrchestratorSettings {
  std::string audit_db;  // empty: designations.db in the state directory (DefaultStateDir()).
  double call_timeout_s = 10.0;  // every internal unary call.
  double scan_timeout_s = 120.0;
  orchestration::DesignationOptions pipeline;  // standoff, reuse, planning budget, IK retries.
};

/// Where the orchestrator keeps its state (the audit database) when the config names no path:
/// $DESIGNATE_STATE_DIR, else $XDG_STATE_HOME/designate, else $HOME/.local/state/designate, else
/// /var/lib/designate. Never the working directory, so running from a checkout writes nothing
/// into the source tree.
std::string DefaultStateDir();

/// What the session knows about the robot.
struct Session {
  v1::RobotDescription description;
  std::vector<orchestration::RangeSensorInfo> sensors;  // from the description's devices.
  std::optional<orchestration::MobileBaseInfo> base;    // from the description's base.
  v1::Workspace workspace;
  std::unique_ptr<robot_model::TransformBuffer> history;
};

/// Who is asking: the subject of the client's verified certificate when the call came over mutual
/// TLS (a client cannot claim another identity then), else `claimed` (the request's client_id),
/// else the peer address.
std::string ClientOf(const grpc::ServerContext& context, const std::string& claimed);

/// A Designate request's client_id and camera_id: short printable text (proto/wire/limits.h).
absl::Status CheckRequestText(const v1::DesignateRequest& request);

/// Streams (StreamFrames and Designate) open at once, per client and in all.
inline constexpr size_t kMaxStreamsPerClient = 8, kMaxStreams = 32;

/// ListDesignations answers at most this many records (each holds its request and result).
inline constexpr uint32_t kMaxListedDesignations = 1000;

class OrchestratorService final : public v1::Orchestrator::Service {
 public:
  /// `peers` must outlive the service.
  OrchestratorService(const chassis::PeerChannels* peers, OrchestratorSettings settings,
                      std::unique_ptr<AuditLog> audit);
  ~OrchestratorService() override;

  /// Ends the robot-state follower thread and refuses new sessions: the server calls it before it
  /// stops (NamedService::before_shutdown), while the gateway channel still works.
  void StopBackgroundWork();

  grpc::Status ListCameras(grpc::ServerContext*, const v1::ListCamerasRequest*,
                           v1::ListCamerasResponse*) override;
  grpc::Status GetFrame(grpc::ServerContext*, const v1::GetFrameRequest*, v1::Frame*) override;
  grpc::Status StreamFrames(grpc::ServerContext*, const v1::StreamFramesRequest*,
                            grpc::ServerWriter<v1::Frame>*) override;
  grpc::Status Designate(grpc::ServerContext*, const v1::DesignateRequest*,
                         grpc::ServerWriter<v1::DesignateEvent>*) override;
  grpc::Status Stop(grpc::ServerContext*, const v1::StopRequest*, v1::StopResponse*) override;
  grpc::Status Resume(grpc::ServerContext*, const v1::OrchestratorResumeRequest*,
                      v1::OrchestratorResumeResponse*) override;
  grpc::Status GetDiagnostics(grpc::ServerContext*, const v1::GetDiagnosticsRequest*,
                              v1::GetDiagnosticsResponse*) override;
  grpc::Status ListDesignations(grpc::ServerContext*, const v1::ListDesignationsRequest*,
                                v1::ListDesignationsResponse*) override;
  grpc::Status GetReachView(grpc::ServerContext*, const v1::GetReachViewRequest*,
                            v1::ReachView*) override;
  grpc::Status WatchDesignations(grpc::ServerContext*, const v1::WatchDesignationsRequest*,
                                 grpc::ServerWriter<v1::WatchEvent>*) override;
  grpc::Status GetActivity(grpc::ServerContext*, const v1::GetActivityRequest*,
                           v1::Activity*) override;

  // Peer stubs (UNAVAILABLE naming the peer when it has no channel).
  absl::StatusOr<std::unique_ptr<v1::HardwareGateway::Stub>> Gateway() const;
  absl::StatusOr<std::unique_ptr<v1::Perception::Stub>> Perception() const;
  absl::StatusOr<std::unique_ptr<v1::Kinematics::Stub>> Kinematics() const;
  /// Whether kinematics still has the session's arm loaded (false after it restarted).
  absl::StatusOr<bool> KinematicsHoldsTheArm(const Session& session) const;
  const OrchestratorSettings& settings() const { return settings_; }

  /// Gives peers that are not connected (one just restarted, say) up to `patience` to connect,
  /// so a designation right after a peer comes back finds it; a peer still down fails fast after.
  void WaitForPeers(std::chrono::milliseconds patience) const;

  /// The session, set up now if it is not (or was dropped after a peer failure); when it is kept
  /// and when it starts again is SessionKeeper's policy (libs/orchestration/session_keeper.h).
  absl::StatusOr<std::shared_ptr<Session>> GetSession() { return sessions_.Get(); }
  void DropSession() { sessions_.Drop(); }

 private:
  absl::Status StartSession(Session* session);
  void AddOwnDiagnostics(v1::GetDiagnosticsResponse* response) const;
  orchestration::SessionKeeper<Session>::Hooks SessionHooks();
  /// The content hash of the gateway's robot description now.
  absl::StatusOr<std::string> GatewayDescriptionHash() const;
  /// The session's robot and the peers as the pipeline's ports, for one call.
  struct Connection {
    std::shared_ptr<Session> session;
    std::unique_ptr<v1::HardwareGateway::Stub> gateway;
    std::unique_ptr<v1::Perception::Stub> perception;
    std::unique_ptr<v1::Kinematics::Stub> kinematics;
    std::unique_ptr<orchestration::Devices> devices;
    std::unique_ptr<orchestration::Perception> perceiver;
    std::unique_ptr<orchestration::Kinematics> solver;
    orchestration::RobotContext robot;
    orchestration::DesignationPorts ports() const {
      return {.devices = devices.get(), .perception = perceiver.get(), .kinematics = solver.get()};
    }
  };
  /// Waits briefly for peers, sets up the session if need be, and connects. The session's and
  /// the map's errors carry `prefix` (the stage, for a designation).
  absl::StatusOr<Connection> Connect(const std::string& prefix);
  /// One designation through the pipeline; fills `result` as far as it gets.
  absl::Status RunPipeline(grpc::ServerContext* context, const v1::DesignateRequest& request,
                           grpc::ServerWriter<v1::DesignateEvent>* writer,
                           v1::DesignateResult* result);
  void FollowRobotState(std::shared_ptr<Session> session);
  /// (Re)starts the thread that runs FollowRobotState (not after StopBackgroundWork).
  void FollowInBackground(std::shared_ptr<Session> session) ABSL_LOCKS_EXCLUDED(follower_mutex_);

  const chassis::PeerChannels* peers_;
  OrchestratorSettings settings_;
  std::unique_ptr<AuditLog> audit_;
  std::atomic<bool> shutting_down_{false};
  Mutex follower_mutex_;
  std::thread state_thread_ ABSL_GUARDED_BY(follower_mutex_);
  std::atomic<bool> following_{false};  // the state thread is reading the gateway's stream.
  Mutex state_context_mutex_;
  grpc::ClientContext* state_context_ ABSL_GUARDED_BY(state_context_mutex_) = nullptr;
  orchestration::SweepMemory sweeps_;  // the last sweep, shared by every designation.
  std::atomic<uint64_t> counter_{0};
  // Counts Stops: a designation begun before the latest Stop is cancelled, whatever stage it is in.
  std::atomic<uint64_t> stops_{0};
  // Frame streams and designations held open at once (docs/limits.md): a client that opens many
  // is refused before it starves the others.
  chassis::StreamLimiter streams_{kMaxStreamsPerClient, kMaxStreams};
  WatchHub watchers_;  // observers of every designation (WatchDesignations).
  // Audit rows and joint states that could not be written: logged, counted, in GetDiagnostics.
  orchestration::WriteFailures write_failures_{
      [](absl::string_view kind, const absl::Status& status, int64_t count) {
        spdlog::warn("orchestrator: {} ({} so far): {}", std::string(kind), count,
                     std::string(status.message()));
      }};
  // Who may move the arm (one executing client at a time); watchers see the holder.
  orchestration::ArmLeases arm_leases_{
      [this](const std::string& holder) { watchers_.SetController(holder); }};
  orchestration::SessionKeeper<Session> sessions_{SessionHooks()};
};

/// The service from the config's `orchestrator` section. UNAVAILABLE when the audit log cannot
/// be opened.
absl::StatusOr<chassis::NamedService> BuildOrchestratorService(const YAML::Node& document,
                                                               const std::string& base_dir,
                                                               const chassis::PeerChannels* peers);

}  // namespace designate::orchestrator_service
