#pragma once

// gRPC adapter for perception (designate.v1.Perception) over libs/perception: pixel to ray, POI
// estimate, scan window, the voxel map (libs/perception/voxel_map.h, a hashed grid) with the robot
// self-filter, and ray casting. The map is kept in the map frame M (a link of the robot's URDF, the
// arm base by default). Map RPCs are in map_rpcs.cc; configuration in build.cc.

#include <memory>
#include <string>
#include <utility>

#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "designate/v1/perception.grpc.pb.h"
#include "libs/camera/camera_model.h"
#include "libs/perception/self_filter.h"
#include "libs/perception/voxel_map.h"
#include "libs/robot_model/robot_model.h"
#include "services/chassis/peer_channels.h"
#include "services/chassis/server.h"
#include "services/perception/continuous_feed.h"
#include "services/perception/description_follower.h"

namespace designate::perception_service {

struct ScanSegment;

struct PerceptionSettings {
  // Overrides of the robot description's frames and joints; empty: the description's (the map
  // frame: the arm's base link; the PTU joints; the first 3D sensor's frame).
  std::string map_frame;  // a URDF link.
  perception::VoxelMapOptions map;
  bool self_filter = true;
  perception::SelfFilterOptions filter;
  std::string pan_joint, tilt_joint, sensor_frame;
  double scan_margin_m = 0.15;
  double max_unseen_near_m = 0.6;  // a frame sensor may miss the segment this near the camera.
  uint64_t max_cloud_points = 10'000'000;  // one InsertCloud beyond this: RESOURCE_EXHAUSTED.
  std::chrono::milliseconds gateway_deadline{2000};
  // How long an RPC that needs the robot waits for the gateway's first description, and how
  // often the description is taken again to see whether it changed.
  std::chrono::milliseconds description_patience{3000};
  std::chrono::milliseconds description_poll{2000};
  // A continuous_3d sensor's stream: frames a second taken into the map, and how far behind the
  // newest scan points are kept (when max_scan_age_s is 0) so memory stays bounded.
  double stream_rate_hz = 2.0;
  double rolling_window_s = 3.0;
};

class PerceptionService final : public v1::Perception::Service {
 public:
  /// `gateway` (may be null) answers camera ids. With a `model` (a URDF of the config, or the
  /// built-in rig's), the robot is fixed and `described` names its frames; without one, the robot
  /// description comes from the gateway and follows it (RPCs that need the robot answer
  /// UNAVAILABLE until it came).
  PerceptionService(std::unique_ptr<robot_model::RobotModel> model,
                    const v1::RobotDescription& described, PerceptionSettings settings,
                    std::unique_ptr<perception::VoxelMap> map,
                    const chassis::PeerChannels* gateway);
  ~PerceptionService() override;

  /// Ends the description follower and the continuous feeds (threads that call the gateway):
  /// the server runs it before it stops (NamedService::before_shutdown), while channels work.
  void StopBackgroundWork();
  /// Why a fixed robot (given at construction) cannot be used; OK otherwise.
  const absl::Status& fixed_robot_status() const { return fixed_robot_error_; }

  grpc::Status PixelToRay(grpc::ServerContext*, const v1::PixelToRayRequest*,
                          v1::PixelToRayResponse*) override;
  grpc::Status EstimatePoi(grpc::ServerContext*, const v1::EstimatePoiRequest*,
                           v1::EstimatePoiResponse*) override;
  grpc::Status PlanScan(grpc::ServerContext*, const v1::PlanScanRequest*,
                        v1::PlanScanResponse*) override;
  grpc::Status InsertCloud(grpc::ServerContext*, grpc::ServerReader<v1::PointCloudChunk>*,
                           v1::InsertCloudResponse*) override;
  grpc::Status CastRay(grpc::ServerContext*, const v1::CastRayRequest*,
                       v1::CastRayResponse*) override;
  grpc::Status Refine(grpc::ServerContext*, const v1::RefineRequest*,
                      v1::CastRayResponse*) override;
  grpc::Status ClearMap(grpc::ServerContext*, const v1::ClearMapRequest*,
                        v1::ClearMapResponse*) override;
  grpc::Status GetMapInfo(grpc::ServerContext*, const v1::GetMapInfoRequest*,
                          v1::MapInfo*) override;
  grpc::Status GetOccupiedVoxels(grpc::ServerContext*, const v1::GetOccupiedVoxelsRequest*,
                                 v1::VoxelSet*) override;

