#include "libs/perception/voxel_map.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "libs/perception/ray_cast.h"

namespace designate::perception {
namespace {

using ::testing::HasSubstr;

std::unique_ptr<VoxelMap> MakeMap(double resolution = 0.1, double half_extent = 2.0) {
  absl::StatusOr<std::unique_ptr<VoxelMap>> map =
      VoxelMap::Create({.resolution_m = resolution, .half_extent_m = half_extent});
  EXPECT_TRUE(map.ok()) << map.status();
  return *std::move(map);
}

// How closely the map keeps a point: within 1/131072 of a voxel's side, plus the float's rounding
// (a 65536th is a generous bound on both at these coordinates).
double KeptTo(double resolution) { return resolution / 65536; }

bool Near(const Eigen::Vector3f& a, const Eigen::Vector3f& b, double tolerance) {
  return ((a - b).cwiseAbs().array() <= tolerance).all();
}

// Every point of `inserted` has its own point in `kept`, within the tolerance, and nothing is left
// over (points a micrometre apart may pair either way; the count still has to match).
void ExpectSamePoints(std::vector<Eigen::Vector3f> kept, std::vector<Eigen::Vector3f> inserted,
                      double tolerance) {
  ASSERT_EQ(kept.size(), inserted.size());
  auto by_x = [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) { return a.x() < b.x(); };
  std::sort(kept.begin(), kept.end(), by_x);
  std::vector<bool> used(kept.size(), false);
  for (const Eigen::Vector3f& p : inserted) {
    auto k =
        std::lower_bound(kept.begin(), kept.end(), Eigen::Vector3f(p.x() - tolerance, 0, 0), by_x) -
        kept.begin();
    while (k < static_cast<long>(kept.size()) && kept[k].x() <= p.x() + tolerance &&
           (used[k] || !Near(kept[k], p, tolerance))) {
      ++k;
    }
    ASSERT_TRUE(k < static_cast<long>(kept.size()) && kept[k].x() <= p.x() + tolerance)
        << "no kept point within " << tolerance << " m of " << p.transpose();
    used[k] = true;
  }
}

std::vector<Eigen::Vector3f> PointsOf(const std::vector<VoxelMap::MapPoint>& map_points) {
  std::vector<Eigen::Vector3f> points;
  for (const VoxelMap::MapPoint& point : map_points) points.push_back(point.p_M);
  return points;
}

// Brute force over every point: group by voxel key, test each occupied voxel's box against the
// ray, take the first (by entry distance) with min_points, and in it the point nearest the origin.
struct BruteForce {
  bool found = false;
  Eigen::Vector3d center;
  int point = -1;
};

BruteForce BruteForceCast(const std::vector<Eigen::Vector3f>& points,
                          const Eigen::Vector3d& grid_origin, double res, const Eigen::Vector3d& o,
                          const Eigen::Vector3d& d, int min_points) {
  std::map<std::tuple<long, long, long>, std::vector<int>> voxels;
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    const Eigen::Vector3d k = ((points[i].cast<double>() - grid_origin) / res).array().floor();
    voxels[{static_cast<long>(k.x()), static_cast<long>(k.y()), static_cast<long>(k.z())}]
        .push_back(i);
  }
  double best_t = std::numeric_limits<double>::infinity();
  BruteForce result;
  for (const auto& [key, indices] : voxels) {
    if (static_cast<int>(indices.size()) < min_points) continue;
    const Eigen::Vector3d lo =
        grid_origin + res * Eigen::Vector3d(std::get<0>(key), std::get<1>(key), std::get<2>(key));
    const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(res);
    double t0 = 0, t1 = std::numeric_limits<double>::infinity();
    bool hit = true;
    for (int a = 0; a < 3 && hit; ++a) {
      double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      hit = t0 <= t1;
    }
    if (!hit || t0 >= best_t) continue;
    best_t = t0;
    result.found = true;
    result.center = (lo + hi) / 2;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (int i : indices) {
      const double d2 = (points[i].cast<double>() - o).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        result.point = i;
      }
    }
  }
  return result;
}

// Random clouds: a few dense patches and scattered points, kept off voxel boundaries so voxel
// membership is unambiguous in float arithmetic.
std::vector<Eigen::Vector3f> RandomCloud(std::mt19937& rng, double res) {
  std::uniform_real_distribution<double> u(-1.5, 1.5), small(-0.15, 0.15);
  std::vector<Eigen::Vector3f> points;
  const auto keep = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d f = (p / res).array() - (p / res).array().floor();
    if ((f.array() < 1e-3).any() || (f.array() > 1 - 1e-3).any()) return;
    points.push_back(p.cast<float>());
  };
  for (int patch = 0; patch < 8; ++patch) {
    const Eigen::Vector3d c(u(rng), u(rng), u(rng));
    for (int i = 0; i < 400; ++i) keep(c + Eigen::Vector3d(small(rng), small(rng), small(rng)));
  }
  for (int i = 0; i < 2000; ++i) keep(Eigen::Vector3d(u(rng), u(rng), u(rng)));
  return points;
}

