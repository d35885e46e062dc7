#include "services/hardware_gateway/proto_convert.h"

#include <cstring>

#include "absl/strings/str_cat.h"
#include "proto/wire/convert.h"

namespace designate::gateway_service {

void ToJointState(const hardware::JointSnapshot& snapshot, v1::JointState* out) {
  out->mutable_header()->set_stamp_ns(snapshot.stamp_ns);
  for (size_t i = 0; i < snapshot.names.size(); ++i) {
    out->add_name(snapshot.names[i]);
    out->add_position(snapshot.positions[i]);
    out->add_velocity(snapshot.velocities[i]);
  }
}

absl::StatusOr<hardware::ArmTrajectory> FromProto(const v1::JointTrajectory& trajectory) {
  if (absl::Status s = wire::CheckTrajectoryValues(trajectory); !s.ok()) return s;
  hardware::ArmTrajectory out;
  out.joint_names.assign(trajectory.joint_names().begin(), trajectory.joint_names().end());
  const int n = trajectory.joint_names_size();
  for (const v1::JointTrajectoryPoint& point : trajectory.points()) {
    out.times_s.push_back(static_cast<double>(point.time_from_start_ns()) * 1e-9);
    out.positions.push_back(Eigen::Map<const Eigen::VectorXd>(point.positions().data(), n));
  }
  return out;
}

void FillXyzLayout(v1::PointCloud* layout) {
  const char* names[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    v1::PointField* field = layout->add_fields();
    field->set_name(names[i]);
    field->set_offset(4 * i);
    field->set_datatype(v1::PointField::FLOAT32);
    field->set_count(1);
  }
  layout->set_point_step(12);
  layout->set_is_bigendian(false);
  layout->set_is_dense(true);
}

void AppendXyz(const std::vector<Eigen::Vector3f>& points, std::string* data) {
  const size_t start = data->size();
  data->resize(start + points.size() * 12);
  for (size_t i = 0; i < points.size(); ++i)
    std::memcpy(&(*data)[start + 12 * i], points[i].data(), 12);
}

}  // namespace designate::gateway_service
