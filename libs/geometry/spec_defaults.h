#pragma once

// The SPEC's defaults, each named once: every library, service and client that needs one of these
// values uses the constant, so a change of default is one edit.

namespace designate {

/// SPEC step 9: the end effector stops this far short of the POI (2 in).
inline constexpr double kDefaultStandoffM = 0.0508;
/// SPEC step 7: the octree's leaf size (3 in, the paper's).
inline constexpr double kDefaultVoxelResolutionM = 0.0762;
/// SPEC step 8: voxels holding fewer points than this are noise.
inline constexpr int kDefaultMinPointsPerVoxel = 5;

}  // namespace designate