TEST(VoxelMapTest, CastAgreesWithBruteForceOnRandomRaysAndClouds) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1, 1);
  int rays = 0, hits = 0;
  for (int cloud = 0; cloud < 10; ++cloud) {
    const double res = cloud % 2 == 0 ? 0.1 : 0.0762;
    std::unique_ptr<VoxelMap> map = MakeMap(res, 2.0);
    const std::vector<Eigen::Vector3f> points = RandomCloud(rng, res);
    ASSERT_TRUE(map->Insert(points, 1).ok());
    ASSERT_EQ(map->Stats().points, points.size());
    for (int r = 0; r < 110; ++r, ++rays) {
      // Origins inside and outside the map's box (PCL's trap), towards the cloud.
      const double reach = r % 3 == 0 ? 3.5 : 1.0;
      const Eigen::Vector3d o = reach * Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      const Eigen::Vector3d d = (Eigen::Vector3d(u(rng), u(rng), u(rng)) - o).normalized();
      const int min_points = 1 + r % 6;
      const BruteForce expected = BruteForceCast(points, map->grid_origin(), res, o, d, min_points);
      absl::StatusOr<CastResult> cast =
          CastRay(*map, o, d, {.mode = CastMode::kPaper, .min_points = min_points});
      ASSERT_EQ(cast.ok(), expected.found) << "ray " << rays << ": " << cast.status();
      if (!expected.found) {
        EXPECT_EQ(cast.status().code(), absl::StatusCode::kNotFound);
        continue;
      }
      ++hits;
      EXPECT_LT((cast->voxel_center_M - expected.center).norm(), 1e-6) << "ray " << rays;
      // Indices are the map's own handles (not insertion order): compare the points.
      EXPECT_TRUE(Near(map->point(static_cast<int>(cast->point_index)), points[expected.point],
                       KeptTo(res)))
          << "ray " << rays;
      EXPECT_EQ(cast->p_MPoi_M, map->point(static_cast<int>(cast->point_index)).cast<double>());
    }
  }
  EXPECT_GE(rays, 1000);
  EXPECT_GT(hits, 200);
}

// A point is kept as its place in its voxel (16 bits an axis): within 1/131072 of the voxel's side
// and the float's rounding of where it lands, at any resolution and far from the origin.
TEST(VoxelMapTest, APointIsKeptWithinA131072thOfItsVoxelsSide) {
  std::mt19937 rng(7);
  for (const double res : {0.005, 0.0762, 0.5, 2.0}) {
    std::unique_ptr<VoxelMap> map = MakeMap(res, 50.0);
    std::uniform_real_distribution<float> u(-49.0f, 49.0f);
    std::vector<Eigen::Vector3f> points;
    for (int i = 0; i < 2000; ++i) points.emplace_back(u(rng), u(rng), u(rng));
    ASSERT_TRUE(map->Insert(points, 1).ok());
    const double float_step = 49.0 * std::numeric_limits<float>::epsilon();
    ExpectSamePoints(PointsOf(map->PointsNear(Eigen::Vector3d::Zero(), 100.0)), points,
                     res / 131072 + float_step);
  }
}

// A visit that stops is given the voxels CrossedVoxels lists, in its order, up to the stop.
TEST(VoxelMapTest, VisitingCrossedVoxelsStopsWhereTheVisitSays) {
  std::mt19937 rng(9);
  std::unique_ptr<VoxelMap> map = MakeMap(0.1, 2.0);
  ASSERT_TRUE(map->Insert(RandomCloud(rng, 0.1), 1).ok());
  const Eigen::Vector3d o(-1.9, -1.7, -1.8), d = Eigen::Vector3d(1, 0.9, 0.95).normalized();
  const std::vector<VoxelMap::CrossedVoxel> all = map->CrossedVoxels(o, d);
  ASSERT_GE(all.size(), 4u);
  for (size_t stop = 1; stop <= all.size(); stop += 3) {
    std::vector<VoxelMap::CrossedVoxel> visited;
    map->VisitCrossedVoxels(o, d, 0.0, [&](VoxelMap::CrossedVoxel& voxel) {
      visited.push_back(voxel);
      return visited.size() < stop;
    });
    ASSERT_EQ(visited.size(), stop);
    for (size_t k = 0; k < stop; ++k) {
      EXPECT_EQ(visited[k].center_M, all[k].center_M) << "voxel " << k;
      EXPECT_EQ(visited[k].t_enter, all[k].t_enter) << "voxel " << k;
      ASSERT_EQ(visited[k].points.size(), all[k].points.size()) << "voxel " << k;
      for (size_t i = 0; i < all[k].points.size(); ++i) {
        EXPECT_EQ(visited[k].points[i].index, all[k].points[i].index);
        EXPECT_EQ(visited[k].points[i].p_M, map->point(all[k].points[i].index));
      }
    }
  }
}

