#pragma once

// A path planner's outcome, after OMPL's PlannerStatus. Header-only, so that code which only
// branches on an outcome (the orchestration library) needs no planner linked in.

namespace designate::kinematics {

enum class PlanOutcome { kExact, kApproximate, kTimeout, kInvalidStart, kInvalidGoal };

/// "EXACT", "APPROXIMATE", "TIMEOUT", "INVALID_START", "INVALID_GOAL" (the API's names).
inline const char* PlanOutcomeName(PlanOutcome outcome) {
  switch (outcome) {
    case PlanOutcome::kExact:
      return "EXACT";
    case PlanOutcome::kApproximate:
      return "APPROXIMATE";
    case PlanOutcome::kTimeout:
      return "TIMEOUT";
    case PlanOutcome::kInvalidStart:
      return "INVALID_START";
    case PlanOutcome::kInvalidGoal:
      return "INVALID_GOAL";
  }
  return "OUTCOME_UNSPECIFIED";
}

}  // namespace designate::kinematics
