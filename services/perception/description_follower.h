#pragma once

// Keeps a service's copy of the robot description in step with the hardware gateway, the one
// source of truth: fetches GetRobotDescription at start (retrying until the gateway answers), then
// asks for its content hash alone every `poll_period` and fetches the whole description again
// only when the hash changed, handing each new description to `apply`.
//
// Thread safety: status() and WaitUntilApplied() may be called from any thread; `apply` runs on
// the follower's own thread. The destructor stops and joins it.

#include <chrono>
#include <functional>
#include <string>
#include <thread>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "libs/common/mutex.h"
#include "services/chassis/peer_channels.h"

namespace designate::perception_service {

struct FollowerOptions {
  std::chrono::milliseconds poll_period{2000};  // once described: how often to look again.
  std::chrono::milliseconds retry_period{200};  // until then.
  std::chrono::milliseconds call_deadline{2000};
};

class DescriptionFollower {
 public:
  using Apply = std::function<absl::Status(const v1::RobotDescription&)>;

  DescriptionFollower(const chassis::PeerChannels* peers, Apply apply,
                      FollowerOptions options = {});
  ~DescriptionFollower();  // Stop().

  /// Ends the thread (waiting for a fetch in flight); status() keeps answering. Idempotent.
  void Stop();

  /// OK once a description was applied; else UNAVAILABLE naming the gateway and the last failure
  /// (the gateway unreachable, or a description `apply` refused).
  absl::Status status() const;
  /// Waits up to `patience` for the first description; returns status().
  absl::Status WaitUntilApplied(std::chrono::milliseconds patience) const;
  /// The content hash of the description applied last ("" before the first).
  std::string hash() const;

 private:
  void Run();
  absl::Status FetchAndApply();

  /// The gateway's description hash (hash_only: the URDF does not cross the wire for it).
  absl::StatusOr<std::string> GatewayHash(v1::HardwareGateway::Stub& gateway) const;

  const chassis::PeerChannels* peers_;
  Apply apply_;
  FollowerOptions options_;
  mutable Mutex mutex_;  // waiters Await applied_ or stopping_.
  bool stopping_ ABSL_GUARDED_BY(mutex_) = false;
  bool applied_ ABSL_GUARDED_BY(mutex_) = false;
  std::string hash_ ABSL_GUARDED_BY(mutex_);
  absl::Status last_error_ ABSL_GUARDED_BY(mutex_) = absl::UnavailableError("not asked yet");
  Mutex join_mutex_;    // one Stop joins the thread at a time.
  std::thread thread_;  // last: starts after every member above is ready.
};

}  // namespace designate::perception_service