TEST(VoxelMapTest, TheGridIsAnchoredAtMultiplesOfTheResolution) {
  std::unique_ptr<VoxelMap> map = MakeMap(0.1, 2.0);
  ASSERT_TRUE(map->Insert({Eigen::Vector3f(0.05f, 0.05f, 0.05f)}, 1).ok());
  ASSERT_TRUE(
      map->Insert({Eigen::Vector3f(1.93f, -1.47f, 0.62f)}, 2).ok());  // does not shift the grid.
  const auto voxels = map->CrossedVoxels(Eigen::Vector3d(-1, 0.05, 0.05), Eigen::Vector3d::UnitX());
  ASSERT_EQ(voxels.size(), 1u);
  EXPECT_TRUE(voxels[0].center_M.isApprox(Eigen::Vector3d(0.05, 0.05, 0.05), 1e-6));
  EXPECT_NEAR(voxels[0].t_enter, 1.0, 1e-9);
}

std::vector<Eigen::Vector3f> NoisyWall(double x, int n, double sigma, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::normal_distribution<double> noise(0, sigma);
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < n; ++i) points.emplace_back(x + noise(rng), u(rng), u(rng));
  return points;
}

// The culled cells and the chains walked side by side find exactly what a test of every map point
// finds (a radius beyond the whole map reads every voxel, one by one), and each found point is
// where point() says.
TEST(VoxelMapTest, PointsNearAgreesWithBruteForce) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1), radius(0.0, 0.4);
  std::unique_ptr<VoxelMap> map = MakeMap(0.0762, 2.0);
  const std::vector<Eigen::Vector3f> points = RandomCloud(rng, 0.0762);
  ASSERT_TRUE(map->Insert(points, 1).ok());
  const std::vector<VoxelMap::MapPoint> every = map->PointsNear(Eigen::Vector3d::Zero(), 100.0);
  ExpectSamePoints(PointsOf(every), points, KeptTo(0.0762));
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d center(u(rng), u(rng), u(rng));
    const double r = radius(rng);
    std::vector<int> expected, found;
    for (const VoxelMap::MapPoint& point : every) {
      if ((point.p_M - center.cast<float>()).squaredNorm() <= static_cast<float>(r * r)) {
        expected.push_back(point.index);
      }
    }
    for (const VoxelMap::MapPoint& point : map->PointsNear(center, r)) {
      found.push_back(point.index);
      EXPECT_EQ(point.p_M, map->point(point.index));
    }
    std::sort(expected.begin(), expected.end());
    std::sort(found.begin(), found.end());
    EXPECT_EQ(found, expected) << "trial " << trial << " about " << center.transpose() << " r "
                               << r;
  }
}

