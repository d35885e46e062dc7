#include "services/perception/continuous_feed.h"

#include "absl/strings/str_cat.h"
#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "proto/wire/status.h"

namespace designate::perception_service {

ContinuousFeed::ContinuousFeed(const chassis::PeerChannels* peers, std::string sensor_id,
                               double rate_hz, InsertFrame insert,
                               std::chrono::milliseconds retry_period)
    : peers_(peers),
      sensor_id_(std::move(sensor_id)),
      rate_hz_(rate_hz),
      insert_(std::move(insert)),
      retry_period_(retry_period),
      thread_([this] { Run(); }) {}

ContinuousFeed::~ContinuousFeed() {
  {
    MutexLock lock(&mutex_);
    stopping_ = true;
    if (context_ != nullptr) context_->TryCancel();
  }
  thread_.join();
}

uint64_t ContinuousFeed::frames() const {
  MutexLock lock(&mutex_);
  return frames_;
}

absl::Status ContinuousFeed::last_error() const {
  MutexLock lock(&mutex_);
  return last_error_;
}

absl::Status ContinuousFeed::StreamOnce() {
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = peers_->Get(chassis::Peer::kGateway);
  if (!channel.ok()) return channel.status();
  auto stub = v1::HardwareGateway::NewStub(*channel);
  grpc::ClientContext context;
  {
    MutexLock lock(&mutex_);
    if (stopping_) return absl::OkStatus();
    context_ = &context;
  }
  v1::StreamScanRequest request;
  request.set_sensor_id(sensor_id_);
  request.set_rate_hz(rate_hz_);
  auto reader = stub->StreamScan(&context, request);
  std::vector<v1::PointCloudChunk> frame;
  v1::ScanChunk chunk;
  absl::Status inserted;
  while (reader->Read(&chunk)) {
    if (!chunk.last()) {
      frame.push_back(std::move(*chunk.mutable_cloud()));
      continue;
    }
    if (!frame.empty()) inserted = insert_(frame);
    frame.clear();
    MutexLock lock(&mutex_);
    if (inserted.ok())
      ++frames_;
    else
      last_error_ = inserted;
  }
  const grpc::Status finished = reader->Finish();
  MutexLock lock(&mutex_);
  context_ = nullptr;
  if (stopping_) return absl::OkStatus();
  return finished.ok() ? absl::UnavailableError("the gateway ended the stream")
                       : wire::FromGrpcStatus(finished, "gateway");
}

void ContinuousFeed::Run() {
  for (;;) {
    const absl::Status status = StreamOnce();
    MutexLock lock(&mutex_);
    if (stopping_) return;
    last_error_ = absl::Status(
        status.code(), absl::StrCat("the stream of '", sensor_id_, "': ", status.message()));
    const auto stopping = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) { return stopping_; };
    mutex_.AwaitWithTimeout(stopping, retry_period_);
    if (stopping_) return;
  }
}

}  // namespace designate::perception_service
