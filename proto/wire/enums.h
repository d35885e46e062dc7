#pragma once

// Every enum the libraries and designate.v1 share, mapped both ways in one place. From the wire,
// a value the API does not define (a newer peer, a hand-made request) is INVALID_ARGUMENT naming
// the field and the number, never a silent default; an _UNSPECIFIED value means what the .proto
// says it means (KIND_UNSPECIFIED: SWEPT_2D; CastRayRequest MODE_UNSPECIFIED: REFINED), or is
// refused where the .proto gives it no meaning.

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "designate/v1/common.pb.h"
#include "designate/v1/kinematics.pb.h"
#include "designate/v1/orchestrator.pb.h"
#include "designate/v1/perception.pb.h"
#include "libs/geometry/sensor_view.h"
#include "libs/kinematics/plan_outcome.h"
#include "libs/orchestration/designation.h"
#include "libs/orchestration/reach_view.h"
#include "libs/perception/poi_estimate.h"

namespace designate::wire {

absl::StatusOr<geometry::SensorKind> FromProto(v1::RangeSensorInfo::Kind kind,
                                               absl::string_view field);
v1::RangeSensorInfo::Kind ToProto(geometry::SensorKind kind);

/// OUTCOME_UNSPECIFIED is refused: a planner always answers one.
absl::StatusOr<kinematics::PlanOutcome> FromProto(v1::PlanPathResponse::Outcome outcome,
                                                  absl::string_view field);
v1::PlanPathResponse::Outcome ToProto(kinematics::PlanOutcome outcome);

/// SOURCE_UNSPECIFIED is refused: an estimate always has a source.
absl::StatusOr<orchestration::EstimateSource> FromProto(v1::EstimatePoiResponse::Source source,
                                                        absl::string_view field);
v1::EstimatePoiResponse::Source ToProto(orchestration::EstimateSource source);
v1::EstimatePoiResponse::Source ToProto(perception::PoiEstimate::Source source);

absl::StatusOr<orchestration::CastMode> FromProto(v1::CastRayRequest::Mode mode,
                                                  absl::string_view field);
v1::CastRayRequest::Mode ToProto(orchestration::CastMode mode);

/// STAGE_UNSPECIFIED is refused: every event has a stage.
absl::StatusOr<orchestration::Stage> FromProto(v1::Stage stage, absl::string_view field);
v1::Stage ToProto(orchestration::Stage stage);

absl::StatusOr<orchestration::Reach> FromProto(v1::Reach reach, absl::string_view field);
v1::Reach ToProto(orchestration::Reach reach);

}  // namespace designate::wire
