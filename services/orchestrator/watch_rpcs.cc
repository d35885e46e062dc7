// WatchDesignations and GetActivity: observers of the robot (watch_hub.h), with no lease.
#include "proto/wire/limits.h"
#include "proto/wire/status.h"
#include "services/orchestrator/orchestrator_service.h"

namespace designate::orchestrator_service {

grpc::Status OrchestratorService::WatchDesignations(grpc::ServerContext* context,
                                                    const v1::WatchDesignationsRequest* request,
                                                    grpc::ServerWriter<v1::WatchEvent>* writer) {
  if (absl::Status s = wire::CheckText(request->client_id(), "client_id", wire::kMaxIdBytes);
      !s.ok()) {
    return wire::ToGrpcStatus(s);
  }
  auto slot = streams_.Acquire(*context, "WatchDesignations");
  if (!slot.ok()) return wire::ToGrpcStatus(slot.status());
  // The robot-state follower (motion) runs with the session: start one if there is none yet.
  (void)GetSession();
  absl::StatusOr<std::unique_ptr<WatchHub::Subscription>> subscription =
      watchers_.Subscribe(request->client_id());
  if (!subscription.ok()) return wire::ToGrpcStatus(subscription.status());
  while (!context->IsCancelled() && !shutting_down_) {
    // Writing may wait on a slow reader: only this stream waits, the hub queues meanwhile.
    if (std::optional<v1::WatchEvent> event = (*subscription)->Next(std::chrono::milliseconds(200));
        event.has_value() && !writer->Write(*event)) {
      break;  // the observer went away.
    }
    if ((*subscription)->fell_behind()) {
      return wire::ToGrpcStatus(absl::ResourceExhaustedError(
          "the observer fell behind the robot's events (a full queue): watch again"));
    }
  }
  return grpc::Status::OK;
}

grpc::Status OrchestratorService::GetActivity(grpc::ServerContext*, const v1::GetActivityRequest*,
                                              v1::Activity* activity) {
  *activity = watchers_.activity();
  return grpc::Status::OK;
}

}  // namespace designate::orchestrator_service