 private:
  /// Takes the robot from a description (its URDF unless `model` is given); clears the map when
  /// the robot changes. INVALID_ARGUMENT naming the key when an override is not in it.
  absl::Status UseRobot(const v1::RobotDescription& described,
                        std::unique_ptr<robot_model::RobotModel> model);
  /// Waits (settings.description_patience) for the robot to be described; UNAVAILABLE until it
  /// is. An RPC then holds the robot steady with a reader lock on robot_mutex_ and asks
  /// RobotReady() under it.
  absl::Status AwaitRobot() const ABSL_LOCKS_EXCLUDED(robot_mutex_);
  absl::Status RobotReady() const ABSL_SHARED_LOCKS_REQUIRED(robot_mutex_);
  absl::StatusOr<camera::CameraModel> CameraFor(const v1::CameraInfo* info,
                                                const std::string& camera_id) const;
  /// The unit ray in the optical frame through `pixel` of the camera CameraFor finds.
  absl::StatusOr<Eigen::Vector3d> RayThroughPixel(const v1::CameraInfo* info,
                                                  const std::string& camera_id,
                                                  const v1::Pixel& pixel) const;
  absl::StatusOr<Eigen::VectorXd> PositionsFrom(const v1::JointState& state) const
      ABSL_SHARED_LOCKS_REQUIRED(robot_mutex_);
  /// PlanScan by sensor kind, and the PTU's pan and tilt entries of q it uses.
  absl::Status PlanSweep(const v1::PlanScanRequest& request, const Eigen::VectorXd& q,
                         const ScanSegment& segment, v1::PlanScanResponse* response) const
      ABSL_SHARED_LOCKS_REQUIRED(robot_mutex_);
  absl::Status PlanFrame(const v1::PlanScanRequest& request, const Eigen::VectorXd& q,
                         const ScanSegment& segment, v1::PlanScanResponse* response) const
      ABSL_SHARED_LOCKS_REQUIRED(robot_mutex_);
  absl::StatusOr<std::pair<int, int>> PtuIndices(const v1::PlanScanRequest& request) const
      ABSL_SHARED_LOCKS_REQUIRED(robot_mutex_);
  /// InsertCloud's work, as a status, over chunks `next` hands out until it returns false.
  using NextChunk = std::function<bool(v1::PointCloudChunk*)>;
  absl::Status InsertChunks(const NextChunk& next, v1::InsertCloudResponse* response)
      ABSL_SHARED_LOCKS_REQUIRED(robot_mutex_);
  /// One frame of a continuous_3d sensor's stream (ContinuousFeed) into the map.
  absl::Status InsertFrame(const std::vector<v1::PointCloudChunk>& frame);
  /// A feed for each continuous_3d sensor of the description (the ones running stay).
  void FollowStreams(const v1::RobotDescription& described);
  absl::StatusOr<Eigen::Isometry3d> PoseInMap(const v1::TransformStamped& X,
                                              const Eigen::VectorXd& q, const char* field) const
      ABSL_SHARED_LOCKS_REQUIRED(robot_mutex_);
  absl::StatusOr<perception::CastResult> Cast(const Eigen::Vector3d& o_M,
                                              const Eigen::Vector3d& d_M,
                                              v1::CastRayRequest::Mode mode, uint32_t min_points,
                                              double resolution) ABSL_LOCKS_EXCLUDED(map_mutex_);
  void FillMapInfo(v1::MapInfo* info) const ABSL_EXCLUSIVE_LOCKS_REQUIRED(map_mutex_)
      ABSL_SHARED_LOCKS_REQUIRED(robot_mutex_);
  void FillCast(const perception::CastResult& result, v1::CastRayResponse* response) const
      ABSL_SHARED_LOCKS_REQUIRED(robot_mutex_);
  grpc::Status AnswerCast(const absl::StatusOr<perception::CastResult>& result,
                          v1::CastRayResponse* response) const
      ABSL_SHARED_LOCKS_REQUIRED(robot_mutex_);

  PerceptionSettings settings_;
  const chassis::PeerChannels* gateway_;
  // The robot: replaced as a whole under a unique lock; RPCs read it under a shared one (taken
  // before map_mutex_).
  mutable SharedMutex robot_mutex_ ABSL_ACQUIRED_BEFORE(map_mutex_);
  std::unique_ptr<robot_model::RobotModel> model_ ABSL_GUARDED_BY(robot_mutex_);
  std::string map_frame_ ABSL_GUARDED_BY(robot_mutex_);
  std::string pan_joint_ ABSL_GUARDED_BY(robot_mutex_);
  std::string tilt_joint_ ABSL_GUARDED_BY(robot_mutex_);
  std::string sensor_frame_ ABSL_GUARDED_BY(robot_mutex_);
  int map_link_ ABSL_GUARDED_BY(robot_mutex_) = -1;
  std::unique_ptr<perception::SelfFilter> self_filter_ ABSL_GUARDED_BY(robot_mutex_);
  absl::Status fixed_robot_error_;  // set at construction only.
  mutable Mutex map_mutex_;
  std::unique_ptr<perception::VoxelMap> map_ ABSL_PT_GUARDED_BY(map_mutex_);  // set once.
  Mutex feeds_mutex_ ABSL_ACQUIRED_AFTER(robot_mutex_);
  bool stopping_ ABSL_GUARDED_BY(feeds_mutex_) = false;  // set by the destructor: no new feed.
  // Stopped before the map goes.
  std::vector<std::unique_ptr<ContinuousFeed>> feeds_ ABSL_GUARDED_BY(feeds_mutex_);
  std::unique_ptr<DescriptionFollower> follower_;  // last: stopped first.
};

/// The service from the config's `perception` section (none: the built-in rig's URDF, the arm
/// base as map frame, default map settings). `peers` (may be null) reach the gateway.
absl::StatusOr<chassis::NamedService> BuildPerceptionService(const YAML::Node& document,
                                                             const std::string& base_dir,
                                                             const chassis::PeerChannels* peers);

}  // namespace designate::perception_service
