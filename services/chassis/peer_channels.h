#pragma once

// Channels from one service to its peers (the orchestrator to the gateway, perception and
// kinematics). Separate processes get network channels at construction; the all-in-one process
// points them at its own server once it listens, through Set().
//
// Thread safety: all methods may be called from any thread.

#include <grpcpp/channel.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "libs/common/mutex.h"
#include "services/chassis/config.h"

namespace designate::chassis {

enum class Peer { kGateway, kPerception, kKinematics };

const char* PeerName(Peer peer);

class PeerChannels {
 public:
  PeerChannels() = default;
  /// Insecure channels to the given addresses; they connect lazily, on first use.
  explicit PeerChannels(const PeerAddresses& addresses);

  /// Points every peer at one channel (the all-in-one server's in-process channel).
  void SetAll(std::shared_ptr<grpc::Channel> channel);
  /// Points one peer at `channel` (a test's stand-in for one service, the others left as set).
  void Set(Peer peer, std::shared_ptr<grpc::Channel> channel);

  /// The peer's channel; UNAVAILABLE naming the peer when none is set yet.
  absl::StatusOr<std::shared_ptr<grpc::Channel>> Get(Peer peer) const;

  /// Waits until `deadline` for a network peer's channel that is not connected (a peer that just
  /// restarted) to connect; returns at once for connected and in-process channels.
  void WaitForConnected(Peer peer, std::chrono::system_clock::time_point deadline) const;

 private:
  mutable Mutex mutex_;
  std::shared_ptr<grpc::Channel> channels_[3] ABSL_GUARDED_BY(mutex_);
  bool networked_ ABSL_GUARDED_BY(mutex_) =
      false;  // false for the all-in-one's in-process channel.
};

}  // namespace designate::chassis