// A narrowed gather skips only cells with no point in its tube and slab: it holds every point of
// the ball that lies in both (tested in double, as a caller would), nothing outside the ball, and
// keeps the order the whole ball's points come in. Tubes and slabs are as thin as a tenth of a
// voxel and as wide as the ball, at every angle, so that many cells are cut and some only just.
TEST(VoxelMapTest, ANarrowedGatherMissesNoPointOfItsTubeAndSlab) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1, 1), width(0.0076, 0.3);
  std::unique_ptr<VoxelMap> map = MakeMap(0.0762, 2.0);
  std::vector<Eigen::Vector3f> cloud;  // dense, a third of it on the cells' faces.
  for (int i = 0; i < 90000; ++i) {
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    if (i % 3 == 0) p[i % 9 / 3] = std::round(p[i % 9 / 3] / 0.0762) * 0.0762;
    cloud.push_back(p.cast<float>());
  }
  ASSERT_TRUE(map->Insert(cloud, 1).ok());
  auto line_distance = [](const Eigen::Vector3d& q, const Eigen::Vector3d& o,
                          const Eigen::Vector3d& d) {
    const Eigen::Vector3d v = q - o;
    return (v - v.dot(d) * d).norm();
  };
  int cut_trials = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d center(u(rng), u(rng), u(rng));
    const double r = 0.25;
    VoxelMap::Narrowing narrowing;  // by turns a tube, a slab, and both.
    if (trial % 3 != 1) {
      narrowing.tube = {{.origin_M = center + Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.1,
                         .direction_M = Eigen::Vector3d(u(rng), u(rng), u(rng)),
                         .radius = width(rng)}};
    }
    if (trial % 3 != 0) {
      narrowing.slab = {{.point_M = center + Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.1,
                         .normal_M = Eigen::Vector3d(u(rng), u(rng), u(rng)),
                         .half_width = width(rng)}};
    }
    const std::vector<VoxelMap::MapPoint> ball = map->PointsNear(center, r);
    const std::vector<VoxelMap::MapPoint> narrowed = map->PointsNear(center, r, narrowing);
    std::vector<int> ball_order, narrowed_order, wanted;
    for (const VoxelMap::MapPoint& point : ball) {
      ball_order.push_back(point.index);
      const Eigen::Vector3d q = point.p_M.cast<double>();
      const auto& tube = narrowing.tube;
      const auto& slab = narrowing.slab;
      if ((!tube ||
           line_distance(q, tube->origin_M, tube->direction_M.normalized()) <= tube->radius) &&
          (!slab ||
           std::abs(slab->normal_M.normalized().dot(q - slab->point_M)) <= slab->half_width)) {
        wanted.push_back(point.index);
      }
    }
    for (const VoxelMap::MapPoint& point : narrowed) narrowed_order.push_back(point.index);
    // The narrowed points, in their order, are a subsequence of the ball's.
    auto next = ball_order.begin();
    for (int index : narrowed_order) {
      next = std::find(next, ball_order.end(), index);
      ASSERT_NE(next, ball_order.end())
          << "trial " << trial << ": point " << index << " is out of the ball or out of order";
    }
    std::sort(narrowed_order.begin(), narrowed_order.end());
    for (int index : wanted) {
      EXPECT_TRUE(std::binary_search(narrowed_order.begin(), narrowed_order.end(), index))
          << "trial " << trial << ": point " << index << " of the tube and slab was skipped";
    }
    cut_trials += narrowed.size() < ball.size();
  }
  EXPECT_GT(cut_trials, 200) << "the narrowing should leave cells out in most trials";
}

// A tube or slab that cannot bound anything (not finite, no direction) narrows nothing.
TEST(VoxelMapTest, ANarrowingThatBoundsNothingReadsTheWholeBall) {
  std::mt19937 rng(29);
  std::unique_ptr<VoxelMap> map = MakeMap(0.0762, 2.0);
  ASSERT_TRUE(map->Insert(RandomCloud(rng, 0.0762), 1).ok());
  const double nan = std::nan("");
  const Eigen::Vector3d center(0.1, -0.2, 0.3);
  const size_t whole = map->PointsNear(center, 0.3).size();
  ASSERT_GT(whole, 0u);
  for (const VoxelMap::Narrowing& narrowing :
       {VoxelMap::Narrowing{.tube = {{.direction_M = Eigen::Vector3d::Zero(), .radius = 0.01}}},
        VoxelMap::Narrowing{.tube = {{.origin_M = Eigen::Vector3d(nan, 0, 0), .radius = 0.01}}},
        VoxelMap::Narrowing{.tube = {{.radius = nan}}},
        VoxelMap::Narrowing{.slab = {{.normal_M = Eigen::Vector3d::Zero(), .half_width = 0.01}}},
        VoxelMap::Narrowing{.slab = {{.half_width = std::numeric_limits<double>::infinity()}}}}) {
    EXPECT_EQ(map->PointsNear(center, 0.3, narrowing).size(), whole);
  }
}

// Insertion reads ahead in chunks (keys first, memory fetched a few points early): a cloud in no
// order, longer than many chunks, with points outside the box among runs of one voxel, keeps
// exactly the points inside and counts the rest.
TEST(VoxelMapTest, AShuffledCloudWithPointsOutsideKeepsExactlyThoseInside) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-2.5f, 2.5f);
  std::vector<Eigen::Vector3f> cloud, inside;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3f p(u(rng), u(rng), u(rng));
    const int run = i % 7 == 0 ? 5 : 1;  // some points repeated: one voxel several times over.
    for (int k = 0; k < run; ++k) cloud.push_back(p);
  }
  std::shuffle(cloud.begin(), cloud.end() - 500, rng);  // the last 500 keep their runs.
  for (const Eigen::Vector3f& p : cloud) {
    if ((p.array().abs() < 2.0f).all()) inside.push_back(p);
  }
  std::unique_ptr<VoxelMap> map = MakeMap(0.1, 2.0);
  absl::StatusOr<uint64_t> outside = map->Insert(cloud, 1);
  ASSERT_TRUE(outside.ok()) << outside.status();
  EXPECT_EQ(*outside, cloud.size() - inside.size());
  EXPECT_EQ(map->Stats().points, inside.size());
  ExpectSamePoints(PointsOf(map->PointsNear(Eigen::Vector3d::Zero(), 4.0)), inside, KeptTo(0.1));
}

