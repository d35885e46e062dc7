#include "client/ocu/runner.h"

#include <chrono>

#include "absl/strings/str_cat.h"

namespace designate::ocu {

absl::Status ToAbsl(const grpc::Status& status) {
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
}

FrameFeed::FrameFeed(std::shared_ptr<v1::Orchestrator::Stub> stub, std::string camera_id,
                     double max_rate_hz)
    : stub_(std::move(stub)),
      camera_id_(std::move(camera_id)),
      max_rate_hz_(max_rate_hz),
      thread_([this] { Run(); }) {}

FrameFeed::~FrameFeed() {
  done_ = true;
  {
    MutexLock lock(&mutex_);
    if (context_ != nullptr) context_->TryCancel();
  }
  thread_.join();
}

DeviceWatch::DeviceWatch(std::shared_ptr<v1::Orchestrator::Stub> stub, double period_s)
    : stub_(std::move(stub)), period_s_(period_s), thread_([this] { Run(); }) {}

DeviceWatch::~DeviceWatch() {
  done_ = true;
  thread_.join();
}

std::optional<v1::GetDiagnosticsResponse> DeviceWatch::Latest() const {
  MutexLock lock(&mutex_);
  return latest_;
}

ReachWatch::ReachWatch(std::shared_ptr<v1::Orchestrator::Stub> stub, std::string camera_id,
                       double period_s)
    : stub_(std::move(stub)),
      period_s_(period_s),
      camera_id_(std::move(camera_id)),
      thread_([this] { Run(); }) {}

ReachWatch::~ReachWatch() {
  done_ = true;
  thread_.join();
}

void ReachWatch::SetCamera(std::string camera_id) {
  MutexLock lock(&mutex_);
  camera_id_ = std::move(camera_id);
  latest_.reset();
}

void ReachWatch::SetEnabled(bool enabled) {
  enabled_ = enabled;
  if (enabled) return;
  MutexLock lock(&mutex_);
  latest_.reset();
}

std::optional<v1::ReachView> ReachWatch::Latest() const {
  MutexLock lock(&mutex_);
  return latest_;
}

void ReachWatch::Run() {
  while (!done_) {
    if (enabled_) {
      v1::GetReachViewRequest request;
      {
        MutexLock lock(&mutex_);
        request.set_camera_id(camera_id_);
      }
      grpc::ClientContext context;
      context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
      v1::ReachView view;
      const grpc::Status s = stub_->GetReachView(&context, request, &view);
      MutexLock lock(&mutex_);
      // A failed answer keeps no stale shading: the robot may have moved since.
      if (s.ok() && enabled_ && view.camera_id() == camera_id_) {
        latest_ = std::move(view);
      } else {
        latest_.reset();
      }
    }
    for (double waited = 0; !done_ && waited < period_s_; waited += 0.05)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

void DeviceWatch::Run() {
  while (!done_) {
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(2));
    v1::GetDiagnosticsResponse diagnostics;
    const grpc::Status s = stub_->GetDiagnostics(&context, {}, &diagnostics);
    {
      MutexLock lock(&mutex_);
      // An unreachable orchestrator shows as no video already; keep the last word on devices.
      if (s.ok()) latest_ = std::move(diagnostics);
    }
    for (double waited = 0; !done_ && waited < period_s_; waited += 0.05)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

std::optional<v1::Frame> FrameFeed::Latest() const {
  MutexLock lock(&mutex_);
  return latest_;
}

absl::Status FrameFeed::status() const {
  MutexLock lock(&mutex_);
  return status_;
}

void FrameFeed::Run() {
  v1::StreamFramesRequest request;
  request.set_camera_id(camera_id_);
  request.set_max_rate_hz(max_rate_hz_);
  while (!done_) {
    grpc::ClientContext context;
    {
      MutexLock lock(&mutex_);
      if (done_) break;
      context_ = &context;
    }
    auto reader = stub_->StreamFrames(&context, request);
    v1::Frame frame;
    while (reader->Read(&frame)) {
      MutexLock lock(&mutex_);
      latest_ = frame;
      status_ = absl::OkStatus();
    }
    const grpc::Status finished = reader->Finish();
    {
      MutexLock lock(&mutex_);
      context_ = nullptr;
      status_ = finished.ok() ? absl::UnavailableError("the frame stream ended") : ToAbsl(finished);
    }
    // Try again shortly: the orchestrator may be restarting.
    for (int i = 0; i < 10 && !done_; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

FleetWatch::FleetWatch(std::vector<Robot> robots, double period_s)
    : robots_(std::move(robots)),
      period_s_(period_s),
      states_(robots_.size()),
      thread_([this] { Run(); }) {}

FleetWatch::~FleetWatch() {
  done_ = true;
  thread_.join();
}

std::string FleetWatch::Line(const std::string& current) const {
  MutexLock lock(&mutex_);
  std::string line;
  for (size_t i = 0; i < robots_.size(); ++i) {
    if (states_[i].empty()) return "";
    absl::StrAppend(&line, i == 0 ? "" : "  |  ", robots_[i].name == current ? "*" : "",
                    robots_[i].name, ": ", states_[i]);
  }
  return line;
}

void FleetWatch::Run() {
  while (!done_) {
    for (size_t i = 0; i < robots_.size() && !done_; ++i) {
      auto stub = v1::Orchestrator::NewStub(robots_[i].channel);
      grpc::ClientContext context;
      context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(2));
      v1::Activity activity;
      const grpc::Status s = stub->GetActivity(&context, {}, &activity);
      std::string state;
      if (!s.ok()) {
        state = absl::StrCat("DOWN (", s.error_message().substr(0, 40), ")");
      } else {
        state = activity.controlling_client().empty()
                    ? "arm free"
                    : absl::StrCat("arm held by ", activity.controlling_client());
        if (activity.stopped()) absl::StrAppend(&state, ", STOPPED");
        if (activity.arm_moving() || activity.base_moving()) absl::StrAppend(&state, ", moving");
      }
      MutexLock lock(&mutex_);
      states_[i] = std::move(state);
    }
    for (double waited = 0; !done_ && waited < period_s_; waited += 0.05)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

WatchFeed::WatchFeed(std::shared_ptr<v1::Orchestrator::Stub> stub)
    : stub_(std::move(stub)), thread_([this] { Run(); }) {}

WatchFeed::~WatchFeed() {
  done_ = true;
  {
    MutexLock lock(&mutex_);
    if (context_ != nullptr) context_->TryCancel();
  }
  thread_.join();
}

std::deque<v1::WatchEvent> WatchFeed::Drain() {
  MutexLock lock(&mutex_);
  std::deque<v1::WatchEvent> out;
  out.swap(events_);
  return out;
}

void WatchFeed::Run() {
  constexpr size_t kKept = 1000;  // a window that stalls keeps the newest.
  while (!done_) {
    grpc::ClientContext context;
    {
      MutexLock lock(&mutex_);
      if (done_) break;
      context_ = &context;
    }
    auto reader = stub_->WatchDesignations(&context, {});
    v1::WatchEvent event;
    while (reader->Read(&event)) {
      MutexLock lock(&mutex_);
      events_.push_back(event);
      if (events_.size() > kKept) events_.pop_front();
    }
    reader->Finish();
    {
      MutexLock lock(&mutex_);
      context_ = nullptr;
    }
    for (int i = 0; i < 20 && !done_; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

DesignationRunner::DesignationRunner(std::shared_ptr<v1::Orchestrator::Stub> stub,
                                     double deadline_s)
    : stub_(std::move(stub)), deadline_s_(deadline_s) {}

DesignationRunner::~DesignationRunner() {
  Cancel();
  Join();
}

void DesignationRunner::Join() {
  if (thread_.joinable()) thread_.join();
}

absl::Status DesignationRunner::Start(const v1::DesignateRequest& request) {
  if (running_) return absl::FailedPreconditionError("a designation is still running");
  Join();
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(deadline_s_ * 1000)));
  grpc::ClientContext* raw = context.get();  // lives until the next Start joins this thread.
  {
    MutexLock lock(&mutex_);
    context_ = std::move(context);
  }
  running_ = true;
  thread_ = std::thread([this, request, raw] {
    auto reader = stub_->Designate(raw, request);
    v1::DesignateEvent event;
    while (reader->Read(&event)) {
      MutexLock lock(&mutex_);
      updates_.emplace_back(event);
    }
    const absl::Status finished = ToAbsl(reader->Finish());
    MutexLock lock(&mutex_);
    updates_.emplace_back(finished);
    running_ = false;
  });
  return absl::OkStatus();
}

void DesignationRunner::Cancel() {
  MutexLock lock(&mutex_);
  if (running_ && context_ != nullptr) context_->TryCancel();
}

std::deque<DesignationRunner::Update> DesignationRunner::Drain() {
  MutexLock lock(&mutex_);
  std::deque<Update> out;
  out.swap(updates_);
  return out;
}

}  // namespace designate::ocu
