#include "services/chassis/peer_channels.h"

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>

#include "absl/strings/str_cat.h"

namespace designate::chassis {

const char* PeerName(Peer peer) {
  switch (peer) {
    case Peer::kGateway: return "hardware gateway";
    case Peer::kPerception: return "perception";
    case Peer::kKinematics: return "kinematics";
  }
  return "unknown peer";
}

PeerChannels::PeerChannels(const PeerAddresses& addresses) {
  channels_[static_cast<int>(Peer::kGateway)] =
      grpc::CreateChannel(addresses.gateway, grpc::InsecureChannelCredentials());
  channels_[static_cast<int>(Peer::kPerception)] =
      grpc::CreateChannel(addresses.perception, grpc::InsecureChannelCredentials());
  channels_[static_cast<int>(Peer::kKinematics)] =
      grpc::CreateChannel(addresses.kinematics, grpc::InsecureChannelCredentials());
}

void PeerChannels::SetAll(std::shared_ptr<grpc::Channel> channel) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& slot : channels_) slot = channel;
}

absl::StatusOr<std::shared_ptr<grpc::Channel>> PeerChannels::Get(Peer peer) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto& channel = channels_[static_cast<int>(peer)];
  if (!channel) return absl::UnavailableError(absl::StrCat(PeerName(peer), ": not connected yet"));
  return channel;
}

}  // namespace designate::chassis