// A large cloud in no order is sorted by voxel before it goes in; the map must hold what the same
// points give inserted a little at a time (batches too small to sort), voxel for voxel.
TEST(VoxelMapTest, ACloudInNoOrderKeepsWhatItsPointsGiveInSmallBatches) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> u(-1.99f, 1.99f);
  std::vector<Eigen::Vector3f> cloud;
  for (int i = 0; i < 120000; ++i) cloud.emplace_back(u(rng), u(rng), u(rng));
  for (int i = 0; i < 2000; ++i) cloud.emplace_back(3.0f, 0.0f, 0.0f);  // outside the box.
  std::shuffle(cloud.begin(), cloud.end(), rng);
  std::unique_ptr<VoxelMap> whole = MakeMap(0.1, 2.0), batches = MakeMap(0.1, 2.0);
  absl::StatusOr<uint64_t> outside = whole->Insert(cloud, 1);
  ASSERT_TRUE(outside.ok()) << outside.status();
  EXPECT_EQ(*outside, 2000u);
  for (size_t begin = 0; begin < cloud.size(); begin += 1000) {
    const std::vector<Eigen::Vector3f> batch(cloud.begin() + begin,
                                             cloud.begin() + std::min(cloud.size(), begin + 1000));
    ASSERT_TRUE(batches->Insert(batch, 1).ok());
  }
  EXPECT_EQ(whole->Stats().points, 120000u);
  EXPECT_EQ(whole->Stats().points, batches->Stats().points);
  EXPECT_EQ(whole->Stats().occupied_voxels, batches->Stats().occupied_voxels);
  for (int min_points : {1, 2, 3, 5}) {
    EXPECT_EQ(whole->OccupiedVoxels(min_points), batches->OccupiedVoxels(min_points))
        << "min_points " << min_points;
  }
  auto by_coordinates = [](const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::vector<Eigen::Vector3f> a = PointsOf(whole->PointsNear(Eigen::Vector3d::Zero(), 10.0));
  std::vector<Eigen::Vector3f> b = PointsOf(batches->PointsNear(Eigen::Vector3d::Zero(), 10.0));
  std::sort(a.begin(), a.end(), by_coordinates);
  std::sort(b.begin(), b.end(), by_coordinates);
  EXPECT_EQ(a, b);  // the same points, kept the same way.
}

TEST(VoxelMapTest, AVoxelScannedAgainAndAgainKeepsItsNewestPointsWithinTheLimit) {
  // 100 points in one voxel per scan, scanned 10 times: at most 256 + one scan's points stay, and
  // the newest scan's are among them.
  std::unique_ptr<VoxelMap> map =
      *VoxelMap::Create({.resolution_m = 0.1, .half_extent_m = 2.0, .max_points_per_voxel = 256});
  std::unique_ptr<VoxelMap> unlimited =
      *VoxelMap::Create({.resolution_m = 0.1, .half_extent_m = 2.0, .max_points_per_voxel = 0});
  for (int scan = 0; scan < 10; ++scan) {
    std::vector<Eigen::Vector3f> points;
    for (int i = 0; i < 100; ++i) points.emplace_back(0.01f + 0.0008f * i, 0.05f, 0.01f * scan);
    ASSERT_TRUE(map->Insert(points, scan).ok());
    ASSERT_TRUE(unlimited->Insert(points, scan).ok());
    EXPECT_LE(map->Stats().points, 256u + 100u) << "scan " << scan;
    EXPECT_EQ(map->Stats().occupied_voxels, 1u);
    const std::vector<Eigen::Vector3f> kept =
        PointsOf(map->PointsNear(Eigen::Vector3d(0.05, 0.05, 0.05), 0.2));
    for (const Eigen::Vector3f& p : points) {
      EXPECT_TRUE(std::any_of(kept.begin(), kept.end(),
                              [&](const Eigen::Vector3f& k) { return Near(k, p, KeptTo(0.1)); }))
          << "scan " << scan;
    }
  }
  EXPECT_GE(map->Stats().points, 256u);
  EXPECT_EQ(unlimited->Stats().points, 1000u);
}

