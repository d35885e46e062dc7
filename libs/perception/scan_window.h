#pragma once

// The scan window of SPEC step 5: pan-tilt angles that aim a tilting 2D sensor at the POI
// estimate, and the tilt range over which its scan plane passes through every point of the
// ray's segment inside the workspace sphere (plus a margin at both ends). Works from the URDF:
// the PTU joints and the sensor link can sit anywhere in the tree, with any mount offsets.
//
// Frames: the estimate and the segment are in the map frame M (a link of the model); q holds
// every joint in the model's order. The sensor's scan plane is its x-y plane, its boresight +x.

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "libs/robot_model/robot_model.h"

namespace designate::perception {

struct ScanWindowRequest {
  Eigen::VectorXd q;                    // the robot now.
  int pan_index = -1, tilt_index = -1;  // the PTU's entries in q.
  int sensor_link = -1, map_link = -1;
  Eigen::Vector3d p_MEstimate_M = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_MNear_M = Eigen::Vector3d::Zero();  // the segment's ends (equal to the
  Eigen::Vector3d p_MFar_M = Eigen::Vector3d::Zero();   // estimate when there is none).
  double margin_m = 0.15;
};

struct ScanWindow {
  double pan = 0.0, tilt_min = 0.0, tilt_max = 0.0;  // rad.
  bool clamped = false;                              // cut at a tilt limit.
};

/// INVALID_ARGUMENT for indices that are not the model's or values that are not finite;
/// FAILED_PRECONDITION when the sensor cannot be aimed at the estimate.
absl::StatusOr<ScanWindow> PlanScanWindow(const robot_model::RobotModel& model,
                                          const ScanWindowRequest& request);

}  // namespace designate::perception
