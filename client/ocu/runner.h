#pragma once

// designate-ocu's background work against the orchestrator: the live frame stream and one
// designation stream at a time. Each runs on its own thread and hands its results to the window
// thread through a lock, so the window never waits on the network.

#include <grpcpp/channel.h>
#include <grpcpp/client_context.h>

#include <atomic>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "designate/v1/orchestrator.grpc.pb.h"
#include "libs/common/mutex.h"

namespace designate::ocu {

/// The latest frame of one camera, kept fresh by StreamFrames; reconnects after a failure.
class FrameFeed {
 public:
  FrameFeed(std::shared_ptr<v1::Orchestrator::Stub> stub, std::string camera_id,
            double max_rate_hz);
  ~FrameFeed();
  FrameFeed(const FrameFeed&) = delete;
  FrameFeed& operator=(const FrameFeed&) = delete;

  /// The newest frame, if one has arrived since the feed started.
  std::optional<v1::Frame> Latest() const;
  /// OK while frames flow; the stream's last error otherwise.
  absl::Status status() const;
  const std::string& camera_id() const { return camera_id_; }

 private:
  void Run();

  std::shared_ptr<v1::Orchestrator::Stub> stub_;
  const std::string camera_id_;
  const double max_rate_hz_;
  mutable Mutex mutex_;
  std::optional<v1::Frame> latest_ ABSL_GUARDED_BY(mutex_);
  absl::Status status_ ABSL_GUARDED_BY(mutex_) = absl::UnavailableError("no frame yet");
  grpc::ClientContext* context_ ABSL_GUARDED_BY(mutex_) = nullptr;  // the running stream's.
  std::atomic<bool> done_{false};
  std::thread thread_;
};

/// Polls the orchestrator's GetDiagnostics every `period_s` and keeps the latest answer.
class DeviceWatch {
 public:
  DeviceWatch(std::shared_ptr<v1::Orchestrator::Stub> stub, double period_s);
  ~DeviceWatch();
  DeviceWatch(const DeviceWatch&) = delete;
  DeviceWatch& operator=(const DeviceWatch&) = delete;

  std::optional<v1::GetDiagnosticsResponse> Latest() const;

 private:
  void Run();

  std::shared_ptr<v1::Orchestrator::Stub> stub_;
  const double period_s_;
  mutable Mutex mutex_;
  std::optional<v1::GetDiagnosticsResponse> latest_ ABSL_GUARDED_BY(mutex_);
  std::atomic<bool> done_{false};
  std::thread thread_;
};

/// Asks the orchestrator for the current camera's reach view (GetReachView) every `period_s`
/// while `enabled`, and keeps the latest answer.
class ReachWatch {
 public:
  ReachWatch(std::shared_ptr<v1::Orchestrator::Stub> stub, std::string camera_id, double period_s);
  ~ReachWatch();
  ReachWatch(const ReachWatch&) = delete;
  ReachWatch& operator=(const ReachWatch&) = delete;

  /// The camera to watch (the answer for another camera is dropped).
  void SetCamera(std::string camera_id);
  /// Off: no requests, and the last answer is dropped (the robot may move meanwhile).
  void SetEnabled(bool enabled);
  std::optional<v1::ReachView> Latest() const;

 private:
  void Run();

  std::shared_ptr<v1::Orchestrator::Stub> stub_;
  const double period_s_;
  mutable Mutex mutex_;
  std::string camera_id_ ABSL_GUARDED_BY(mutex_);
  std::optional<v1::ReachView> latest_ ABSL_GUARDED_BY(mutex_);
  std::atomic<bool> enabled_{true};
  std::atomic<bool> done_{false};
  std::thread thread_;
};

/// Every designation on the robot, from whichever client, and its activity
/// (WatchDesignations), queued for the window thread; reconnects after a failure. A reconnect
/// replays what is running.
class WatchFeed {
 public:
  explicit WatchFeed(std::shared_ptr<v1::Orchestrator::Stub> stub);
  ~WatchFeed();
  WatchFeed(const WatchFeed&) = delete;
  WatchFeed& operator=(const WatchFeed&) = delete;

  /// The events since the last call, oldest first (at most the last 1000).
  std::deque<v1::WatchEvent> Drain();

 private:
  void Run();

  std::shared_ptr<v1::Orchestrator::Stub> stub_;
  Mutex mutex_;
  std::deque<v1::WatchEvent> events_ ABSL_GUARDED_BY(mutex_);
  grpc::ClientContext* context_ ABSL_GUARDED_BY(mutex_) = nullptr;  // the running stream's.
  std::atomic<bool> done_{false};
  std::thread thread_;
};

/// Every robot of a fleet, asked every `period_s` for its health and activity (GetActivity) on
/// a thread of its own, for the window's fleet band.
class FleetWatch {
 public:
  struct Robot {
    std::string name;
    std::shared_ptr<grpc::Channel> channel;
  };
  FleetWatch(std::vector<Robot> robots, double period_s);
  ~FleetWatch();
  FleetWatch(const FleetWatch&) = delete;
  FleetWatch& operator=(const FleetWatch&) = delete;

  /// "*alpha: arm free | bravo: arm held by ocu-2, moving | gone: DOWN (why)", `current` starred;
  /// "" until the first round is in.
  std::string Line(const std::string& current) const;

 private:
  void Run();

  const std::vector<Robot> robots_;
  const double period_s_;
  mutable Mutex mutex_;
  std::vector<std::string> states_ ABSL_GUARDED_BY(mutex_);  // one per robot, "" until asked.
  std::atomic<bool> done_{false};
  std::thread thread_;
};

/// One Designate call at a time, its events queued for the window thread.
class DesignationRunner {
 public:
  using Update = std::variant<v1::DesignateEvent, absl::Status>;  // a status ends the call.

  DesignationRunner(std::shared_ptr<v1::Orchestrator::Stub> stub, double deadline_s);
  ~DesignationRunner();  // cancels a running call (which stops the arm) and waits for it.
  DesignationRunner(const DesignationRunner&) = delete;
  DesignationRunner& operator=(const DesignationRunner&) = delete;

  /// Starts `request`; FAILED_PRECONDITION when a call is still running.
  absl::Status Start(const v1::DesignateRequest& request);
  /// Cancels the running call, if any: the orchestrator stops the arm.
  void Cancel();
  /// The updates since the last call, oldest first.
  std::deque<Update> Drain();

 private:
  void Join();

  std::shared_ptr<v1::Orchestrator::Stub> stub_;
  const double deadline_s_;
  Mutex mutex_;
  std::deque<Update> updates_ ABSL_GUARDED_BY(mutex_);
  std::unique_ptr<grpc::ClientContext> context_ ABSL_GUARDED_BY(mutex_);
  std::atomic<bool> running_{false};
  std::thread thread_;
};

/// grpc::Status as absl::Status, the code kept.
absl::Status ToAbsl(const grpc::Status& status);

}  // namespace designate::ocu
