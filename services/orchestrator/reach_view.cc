// The GetReachView RPC: the orchestration library's reach view (libs/orchestration/reach_view.h)
// of one camera, over the same ports a designation uses.
#include "libs/orchestration/reach_view.h"

#include "absl/strings/str_cat.h"
#include "proto/wire/enums.h"
#include "proto/wire/limits.h"
#include "proto/wire/status.h"
#include "services/orchestrator/orchestrator_service.h"

namespace designate::orchestrator_service {
namespace {

constexpr uint32_t kDefaultColumns = 32, kDefaultRows = 24;

// The request's grid and standoff, checked (the unsigned counts before they become ints).
absl::StatusOr<orchestration::ReachViewOptions> OptionsOf(const v1::GetReachViewRequest& request) {
  if (absl::Status s = wire::CheckText(request.camera_id(), "camera_id", wire::kMaxIdBytes);
      !s.ok()) {
    return s;
  }
  const uint32_t columns = request.columns() == 0 ? kDefaultColumns : request.columns();
  const uint32_t rows = request.rows() == 0 ? kDefaultRows : request.rows();
  if (columns > orchestration::kMaxReachColumns || rows > orchestration::kMaxReachRows) {
    return absl::InvalidArgumentError(
        absl::StrCat("a reach grid is at most ", orchestration::kMaxReachColumns, " columns by ",
                     orchestration::kMaxReachRows, " rows, got columns ", columns, " rows ", rows));
  }
  orchestration::ReachViewOptions options{.columns = static_cast<int>(columns),
                                          .rows = static_cast<int>(rows),
                                          .standoff_m = request.standoff_m()};
  if (absl::Status s = options.Validate(); !s.ok()) return s;
  return options;
}

}  // namespace

grpc::Status OrchestratorService::GetReachView(grpc::ServerContext* context,
                                               const v1::GetReachViewRequest* request,
                                               v1::ReachView* response) {
  absl::StatusOr<orchestration::ReachViewOptions> options = OptionsOf(*request);
  if (!options.ok()) return wire::ToGrpcStatus(options.status());
  // A reach view costs a ray cast per cell: it counts among the client's streams.
  auto slot = streams_.Acquire(*context, "GetReachView");
  if (!slot.ok()) return wire::ToGrpcStatus(slot.status());
  absl::StatusOr<Connection> peers = Connect("");
  if (!peers.ok()) return wire::ToGrpcStatus(peers.status());
  absl::StatusOr<orchestration::ReachView> view = orchestration::ComputeReachView(
      request->camera_id(), peers->robot, *options, settings_.pipeline, peers->ports(),
      [context] { return context->IsCancelled(); });
  if (!view.ok()) {
    if (view.status().code() == absl::StatusCode::kUnavailable) DropSession();
    return wire::ToGrpcStatus(view.status());
  }
  response->set_camera_id(view->camera_id);
  response->set_width(static_cast<uint32_t>(view->width));
  response->set_height(static_cast<uint32_t>(view->height));
  response->set_columns(static_cast<uint32_t>(view->columns));
  response->set_rows(static_cast<uint32_t>(view->rows));
  response->set_stamp_ns(view->stamp_ns);
  for (orchestration::Reach reach : view->cells) response->add_cells(wire::ToProto(reach));
  response->set_cells_on_map(static_cast<uint32_t>(view->cells_on_map));
  response->set_reachable_now(static_cast<uint32_t>(view->reachable_now));
  response->set_after_approach(static_cast<uint32_t>(view->after_approach));
  response->set_ik_checks(static_cast<uint32_t>(view->ik_checks));
  return grpc::Status::OK;
}

}  // namespace designate::orchestrator_service
