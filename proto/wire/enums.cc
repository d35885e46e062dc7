#include "proto/wire/enums.h"

#include "absl/strings/str_cat.h"

namespace designate::wire {
namespace {

absl::Status Unknown(absl::string_view field, int value, absl::string_view what) {
  return absl::InvalidArgumentError(
      absl::StrCat(field, " ", value, " is not a ", what, " designate.v1 defines"));
}

}  // namespace

absl::StatusOr<geometry::SensorKind> FromProto(v1::RangeSensorInfo::Kind kind,
                                               absl::string_view field) {
  switch (kind) {
    case v1::RangeSensorInfo::KIND_UNSPECIFIED:  // the .proto: treated as SWEPT_2D.
    case v1::RangeSensorInfo::SWEPT_2D:
      return geometry::SensorKind::kSwept2d;
    case v1::RangeSensorInfo::FIXED_3D:
      return geometry::SensorKind::kFixed3d;
    case v1::RangeSensorInfo::POINTED_3D:
      return geometry::SensorKind::kPointed3d;
    case v1::RangeSensorInfo::CONTINUOUS_3D:
      return geometry::SensorKind::kContinuous3d;
    default:
      return Unknown(field, kind, "range sensor kind");
  }
}

v1::RangeSensorInfo::Kind ToProto(geometry::SensorKind kind) {
  switch (kind) {
    case geometry::SensorKind::kSwept2d:
      return v1::RangeSensorInfo::SWEPT_2D;
    case geometry::SensorKind::kFixed3d:
      return v1::RangeSensorInfo::FIXED_3D;
    case geometry::SensorKind::kPointed3d:
      return v1::RangeSensorInfo::POINTED_3D;
    case geometry::SensorKind::kContinuous3d:
      return v1::RangeSensorInfo::CONTINUOUS_3D;
  }
  return v1::RangeSensorInfo::KIND_UNSPECIFIED;
}

absl::StatusOr<kinematics::PlanOutcome> FromProto(v1::PlanPathResponse::Outcome outcome,
                                                  absl::string_view field) {
  switch (outcome) {
    case v1::PlanPathResponse::EXACT:
      return kinematics::PlanOutcome::kExact;
    case v1::PlanPathResponse::APPROXIMATE:
      return kinematics::PlanOutcome::kApproximate;
    case v1::PlanPathResponse::TIMEOUT:
      return kinematics::PlanOutcome::kTimeout;
    case v1::PlanPathResponse::INVALID_START:
      return kinematics::PlanOutcome::kInvalidStart;
    case v1::PlanPathResponse::INVALID_GOAL:
      return kinematics::PlanOutcome::kInvalidGoal;
    default:
      return Unknown(field, outcome, "planner outcome");
  }
}

v1::PlanPathResponse::Outcome ToProto(kinematics::PlanOutcome outcome) {
  switch (outcome) {
    case kinematics::PlanOutcome::kExact:
      return v1::PlanPathResponse::EXACT;
    case kinematics::PlanOutcome::kApproximate:
      return v1::PlanPathResponse::APPROXIMATE;
    case kinematics::PlanOutcome::kTimeout:
      return v1::PlanPathResponse::TIMEOUT;
    case kinematics::PlanOutcome::kInvalidStart:
      return v1::PlanPathResponse::INVALID_START;
    case kinematics::PlanOutcome::kInvalidGoal:
      return v1::PlanPathResponse::INVALID_GOAL;
  }
  return v1::PlanPathResponse::OUTCOME_UNSPECIFIED;
}

absl::StatusOr<orchestration::EstimateSource> FromProto(v1::EstimatePoiResponse::Source source,
                                                        absl::string_view field) {
  switch (source) {
    case v1::EstimatePoiResponse::SPHERE:
      return orchestration::EstimateSource::kSphere;
    case v1::EstimatePoiResponse::GROUND:
      return orchestration::EstimateSource::kGround;
    case v1::EstimatePoiResponse::REACH_FALLBACK:
      return orchestration::EstimateSource::kReachFallback;
    default:
      return Unknown(field, source, "POI estimate source");
  }
}

v1::EstimatePoiResponse::Source ToProto(orchestration::EstimateSource source) {
  switch (source) {
    case orchestration::EstimateSource::kSphere:
      return v1::EstimatePoiResponse::SPHERE;
    case orchestration::EstimateSource::kGround:
      return v1::EstimatePoiResponse::GROUND;
    case orchestration::EstimateSource::kReachFallback:
      return v1::EstimatePoiResponse::REACH_FALLBACK;
  }
  return v1::EstimatePoiResponse::SOURCE_UNSPECIFIED;
}

v1::EstimatePoiResponse::Source ToProto(perception::PoiEstimate::Source source) {
  switch (source) {
    case perception::PoiEstimate::Source::kSphere:
      return v1::EstimatePoiResponse::SPHERE;
    case perception::PoiEstimate::Source::kGround:
      return v1::EstimatePoiResponse::GROUND;
    case perception::PoiEstimate::Source::kReachFallback:
      return v1::EstimatePoiResponse::REACH_FALLBACK;
  }
  return v1::EstimatePoiResponse::SOURCE_UNSPECIFIED;
}

absl::StatusOr<orchestration::CastMode> FromProto(v1::CastRayRequest::Mode mode,
                                                  absl::string_view field) {
  switch (mode) {
    case v1::CastRayRequest::MODE_UNSPECIFIED:  // the .proto: REFINED.
    case v1::CastRayRequest::REFINED:
      return orchestration::CastMode::kRefined;
    case v1::CastRayRequest::PAPER:
      return orchestration::CastMode::kPaper;
    default:
      return Unknown(field, mode, "ray cast mode");
  }
}

v1::CastRayRequest::Mode ToProto(orchestration::CastMode mode) {
  switch (mode) {
    case orchestration::CastMode::kPaper:
      return v1::CastRayRequest::PAPER;
    case orchestration::CastMode::kRefined:
      return v1::CastRayRequest::REFINED;
  }
  return v1::CastRayRequest::MODE_UNSPECIFIED;
}

absl::StatusOr<orchestration::Stage> FromProto(v1::Stage stage, absl::string_view field) {
  using orchestration::Stage;
  switch (stage) {
    case v1::RAY:
      return Stage::kRay;
    case v1::ESTIMATE:
      return Stage::kEstimate;
    case v1::AIM:
      return Stage::kAim;
    case v1::SCAN:
      return Stage::kScan;
    case v1::REFINE:
      return Stage::kRefine;
    case v1::GOAL:
      return Stage::kGoal;
    case v1::IK:
      return Stage::kIk;
    case v1::PLAN:
      return Stage::kPlan;
    case v1::MOVE:
      return Stage::kMove;
    case v1::DONE:
      return Stage::kDone;
    case v1::APPROACH:
      return Stage::kApproach;
    default:
      return Unknown(field, stage, "stage");
  }
}

v1::Stage ToProto(orchestration::Stage stage) {
  using orchestration::Stage;
  switch (stage) {
    case Stage::kRay:
      return v1::RAY;
    case Stage::kEstimate:
      return v1::ESTIMATE;
    case Stage::kAim:
      return v1::AIM;
    case Stage::kScan:
      return v1::SCAN;
    case Stage::kRefine:
      return v1::REFINE;
    case Stage::kGoal:
      return v1::GOAL;
    case Stage::kIk:
      return v1::IK;
    case Stage::kPlan:
      return v1::PLAN;
    case Stage::kMove:
      return v1::MOVE;
    case Stage::kDone:
      return v1::DONE;
    case Stage::kApproach:
      return v1::APPROACH;
  }
  return v1::STAGE_UNSPECIFIED;
}

absl::StatusOr<orchestration::Reach> FromProto(v1::Reach reach, absl::string_view field) {
  switch (reach) {
    case v1::REACH_NO_SURFACE:
      return orchestration::Reach::kNoSurface;
    case v1::REACH_NOW:
      return orchestration::Reach::kNow;
    case v1::REACH_AFTER_APPROACH:
      return orchestration::Reach::kAfterApproach;
    case v1::REACH_BEYOND:
      return orchestration::Reach::kBeyond;
    default:
      return Unknown(field, reach, "reach class");
  }
}

v1::Reach ToProto(orchestration::Reach reach) {
  switch (reach) {
    case orchestration::Reach::kNoSurface:
      return v1::REACH_NO_SURFACE;
    case orchestration::Reach::kNow:
      return v1::REACH_NOW;
    case orchestration::Reach::kAfterApproach:
      return v1::REACH_AFTER_APPROACH;
    case orchestration::Reach::kBeyond:
      return v1::REACH_BEYOND;
  }
  return v1::REACH_UNSPECIFIED;
}

}  // namespace designate::wire
