#pragma once

// Feeds perception's map from one continuous_3d sensor: reads the gateway's StreamScan and hands
// each whole frame to `insert`, reconnecting (every `retry_period`) after the stream fails, until
// destroyed. Thread safety: owns one thread; the destructor cancels the stream and joins it.

#include <grpcpp/client_context.h>

#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "designate/v1/common.pb.h"
#include "libs/common/mutex.h"
#include "services/chassis/peer_channels.h"

namespace designate::perception_service {

class ContinuousFeed {
 public:
  using InsertFrame = std::function<absl::Status(const std::vector<v1::PointCloudChunk>& frame)>;

  ContinuousFeed(const chassis::PeerChannels* peers, std::string sensor_id, double rate_hz,
                 InsertFrame insert,
                 std::chrono::milliseconds retry_period = std::chrono::milliseconds(500));
  ~ContinuousFeed();

  const std::string& sensor_id() const { return sensor_id_; }
  /// Frames inserted so far, and the last failure (OK when none).
  uint64_t frames() const;
  absl::Status last_error() const;

 private:
  void Run();
  absl::Status StreamOnce();

  const chassis::PeerChannels* peers_;
  const std::string sensor_id_;
  const double rate_hz_;
  InsertFrame insert_;
  const std::chrono::milliseconds retry_period_;
  mutable Mutex mutex_;
  bool stopping_ ABSL_GUARDED_BY(mutex_) = false;
  grpc::ClientContext* context_ ABSL_GUARDED_BY(mutex_) = nullptr;  // the stream open, to cancel.
  uint64_t frames_ ABSL_GUARDED_BY(mutex_) = 0;
  absl::Status last_error_ ABSL_GUARDED_BY(mutex_);
  std::thread thread_;  // last: starts once the rest is ready.
};

}  // namespace designate::perception_service