TEST(VoxelMapTest, ARayInVoxelBoundaryPlanesCrossesTheVoxelsOnBothSides) {
  // The ray runs along x in the planes y = 0 and z = 0 (both voxel boundaries); each of the four
  // voxels around it holds points on one side only.
  std::unique_ptr<VoxelMap> map = MakeMap(0.1, 2.0);
  const std::vector<Eigen::Vector3f> points = {{0.55f, -0.05f, -0.05f},
                                               {0.75f, 0.05f, -0.05f},
                                               {0.95f, -0.05f, 0.05f},
                                               {1.15f, 0.05f, 0.05f}};
  ASSERT_TRUE(map->Insert(points, 1).ok());
  const std::vector<VoxelMap::CrossedVoxel> crossed =
      map->CrossedVoxels(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX());
  ASSERT_EQ(crossed.size(), 4u);
  for (size_t i = 0; i < crossed.size(); ++i) {
    ASSERT_EQ(crossed[i].points.size(), 1u) << "voxel " << i;
    EXPECT_TRUE(Near(crossed[i].points[0].p_M, points[i], KeptTo(0.1))) << "voxel " << i;
    if (i > 0) {
      EXPECT_GT(crossed[i].t_enter, crossed[i - 1].t_enter);
    }
  }
  absl::StatusOr<CastResult> cast = CastRay(*map, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(),
                                            {.mode = CastMode::kPaper, .min_points = 1});
  ASSERT_TRUE(cast.ok()) << cast.status();
  EXPECT_NEAR(cast->voxel_center_M.x(), 0.55, 1e-9);
}

TEST(VoxelMapTest, IsolatedOutliersInFrontAreSkippedAndTheSurfaceIsFound) {
  std::mt19937 rng(1);
  std::unique_ptr<VoxelMap> map = MakeMap(0.0762, 5.0);
  std::vector<Eigen::Vector3f> points = NoisyWall(2.0, 20000, 0.01, rng);
  for (float x : {0.5f, 1.0f, 1.5f}) points.emplace_back(x, 0.02f, 0.02f);  // dust on the ray.
  ASSERT_TRUE(map->Insert(points, 1).ok());
  for (const CastMode mode : {CastMode::kPaper, CastMode::kRefined}) {
    absl::StatusOr<CastResult> cast =
        CastRay(*map, Eigen::Vector3d(0, 0.02, 0.02), Eigen::Vector3d::UnitX(), {.mode = mode});
    ASSERT_TRUE(cast.ok()) << cast.status();
    EXPECT_GE(cast->voxels_rejected, 3);  // the dust, and maybe a sparse voxel of the wall's noise.
    EXPECT_NEAR(cast->p_MPoi_M.x(), 2.0, mode == CastMode::kRefined ? 0.005 : 0.04);
    if (mode == CastMode::kRefined) {
      EXPECT_TRUE(cast->refined);
      EXPECT_LT((cast->p_MPoi_M.tail<2>() - Eigen::Vector2d(0.02, 0.02)).norm(),
                1e-9);  // on the ray.
      EXPECT_GT(cast->confidence, 0.5);
    }
  }
  // With min_points 1 the first dust grain wins.
  absl::StatusOr<CastResult> noisy =
      CastRay(*map, Eigen::Vector3d(0, 0.02, 0.02), Eigen::Vector3d::UnitX(),
              {.mode = CastMode::kPaper, .min_points = 1});
  ASSERT_TRUE(noisy.ok());
  EXPECT_NEAR(noisy->p_MPoi_M.x(), 0.5, 1e-6);
}

TEST(VoxelMapTest, ErrorsNameTheProblemAndRejectedInsertionsChangeNothing) {
  std::unique_ptr<VoxelMap> map = MakeMap();
  absl::StatusOr<CastResult> empty =
      CastRay(*map, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), {});
  EXPECT_EQ(empty.status().code(), absl::StatusCode::kFailedPrecondition);
  ASSERT_TRUE(map->Insert({Eigen::Vector3f(1.05f, 0.05f, 0.05f)}, 1).ok());
  EXPECT_EQ(CastRay(*map, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(CastRay(*map, Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::UnitX(), {}).status().code(),
            absl::StatusCode::kInvalidArgument);
  const absl::Status miss =
      CastRay(*map, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), {}).status();
  EXPECT_EQ(miss.code(), absl::StatusCode::kNotFound);
  const absl::Status sparse =
      CastRay(*map, Eigen::Vector3d(0, 0.05, 0.05), Eigen::Vector3d::UnitX(), {}).status();
  EXPECT_EQ(sparse.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(std::string(sparse.message()),
              HasSubstr("crossed 1 occupied voxels, 1 of them under min_points 5"));

  const MapStats before = map->Stats();
  EXPECT_EQ(map->Insert({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(NAN, 0, 0)}, 2).status().code(),
            absl::StatusCode::kInvalidArgument);
  absl::StatusOr<std::unique_ptr<VoxelMap>> small =
      VoxelMap::Create({.resolution_m = 0.1, .max_points = 3});
  ASSERT_TRUE(small.ok());
  ASSERT_TRUE((*small)->Insert({Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.5f, 0, 0)}, 1).ok());
  EXPECT_EQ(
      (*small)->Insert({Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(2, 0, 0)}, 2).status().code(),
      absl::StatusCode::kResourceExhausted);
  EXPECT_EQ((*small)->Stats().points, 2u);
  EXPECT_EQ(map->Stats().points, before.points);
  EXPECT_EQ(map->Stats().scans, before.scans);
  // Points outside the box are dropped and counted.
  absl::StatusOr<uint64_t> outside = map->Insert({Eigen::Vector3f(100, 0, 0)}, 3);
  ASSERT_TRUE(outside.ok());
  EXPECT_EQ(*outside, 1u);
}

