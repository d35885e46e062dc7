#include "services/perception/description_follower.h"

#include <grpcpp/client_context.h>

#include "absl/strings/str_cat.h"
#include "proto/wire/description_hash.h"
#include "proto/wire/status.h"

namespace designate::perception_service {

DescriptionFollower::DescriptionFollower(const chassis::PeerChannels* peers, Apply apply,
                                         FollowerOptions options)
    : peers_(peers), apply_(std::move(apply)), options_(options), thread_([this] { Run(); }) {}

DescriptionFollower::~DescriptionFollower() { Stop(); }

void DescriptionFollower::Stop() {
  {
    MutexLock lock(&mutex_);
    stopping_ = true;
  }
  MutexLock join(&join_mutex_);
  if (thread_.joinable()) thread_.join();
}

absl::Status DescriptionFollower::status() const {
  MutexLock lock(&mutex_);
  if (applied_) return absl::OkStatus();
  return absl::UnavailableError(
      absl::StrCat("no robot description from the gateway yet (", last_error_.message(), ")"));
}

absl::Status DescriptionFollower::WaitUntilApplied(std::chrono::milliseconds patience) const {
  {
    MutexLock lock(&mutex_);
    const auto settled = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) {
      return applied_ || stopping_;
    };
    mutex_.AwaitWithTimeout(settled, patience);
  }
  return status();
}

std::string DescriptionFollower::hash() const {
  MutexLock lock(&mutex_);
  return hash_;
}

absl::StatusOr<std::string> DescriptionFollower::GatewayHash(
    v1::HardwareGateway::Stub& gateway) const {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + options_.call_deadline);
  v1::GetRobotDescriptionRequest request;
  request.set_hash_only(true);
  v1::RobotDescription description;
  if (grpc::Status s = gateway.GetRobotDescription(&context, request, &description); !s.ok()) {
    return wire::FromGrpcStatus(s, "gateway");
  }
  return description.content_hash();
}

absl::Status DescriptionFollower::FetchAndApply() {
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = peers_->Get(chassis::Peer::kGateway);
  if (!channel.ok()) return channel.status();
  const std::unique_ptr<v1::HardwareGateway::Stub> gateway = v1::HardwareGateway::NewStub(*channel);
  {
    absl::StatusOr<std::string> now = GatewayHash(*gateway);
    if (!now.ok()) return now.status();
    MutexLock lock(&mutex_);
    if (applied_ && !now->empty() && *now == hash_) return absl::OkStatus();
  }
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + options_.call_deadline);
  v1::RobotDescription description;
  if (grpc::Status s = gateway->GetRobotDescription(&context, {}, &description); !s.ok()) {
    return wire::FromGrpcStatus(s, "gateway");
  }
  const std::string hash = description.content_hash().empty() ? wire::ContentHash(description)
                                                              : description.content_hash();
  {
    MutexLock lock(&mutex_);
    if (applied_ && hash == hash_) return absl::OkStatus();
  }
  if (absl::Status s = apply_(description); !s.ok()) {
    return absl::FailedPreconditionError(
        absl::StrCat("the gateway's robot description ", hash, ": ", s.message()));
  }
  MutexLock lock(&mutex_);
  hash_ = hash;
  applied_ = true;
  return absl::OkStatus();
}

void DescriptionFollower::Run() {
  for (;;) {
    {
      MutexLock lock(&mutex_);
      if (stopping_) return;
    }
    const absl::Status fetched = FetchAndApply();
    MutexLock lock(&mutex_);
    if (!fetched.ok()) last_error_ = fetched;
    const auto stopping = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) { return stopping_; };
    mutex_.AwaitWithTimeout(stopping, applied_ ? options_.poll_period : options_.retry_period);
  }
}

}  // namespace designate::perception_service
