#include "services/perception/description_follower.h"

#include <grpcpp/client_context.h>

#include "absl/strings/str_cat.h"
#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "proto/wire/description_hash.h"
#include "proto/wire/status.h"

namespace designate::perception_service {

DescriptionFollower::DescriptionFollower(const chassis::PeerChannels* peers, Apply apply,
                                         FollowerOptions options)
    : peers_(peers), apply_(std::move(apply)), options_(options), thread_([this] { Run(); }) {}

DescriptionFollower::~DescriptionFollower() { Stop(); }

void DescriptionFollower::Stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  std::lock_guard join(join_mutex_);
  if (thread_.joinable()) thread_.join();
}

absl::Status DescriptionFollower::status() const {
  std::lock_guard lock(mutex_);
  if (applied_) return absl::OkStatus();
  return absl::UnavailableError(
      absl::StrCat("no robot description from the gateway yet (", last_error_.message(), ")"));
}

absl::Status DescriptionFollower::WaitUntilApplied(std::chrono::milliseconds patience) const {
  {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, patience, [&] { return applied_ || stopping_; });
  }
  return status();
}

std::string DescriptionFollower::hash() const {
  std::lock_guard lock(mutex_);
  return hash_;
}

absl::Status DescriptionFollower::FetchAndApply() {
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = peers_->Get(chassis::Peer::kGateway);
  if (!channel.ok()) return channel.status();
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + options_.call_deadline);
  v1::RobotDescription description;
  if (grpc::Status s =
          v1::HardwareGateway::NewStub(*channel)->GetRobotDescription(&context, {}, &description);
      !s.ok()) {
    return wire::FromGrpcStatus(s, "gateway");
  }
  const std::string hash = description.content_hash().empty() ? wire::ContentHash(description)
                                                              : description.content_hash();
  {
    std::lock_guard lock(mutex_);
    if (applied_ && hash == hash_) return absl::OkStatus();
  }
  if (absl::Status s = apply_(description); !s.ok()) {
    return absl::FailedPreconditionError(
        absl::StrCat("the gateway's robot description ", hash, ": ", s.message()));
  }
  std::lock_guard lock(mutex_);
  hash_ = hash;
  applied_ = true;
  return absl::OkStatus();
}

void DescriptionFollower::Run() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    lock.unlock();
    const absl::Status fetched = FetchAndApply();
    lock.lock();
    if (!fetched.ok()) last_error_ = fetched;
    changed_.notify_all();
    changed_.wait_for(lock, applied_ ? options_.poll_period : options_.retry_period,
                      [&] { return stopping_; });
  }
}

}  // namespace designate::perception_service
