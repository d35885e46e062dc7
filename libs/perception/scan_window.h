#pragma once

// The scan window of SPEC step 5: pan-tilt angles that aim a tilting 2D sensor at the POI
// estimate, and the tilt range over which its scan plane passes through every point of the
// ray's segment inside the workspace sphere (plus a margin at both ends). Works from the URDF:
// the PTU joints and the sensor link can sit anywhere in the tree, with any mount offsets.
//
// Frames: the estimate and the segment are in the map frame M (a link of the model); q holds
// every joint in the model's order. The sensor's scan plane is its x-y plane, its boresight +x.

#include <Eigen/Geometry>
#include <string>

#include "absl/status/statusor.h"
#include "libs/geometry/sensor_view.h"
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
  double min_range_rad = 0.02;  // the window is at least this wide, inside the tilt limits.
};

struct ScanWindow {
  double pan = 0.0, tilt_min = 0.0, tilt_max = 0.0;  // rad.
  bool clamped = false;                              // cut at a tilt limit.
};

/// INVALID_ARGUMENT for indices that are not the model's or values that are not finite;
/// FAILED_PRECONDITION when the sensor cannot be aimed at the estimate.
absl::StatusOr<ScanWindow> PlanScanWindow(const robot_model::RobotModel& model,
                                          const ScanWindowRequest& request);

/// A sensor that takes a whole frame (fixed_3d, pointed_3d) and the ray's segment it must see.
struct FrameSensorRequest {
  Eigen::VectorXd q;      // the robot now.
  std::string sensor_id;  // for messages.
  geometry::SensorKind kind = geometry::SensorKind::kFixed3d;
  int mount_link = -1;                                     // the link S is fixed to.
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();  // S in that link.
  geometry::FieldOfView view;                              // in S.
  int pan_index = -1, tilt_index = -1;                     // pointed_3d: the PTU's entries in q.
  int map_link = -1;
  Eigen::Vector3d p_MEstimate_M = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_MNear_M = Eigen::Vector3d::Zero();    // the segment's ends (equal to the
  Eigen::Vector3d p_MFar_M = Eigen::Vector3d::Zero();     // estimate when there is none).
  Eigen::Vector3d p_MOrigin_M = Eigen::Vector3d::Zero();  // the ray's origin: the clicked camera.
  /// The segment may go unseen from its near end up to this far from the camera: a sensor beside
  /// the camera cannot see its own first half metre (a depth camera's minimum range), and a
  /// surface that near the camera would fill its image rather than be clicked. 0: all of it.
  double max_unseen_near_m = 0.6;
};

struct FramePlan {
  bool aim = false;              // true: point the PTU at pan, tilt first.
  double pan = 0.0, tilt = 0.0;  // rad: the PTU's target (pointed_3d), or where it is.
  std::string message;           // what was decided, naming the sensor.
  double unseen_near_m = 0;      // how far from the camera the seen part of the segment starts.
};

/// Whether the sensor sees the segment from q (then no aim), and for a pointed_3d sensor
/// otherwise the PTU angles that put the estimate on its boresight and the segment in view. "Sees"
/// means every sample of the segment from its far end back to within max_unseen_near_m of the
/// camera is in view.
/// FAILED_PRECONDITION naming the sensor when the segment is outside its view (fixed_3d) or
/// cannot be brought into it within the PTU's limits (pointed_3d); INVALID_ARGUMENT for indices
/// that are not the model's, an invalid view, or values that are not finite.
absl::StatusOr<FramePlan> PlanFrameSensor(const robot_model::RobotModel& model,
                                          const FrameSensorRequest& request);

}  // namespace designate::perception
