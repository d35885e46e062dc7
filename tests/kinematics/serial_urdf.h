#pragma once

// Synthetic serial arms for the closed-form IK tests: a URDF string from joint origins and axes
// (identity link rotations, so each axis is given in the base frame directions). They let the
// tests cover every structure without ../shared.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"

namespace designate::testing {

struct SerialJoint {
  Eigen::Vector3d xyz;   // origin in the previous link, metres.
  Eigen::Vector3d axis;  // unit direction.
  double lower = -3.0, upper = 3.0;
  bool prismatic = false;
};

/// Links link0 .. link<n> and a fixed tool link "tool" 0.1 m along x from the last.
inline std::string SerialUrdf(const std::vector<SerialJoint>& joints) {
  std::string urdf = "<robot name=\"serial\"><link name=\"link0\"/>";
  for (size_t i = 0; i < joints.size(); ++i) {
    const SerialJoint& j = joints[i];
    absl::StrAppend(&urdf, "<link name=\"link", i + 1, "\"/><joint name=\"joint", i + 1,
                    "\" type=\"", j.prismatic ? "prismatic" : "revolute", "\"><parent link=\"link",
                    i, "\"/><child link=\"link", i + 1, "\"/><origin xyz=\"", j.xyz.x(), " ",
                    j.xyz.y(), " ", j.xyz.z(), "\"/><axis xyz=\"", j.axis.x(), " ", j.axis.y(), " ",
                    j.axis.z(), "\"/><limit lower=\"", j.lower, "\" upper=\"", j.upper,
                    "\" effort=\"1\" velocity=\"1\"/></joint>");
  }
  absl::StrAppend(&urdf, "<link name=\"tool\"/><joint name=\"tool_joint\" type=\"fixed\">",
                  "<parent link=\"link", joints.size(), "\"/><child link=\"tool\"/>",
                  "<origin xyz=\"0.1 0 0\"/></joint></robot>");
  return urdf;
}

}  // namespace designate::testing
