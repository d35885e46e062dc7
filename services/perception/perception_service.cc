#include "services/perception/perception_service.h"

#include "libs/perception/poi_estimate.h"
#include "services/chassis/convert.h"
#include "services/chassis/status.h"

namespace designate::perception_service {
namespace {

absl::StatusOr<perception::PoiEstimateInput> ToInput(const v1::EstimatePoiRequest& request) {
  perception::PoiEstimateInput input;
  struct Field {
    absl::StatusOr<Eigen::Vector3d> value;
    Eigen::Vector3d* out;
  };
  Field fields[] = {
      {chassis::FromProto(request.ray().origin(), "ray.origin"), &input.L0},
      {chassis::FromProto(request.ray().direction(), "ray.direction"), &input.u},
      {chassis::FromProto(request.workspace().center(), "workspace.center"), &input.sphere_center},
      {chassis::FromProto(request.ground_point(), "ground_point"), &input.ground_point},
      {chassis::FromProto(request.ground_normal(), "ground_normal"), &input.ground_normal},
  };
  for (Field& field : fields) {
    if (!field.value.ok()) return field.value.status();
    *field.out = *field.value;
  }
  input.sphere_radius = request.workspace().radius();
  return input;
}

v1::EstimatePoiResponse::Source ToProto(perception::PoiEstimate::Source source) {
  switch (source) {
    case perception::PoiEstimate::Source::kSphere: return v1::EstimatePoiResponse::SPHERE;
    case perception::PoiEstimate::Source::kGround: return v1::EstimatePoiResponse::GROUND;
    case perception::PoiEstimate::Source::kReachFallback: return v1::EstimatePoiResponse::REACH_FALLBACK;
  }
  return v1::EstimatePoiResponse::SOURCE_UNSPECIFIED;
}

}  // namespace

grpc::Status PerceptionService::EstimatePoi(grpc::ServerContext*, const v1::EstimatePoiRequest* request,
                                            v1::EstimatePoiResponse* response) {
  absl::StatusOr<perception::PoiEstimateInput> input = ToInput(*request);
  if (!input.ok()) return chassis::ToGrpcStatus(input.status());
  absl::StatusOr<perception::PoiEstimate> estimate = perception::EstimatePoi(*input);
  if (!estimate.ok()) return chassis::ToGrpcStatus(estimate.status());
  chassis::ToProto(estimate->point, response->mutable_poi());
  response->set_distance_m(estimate->s);
  response->set_source(ToProto(estimate->source));
  response->set_segment_valid(estimate->segment_valid);
  response->set_segment_near_m(estimate->segment_near);
  response->set_segment_far_m(estimate->segment_far);
  return grpc::Status::OK;
}

chassis::NamedService BuildPerceptionService() {
  return {v1::Perception::service_full_name(), std::make_unique<PerceptionService>()};
}

}  // namespace designate::perception_service