TEST(VoxelMapTest, OldScansAgeOutAndClearEmpties) {
  absl::StatusOr<std::unique_ptr<VoxelMap>> map =
      VoxelMap::Create({.resolution_m = 0.1, .max_scan_age_s = 1.0});
  ASSERT_TRUE(map.ok());
  ASSERT_TRUE((*map)->Insert({Eigen::Vector3f(1, 0, 0)}, 0).ok());
  ASSERT_TRUE(
      (*map)->Insert({Eigen::Vector3f(2, 0, 0), Eigen::Vector3f(2, 0.5f, 0)}, 500'000'000).ok());
  EXPECT_EQ((*map)->Stats().points, 3u);
  ASSERT_TRUE((*map)->Insert({Eigen::Vector3f(3, 0, 0)}, 2'000'000'000).ok());
  const MapStats stats = (*map)->Stats();
  EXPECT_EQ(stats.points, 1u);  // both older scans are more than 1 s behind the newest.
  EXPECT_EQ(stats.scans, 1u);
  EXPECT_EQ(stats.newest_scan_stamp_ns, 2'000'000'000);
  (*map)->Clear();
  EXPECT_EQ((*map)->Stats().points, 0u);
}

// A ray passes by empty bricks of cells without looking at their cells: as scans age out, empty
// their voxels and so whole bricks, and as new ones fill other bricks, every cast finds what a
// test of the points still in the map finds.
TEST(VoxelMapTest, RaysSeeWhatARollingMapStillHoldsAndNothingItDropped) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1, 1);
  absl::StatusOr<std::unique_ptr<VoxelMap>> map =
      VoxelMap::Create({.resolution_m = 0.1, .half_extent_m = 4.0, .max_scan_age_s = 1.0});
  ASSERT_TRUE(map.ok());
  std::vector<std::pair<int64_t, std::vector<Eigen::Vector3f>>> scans;
  int hits = 0;
  for (int k = 0; k < 12; ++k) {
    if (k == 8) {  // and a map emptied by Clear fills again.
      (*map)->Clear();
      scans.clear();
    }
    // Each scan a patch somewhere in 2.4 m (bricks are 0.8 m), now and then on an older one's.
    const Eigen::Vector3d center = 1.2 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    std::vector<Eigen::Vector3f> points;
    for (int i = 0; i < 300; ++i) {
      points.push_back((center + 0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng))).cast<float>());
    }
    const int64_t stamp = k * 600'000'000LL;
    ASSERT_TRUE((*map)->Insert(points, stamp).ok());
    scans.push_back({stamp, points});
    std::erase_if(scans, [&](const auto& scan) { return scan.first < stamp - 1'000'000'000; });
    std::vector<Eigen::Vector3f> live;
    for (const auto& [scan_stamp, scan_points] : scans) {
      live.insert(live.end(), scan_points.begin(), scan_points.end());
    }
    ASSERT_EQ((*map)->Stats().points, live.size()) << "after scan " << k;
    for (int r = 0; r < 60; ++r) {
      const Eigen::Vector3d o = 3.5 * Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      const Eigen::Vector3d target =
          r % 2 == 0 ? Eigen::Vector3d(live[rng() % live.size()].cast<double>())
                     : Eigen::Vector3d(1.5 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
      const Eigen::Vector3d d = (target - o).normalized();
      const BruteForce expected = BruteForceCast(live, (*map)->grid_origin(), 0.1, o, d, 1);
      absl::StatusOr<CastResult> cast =
          CastRay(**map, o, d, {.mode = CastMode::kPaper, .min_points = 1});
      ASSERT_EQ(cast.ok(), expected.found) << "scan " << k << " ray " << r << ": " << cast.status();
      if (!expected.found) continue;
      ++hits;
      EXPECT_LT((cast->voxel_center_M - expected.center).norm(), 1e-6) << "scan " << k;
    }
  }
  EXPECT_GT(hits, 360);
}

TEST(VoxelMapTest, AResolutionOverrideReindexesThePoints) {
  std::mt19937 rng(2);
  std::unique_ptr<VoxelMap> map = MakeMap(0.0762, 5.0);
  ASSERT_TRUE(map->Insert(NoisyWall(2.0, 5000, 0.005, rng), 1).ok());
  // The ray runs off the voxel boundaries (the grids of both resolutions have one at y = 0).
  const Eigen::Vector3d o(0, 0.004, 0.004);
  absl::StatusOr<CastResult> fine =
      CastRay(*map, o, Eigen::Vector3d::UnitX(), {.mode = CastMode::kPaper, .resolution_m = 0.03});
  ASSERT_TRUE(fine.ok()) << fine.status();
  EXPECT_NEAR(fine->voxel_center_M.y(), 0.015, 1e-6);
  absl::StatusOr<CastResult> coarse =
      CastRay(*map, o, Eigen::Vector3d::UnitX(), {.mode = CastMode::kPaper});
  ASSERT_TRUE(coarse.ok());
  EXPECT_NEAR(coarse->voxel_center_M.y(), 0.0381, 1e-6);
}

TEST(VoxelMapTest, IndexAtKeepsOneSecondIndexThatCastsMatch) {
  std::mt19937 rng(2);  // the wall of AResolutionOverrideReindexesThePoints.
  std::unique_ptr<VoxelMap> map = MakeMap(0.0762, 5.0);
  ASSERT_TRUE(map->Insert(NoisyWall(2.0, 5000, 0.005, rng), 1).ok());
  const Eigen::Vector3d o(0, 0.004, 0.004);
  const CastOptions fine{.mode = CastMode::kPaper, .resolution_m = 0.03};
  absl::StatusOr<CastResult> temporary = CastRay(*map, o, Eigen::Vector3d::UnitX(), fine);
  ASSERT_TRUE(temporary.ok()) << temporary.status();
  ASSERT_TRUE(map->IndexAt(0.03).ok());
  ASSERT_TRUE(map->IndexAt(0.03).ok());  // again: kept, not rebuilt.
  absl::StatusOr<CastResult> indexed = CastRay(*map, o, Eigen::Vector3d::UnitX(), fine);
  ASSERT_TRUE(indexed.ok());
  EXPECT_TRUE(indexed->voxel_center_M.isApprox(temporary->voxel_center_M));
  EXPECT_TRUE(indexed->p_MPoi_M.isApprox(temporary->p_MPoi_M));
  EXPECT_TRUE(map->IndexAt(0.0762).ok());  // the map's own: nothing to build.
}

TEST(VoxelMapTest, IndexAtRefusesResolutionsThatAreNotPositiveOrTooFine) {
  std::unique_ptr<VoxelMap> map = MakeMap(0.0762, 5.0);
  for (double bad : {0.0, -0.1, std::nan(""), 1e-8, 1e-300}) {
    const absl::Status status = map->IndexAt(bad);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << bad;
    EXPECT_THAT(std::string(status.message()), HasSubstr("resolution_m")) << bad;
  }
}

// A second index is bounded in memory: one that would pass max_index_bytes is refused naming
// the resolution and the limit, the map keeps no index, and a coarser one still builds.
TEST(VoxelMapTest, ASecondIndexOverItsMemoryLimitIsRefused) {
  std::mt19937 rng(3);
  VoxelMapOptions options;
  options.half_extent_m = 5.0;
  options.max_index_bytes = 1 << 20;  // 1 MiB: some 14,000 cells.
  std::unique_ptr<VoxelMap> map = *VoxelMap::Create(options);
  ASSERT_TRUE(map->Insert(NoisyWall(2.0, 50000, 0.005, rng), 1).ok());
  const absl::Status fine = map->IndexAt(0.001);  // nearly a cell a point.
  EXPECT_EQ(fine.code(), absl::StatusCode::kResourceExhausted) << fine;
  EXPECT_THAT(std::string(fine.message()), HasSubstr("resolution_m 0.001"));
  EXPECT_THAT(std::string(fine.message()), HasSubstr("over 1 MiB"));
  EXPECT_TRUE(map->IndexAt(0.3).ok());
  const uint64_t with_index = map->Stats().memory_bytes;
  EXPECT_EQ(map->IndexAt(0.001).code(), absl::StatusCode::kResourceExhausted);
  EXPECT_LT(map->Stats().memory_bytes, with_index);  // the coarse one went first.
}

}  // namespace
}  // namespace designate::perception
