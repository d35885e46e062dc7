#pragma once

// The wire form of a camera calibration (designate.v1.CameraInfo, ROS sensor_msgs/CameraInfo's
// fields) to and from camera::CameraCalibration. One place, so every service and client reads
// a calibration the same way.

#include "absl/status/statusor.h"
#include "designate/v1/common.pb.h"
#include "libs/camera/camera_model.h"

namespace designate::wire {

/// The calibration's fields into `info` (frame_id is the caller's). An unset P (all zeros) is sent
/// as [K | 0], the way ROS fills it for a monocular camera.
void ToProto(const camera::CameraCalibration& calibration, v1::CameraInfo* info);

/// `info` as a calibration, field by field, no checks (an empty distortion model reads as
/// plumb_bob; K, R and P are taken only when they have 9, 9 and 12 values).
camera::CameraCalibration CalibrationFromProto(const v1::CameraInfo& info);

/// `info` as a camera model: INVALID_ARGUMENT naming the field when it does not make one.
absl::StatusOr<camera::CameraModel> CameraModelFromProto(const v1::CameraInfo& info);

}  // namespace designate::wire
