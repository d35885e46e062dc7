#include "services/chassis/peer_channels.h"

#include <grpcpp/create_channel.h>
#include <grpcpp/security/credentials.h>
#include <grpcpp/support/channel_arguments.h>

#include "absl/strings/str_cat.h"
#include "proto/wire/tls.h"

namespace designate::chassis {

const char* PeerName(Peer peer) {
  switch (peer) {
    case Peer::kGateway:
      return "hardware gateway";
    case Peer::kPerception:
      return "perception";
    case Peer::kKinematics:
      return "kinematics";
  }
  return "unknown peer";
}

namespace {

// A peer that restarts is found again within half a second (gRPC's default backoff grows to
// two minutes, leaving a restarted peer unused long after it is back).
std::shared_ptr<grpc::Channel> PeerChannel(const std::string& address,
                                           const std::optional<wire::TlsPem>& tls) {
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 100);
  args.SetInt(GRPC_ARG_MIN_RECONNECT_BACKOFF_MS, 100);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 500);
  return grpc::CreateCustomChannel(address, wire::ChannelCredentialsFor(tls ? &*tls : nullptr),
                                   args);
}

}  // namespace

PeerChannels::PeerChannels(const PeerAddresses& addresses) {
  channels_[static_cast<int>(Peer::kGateway)] = PeerChannel(addresses.gateway, addresses.tls);
  channels_[static_cast<int>(Peer::kPerception)] = PeerChannel(addresses.perception, addresses.tls);
  channels_[static_cast<int>(Peer::kKinematics)] = PeerChannel(addresses.kinematics, addresses.tls);
  networked_ = true;
}

void PeerChannels::WaitForConnected(Peer peer,
                                    std::chrono::system_clock::time_point deadline) const {
  std::shared_ptr<grpc::Channel> channel;
  {
    MutexLock lock(&mutex_);
    if (!networked_) return;  // in-process channels have no connectivity state.
    channel = channels_[static_cast<int>(peer)];
  }
  if (channel == nullptr || channel->GetState(true) == GRPC_CHANNEL_READY) return;
  channel->WaitForConnected(deadline);
}

void PeerChannels::SetAll(std::shared_ptr<grpc::Channel> channel) {
  MutexLock lock(&mutex_);
  networked_ = false;
  for (auto& slot : channels_) slot = channel;
}

void PeerChannels::Set(Peer peer, std::shared_ptr<grpc::Channel> channel) {
  MutexLock lock(&mutex_);
  channels_[static_cast<int>(peer)] = std::move(channel);
}

absl::StatusOr<std::shared_ptr<grpc::Channel>> PeerChannels::Get(Peer peer) const {
  MutexLock lock(&mutex_);
  const auto& channel = channels_[static_cast<int>(peer)];
  if (!channel) return absl::UnavailableError(absl::StrCat(PeerName(peer), ": not connected yet"));
  return channel;
}

}  // namespace designate::chassis
