// ../shared/clouds/milk.pcd (a real Kinect-style capture of a milk carton) loads, and a ray
// through the carton hits it.
#include <gtest/gtest.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include "libs/perception/ray_cast.h"
#include "tests/support/shared_data.h"

namespace designate::perception {
namespace {

TEST(MilkCloudTest, ARayThroughTheCartonHitsIt) {
  DESIGNATE_SKIP_WITHOUT_SHARED("clouds/milk.pcd");
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(designate::testing::SharedDir() + "/clouds/milk.pcd", cloud), 0);
  std::vector<Eigen::Vector3f> points;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9), hi = -lo;
  for (const auto& p : cloud) {
    points.push_back(p.getVector3fMap());
    centroid += p.getVector3fMap().cast<double>();
    lo = lo.cwiseMin(p.getVector3fMap());
    hi = hi.cwiseMax(p.getVector3fMap());
  }
  centroid /= points.size();
  ASSERT_EQ(points.size(), 13704u);
  absl::StatusOr<std::unique_ptr<VoxelMap>> map = VoxelMap::Create({.resolution_m = 0.01});
  ASSERT_TRUE(map.ok());
  ASSERT_TRUE((*map)->Insert(points, 1).ok());
  // From the sensor (the file's viewpoint, the origin) through the centroid and through points
  // of the carton: the first surface along each ray is the carton's.
  std::vector<Eigen::Vector3d> targets = {centroid};
  for (size_t i = 0; i < points.size(); i += 1500) targets.push_back(points[i].cast<double>());
  for (const Eigen::Vector3d& target : targets) {
    for (const CastMode mode : {CastMode::kPaper, CastMode::kRefined}) {
      absl::StatusOr<CastResult> hit =
          CastRay(**map, Eigen::Vector3d::Zero(), target, {.mode = mode, .min_points = 3});
      ASSERT_TRUE(hit.ok()) << target.transpose() << ": " << hit.status();
      EXPECT_LT(hit->distance_m, target.norm() + 0.02);
      const Eigen::Vector3f p = hit->p_MPoi_M.cast<float>();
      EXPECT_TRUE((p.array() >= lo.array() - 0.02f).all() &&
                  (p.array() <= hi.array() + 0.02f).all())
          << "hit " << p.transpose() << " outside the carton's box";
    }
  }
}

}  // namespace
}  // namespace designate::perception
