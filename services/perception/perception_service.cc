#include "services/perception/perception_service.h"

#include <tuple>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "libs/perception/poi_estimate.h"
#include "libs/perception/scan_window.h"
#include "libs/robot_model/kinematic_chain.h"
#include "libs/robot_model/urdf_parser.h"
#include "proto/wire/camera_info.h"
#include "proto/wire/convert.h"
#include "proto/wire/enums.h"
#include "proto/wire/status.h"

namespace designate::perception_service {
namespace {

constexpr double kMaxScanMarginM = 10.0;

absl::StatusOr<perception::PoiEstimateInput> ToInput(const v1::EstimatePoiRequest& request) {
  perception::PoiEstimateInput input;
  struct Field {
    absl::StatusOr<Eigen::Vector3d> value;
    Eigen::Vector3d* out;
  };
  Field fields[] = {
      {wire::FromProto(request.ray().origin(), "ray.origin"), &input.L0},
      {wire::FromProto(request.ray().direction(), "ray.direction"), &input.u},
      {wire::FromProto(request.workspace().center(), "workspace.center"), &input.sphere_center},
      {wire::FromProto(request.ground_point(), "ground_point"), &input.ground_point},
      {wire::FromProto(request.ground_normal(), "ground_normal"), &input.ground_normal},
  };
  for (Field& field : fields) {
    if (!field.value.ok()) return field.value.status();
    *field.out = *field.value;
  }
  input.sphere_radius = request.workspace().radius();
  return input;
}

absl::Status CheckCameraInfo(const v1::CameraInfo& info) {
  if (info.k_size() != 9)
    return absl::InvalidArgumentError(
        absl::StrCat("camera_info.k needs 9 values, got ", info.k_size()));
  if (info.r_size() != 0 && info.r_size() != 9) {
    return absl::InvalidArgumentError(
        absl::StrCat("camera_info.r needs 9 values or none, got ", info.r_size()));
  }
  if (info.p_size() != 0 && info.p_size() != 12) {
    return absl::InvalidArgumentError(
        absl::StrCat("camera_info.p needs 12 values or none, got ", info.p_size()));
  }
  return absl::OkStatus();
}

void ToRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
           const std::string& frame, v1::Ray* ray) {
  ray->mutable_header()->set_frame_id(frame);
  wire::ToProto(origin, ray->mutable_origin());
  wire::ToProto(direction, ray->mutable_direction());
}

}  // namespace

PerceptionService::PerceptionService(std::unique_ptr<robot_model::RobotModel> model,
                                     const v1::RobotDescription& described,
                                     PerceptionSettings settings,
                                     std::unique_ptr<perception::VoxelMap> map,
                                     const chassis::PeerChannels* gateway)
    : settings_(std::move(settings)), gateway_(gateway), map_(std::move(map)) {
  if (model != nullptr) {
    // The build refuses to start when this fails (fixed_robot_status()).
    fixed_robot_error_ = UseRobot(described, std::move(model));
    return;
  }
  follower_ = std::make_unique<DescriptionFollower>(
      gateway_, [this](const v1::RobotDescription& d) { return UseRobot(d, nullptr); },
      FollowerOptions{.poll_period = settings_.description_poll,
                      .call_deadline = settings_.gateway_deadline});
}

absl::Status PerceptionService::UseRobot(const v1::RobotDescription& described,
                                         std::unique_ptr<robot_model::RobotModel> model) {
  if (model == nullptr) {
    absl::StatusOr<robot_model::RobotModel> parsed = robot_model::ParseUrdf(described.urdf());
    if (!parsed.ok()) return parsed.status();
    model = std::make_unique<robot_model::RobotModel>(*std::move(parsed));
  }
  // An override from the perception section wins over the description.
  const auto pick = [](const std::string& override_value, const std::string& described_value) {
    return override_value.empty() ? described_value : override_value;
  };
  std::string sensor_frame;
  for (const v1::DeviceInfo& device : described.devices()) {
    if (device.kind() == v1::DeviceInfo::RANGE_SENSOR && sensor_frame.empty())
      sensor_frame = device.frame_id();
  }
  // With a mobile base the map lives in its odometry frame, so scans taken before a drive stay
  // where they were seen; without one, in the arm base frame.
  const std::string map_frame =
      pick(settings_.map_frame,
           described.has_base() ? described.base().odom_frame() : described.arm_base_link());
  const std::string pan =
      pick(settings_.pan_joint,
           described.ptu_joint_names_size() == 2 ? described.ptu_joint_names(0) : "");
  const std::string tilt =
      pick(settings_.tilt_joint,
           described.ptu_joint_names_size() == 2 ? described.ptu_joint_names(1) : "");
  absl::StatusOr<int> map_link = model->FindLink(map_frame);
  if (!map_link.ok())
    return absl::InvalidArgumentError(
        absl::StrCat(settings_.map_frame.empty() ? "the arm base link" : "perception.map_frame",
                     " '", map_frame, "' is not a link of the URDF"));
  std::unique_ptr<perception::SelfFilter> filter;
  if (settings_.self_filter) {
    absl::StatusOr<perception::SelfFilter> created =
        perception::SelfFilter::Create(model.get(), *map_link, settings_.filter);
    if (!created.ok()) return created.status();
    filter = std::make_unique<perception::SelfFilter>(*std::move(created));
  }
  {
    WriterMutexLock robot(&robot_mutex_);
    const bool changed = model_ != nullptr;
    model_ = std::move(model);
    map_frame_ = map_frame;
    map_link_ = *map_link;
    pan_joint_ = pan;
    tilt_joint_ = tilt;
    sensor_frame_ = pick(settings_.sensor_frame, sensor_frame);
    self_filter_ = std::move(filter);
    if (changed) {  // points seen with another robot (or in another frame) are not this map's.
      MutexLock lock(&map_mutex_);
      map_->Clear();
    }
  }  // unlocked: a feed inserting a frame takes the robot lock shared.
  FollowStreams(described);
  return absl::OkStatus();
}

void PerceptionService::FollowStreams(const v1::RobotDescription& described) {
  if (gateway_ == nullptr) return;
  std::vector<std::string> ids;
  for (const v1::DeviceInfo& device : described.devices()) {
    if (device.has_range_sensor() &&
        device.range_sensor().kind() == v1::RangeSensorInfo::CONTINUOUS_3D)
      ids.push_back(device.range_sensor().id());
  }
  MutexLock lock(&feeds_mutex_);
  if (stopping_) return;
  std::vector<std::string> running;
  for (const auto& feed : feeds_) running.push_back(feed->sensor_id());
  if (running == ids) return;
  feeds_.clear();  // joins them.
  for (const std::string& id : ids) {
    feeds_.push_back(std::make_unique<ContinuousFeed>(
        gateway_, id, settings_.stream_rate_hz,
        [this](const std::vector<v1::PointCloudChunk>& frame) { return InsertFrame(frame); }));
  }
  if (!ids.empty() && settings_.map.max_scan_age_s == 0) {
    MutexLock map_lock(&map_mutex_);
    map_->SetMaxScanAge(settings_.rolling_window_s);
  }
}

absl::Status PerceptionService::AwaitRobot() const {
  if (follower_ != nullptr) return follower_->WaitUntilApplied(settings_.description_patience);
  return fixed_robot_error_;
}

absl::Status PerceptionService::RobotReady() const {
  if (model_ == nullptr) return absl::UnavailableError("perception has no robot description");
  return absl::OkStatus();
}

PerceptionService::~PerceptionService() { StopBackgroundWork(); }

void PerceptionService::StopBackgroundWork() {
  {  // the feeds first: they insert through the robot (and the follower) still alive.
    MutexLock lock(&feeds_mutex_);
    stopping_ = true;
    feeds_.clear();
  }
  if (follower_ != nullptr) follower_->Stop();  // a last description starts no feed now.
}

absl::StatusOr<camera::CameraModel> PerceptionService::CameraFor(
    const v1::CameraInfo* info, const std::string& camera_id) const {
  v1::CameraInfo fetched;
  if (info == nullptr) {
    if (camera_id.empty()) return absl::InvalidArgumentError("give camera_info or camera_id");
    absl::StatusOr<std::shared_ptr<grpc::Channel>> channel =
        gateway_ == nullptr ? absl::FailedPreconditionError(
                                  absl::StrCat("camera_id '", camera_id,
                                               "' needs the gateway, and this perception service "
                                               "has none configured; pass camera_info"))
                            : gateway_->Get(chassis::Peer::kGateway);
    if (!channel.ok()) return channel.status();
    auto stub = v1::HardwareGateway::NewStub(*channel);
    grpc::ClientContext context;
    context.set_deadline(std::chrono::system_clock::now() + settings_.gateway_deadline);
    v1::GetCameraInfoRequest request;
    request.set_camera_id(camera_id);
    if (grpc::Status s = stub->GetCameraInfo(&context, request, &fetched); !s.ok()) {
      return wire::FromGrpcStatus(s, "gateway");
    }
    info = &fetched;
  }
  if (absl::Status s = CheckCameraInfo(*info); !s.ok()) return s;
  return wire::CameraModelFromProto(*info);
}

absl::StatusOr<Eigen::VectorXd> PerceptionService::PositionsFrom(
    const v1::JointState& state) const {
  Eigen::VectorXd q = model_->DefaultPositions();
  if (state.name_size() != state.position_size()) {
    return absl::InvalidArgumentError(absl::StrCat(
        "joint_state has ", state.name_size(), " names and ", state.position_size(), " positions"));
  }
  std::vector<std::string> names;
  std::vector<double> values;
  for (int i = 0; i < state.name_size(); ++i) {
    absl::StatusOr<int> joint = model_->FindJoint(state.name(i));
    if (!joint.ok())
      return absl::NotFoundError(
          absl::StrCat("joint_state names '", state.name(i), "', not a joint of the robot"));
    if (model_->joint(*joint).position_index < 0) continue;  // fixed or mimic: follows the others.
    names.push_back(state.name(i));
    values.push_back(state.position(i));
  }
  if (absl::Status s = model_->SetNamedPositions(names, values, &q); !s.ok()) return s;
  return q;
}

absl::StatusOr<Eigen::Isometry3d> PerceptionService::PoseInMap(const v1::TransformStamped& X,
                                                               const Eigen::VectorXd& q,
                                                               const char* field) const {
  absl::StatusOr<Eigen::Isometry3d> X_PC =
      wire::FromProto(X.transform(), absl::StrCat(field, ".transform"));
  if (!X_PC.ok()) return X_PC.status();
  const std::string& parent = X.header().frame_id().empty() ? map_frame_ : X.header().frame_id();
  absl::StatusOr<int> link = model_->FindLink(parent);
  if (!link.ok()) {
    return absl::NotFoundError(
        absl::StrCat(field, ".header.frame_id '", parent, "' is not a link of the robot"));
  }
  return Eigen::Isometry3d(model_->CalcRelativePose(map_link_, *link, q) * *X_PC);
}

absl::StatusOr<Eigen::Vector3d> PerceptionService::RayThroughPixel(const v1::CameraInfo* info,
                                                                   const std::string& camera_id,
                                                                   const v1::Pixel& pixel) const {
  absl::StatusOr<camera::CameraModel> camera = CameraFor(info, camera_id);
  if (!camera.ok()) return camera.status();
  return camera->PixelToRay(Eigen::Vector2d(pixel.u(), pixel.v()));
}

grpc::Status PerceptionService::PixelToRay(grpc::ServerContext*,
                                           const v1::PixelToRayRequest* request,
                                           v1::PixelToRayResponse* response) {
  absl::StatusOr<Eigen::Vector3d> ray_C =
      RayThroughPixel(request->has_camera_info() ? &request->camera_info() : nullptr,
                      request->camera_id(), request->pixel());
  if (!ray_C.ok()) return wire::ToGrpcStatus(ray_C.status());
  const std::string optical =
      request->has_camera_info() ? request->camera_info().header().frame_id() : "";
  ToRay(Eigen::Vector3d::Zero(), *ray_C, optical, response->mutable_ray_camera());
  if (request->has_x_target_camera()) {
    absl::StatusOr<Eigen::Isometry3d> X_TC =
        wire::FromProto(request->x_target_camera().transform(), "X_target_camera");
    if (!X_TC.ok()) return wire::ToGrpcStatus(X_TC.status());
    ToRay(X_TC->translation(), X_TC->linear() * *ray_C,
          request->x_target_camera().header().frame_id(), response->mutable_ray());
  }
  return grpc::Status::OK;
}

grpc::Status PerceptionService::EstimatePoi(grpc::ServerContext*,
                                            const v1::EstimatePoiRequest* request,
                                            v1::EstimatePoiResponse* response) {
  absl::StatusOr<perception::PoiEstimateInput> input = ToInput(*request);
  if (!input.ok()) return wire::ToGrpcStatus(input.status());
  absl::StatusOr<perception::PoiEstimate> estimate = perception::EstimatePoi(*input);
  if (!estimate.ok()) return wire::ToGrpcStatus(estimate.status());
  wire::ToProto(estimate->point, response->mutable_poi());
  response->set_distance_m(estimate->s);
  response->set_source(wire::ToProto(estimate->source));
  response->set_segment_valid(estimate->segment_valid);
  response->set_segment_near_m(estimate->segment_near);
  response->set_segment_far_m(estimate->segment_far);
  return grpc::Status::OK;
}

// The ray's segment PlanScan covers, in the map frame: the estimate and the segment's ends (both
// the estimate when the ray misses the workspace sphere).
struct ScanSegment {
  Eigen::Vector3d p_MEstimate_M, p_MNear_M, p_MFar_M, p_MOrigin_M;
};

namespace {

absl::StatusOr<ScanSegment> SegmentOf(const v1::PlanScanRequest& request,
                                      const std::string& map_frame) {
  if (!request.ray().header().frame_id().empty() &&
      request.ray().header().frame_id() != map_frame) {
    return absl::NotFoundError(
        absl::StrCat("ray.header.frame_id '", request.ray().header().frame_id(),
                     "': PlanScan takes rays in the map frame '", map_frame, "'"));
  }
  absl::StatusOr<Eigen::Vector3d> origin = wire::FromProto(request.ray().origin(), "ray.origin");
  absl::StatusOr<Eigen::Vector3d> direction =
      wire::FromProto(request.ray().direction(), "ray.direction");
  absl::StatusOr<Eigen::Vector3d> poi = wire::FromProto(request.estimate().poi(), "estimate.poi");
  for (const auto* v : {&origin, &direction, &poi}) {
    if (!v->ok()) return v->status();
  }
  if (direction->norm() < 1e-12) return absl::InvalidArgumentError("ray.direction is zero");
  ScanSegment segment{*poi, *poi, *poi, *origin};
  if (request.estimate().segment_valid()) {
    const double near = request.estimate().segment_near_m(),
                 far = request.estimate().segment_far_m();
    if (!(near >= 0 && near <= far && far <= wire::kMaxCoordinate)) {
      return absl::InvalidArgumentError(
          absl::StrCat("estimate.segment_near_m ", near, " and segment_far_m ", far,
                       ": a valid segment needs 0 <= near <= far <= ", wire::kMaxCoordinate));
    }
    const Eigen::Vector3d u = direction->normalized();
    segment.p_MNear_M = *origin + request.estimate().segment_near_m() * u;
    segment.p_MFar_M = *origin + request.estimate().segment_far_m() * u;
  }
  return segment;
}

}  // namespace

absl::StatusOr<std::pair<int, int>> PerceptionService::PtuIndices(
    const v1::PlanScanRequest& request) const {
  const bool given = request.ptu_joint_names_size() == 2;
  int index[2];
  for (int axis = 0; axis < 2; ++axis) {
    const std::string& joint =
        given ? request.ptu_joint_names(axis) : (axis == 0 ? pan_joint_ : tilt_joint_);
    absl::StatusOr<int> j = model_->FindJoint(joint);
    if ((!j.ok() || model_->joint(*j).position_index < 0) && given) {
      return absl::NotFoundError(absl::StrCat("ptu_joint_names[", axis, "] '", joint,
                                              "' is not a movable joint of the robot"));
    }
    if (!j.ok() || model_->joint(*j).position_index < 0) {
      return absl::FailedPreconditionError(absl::StrCat(
          "the robot has no movable joint '", joint,
          "' to point the sensor with (the gateway's ptu_joint_names, or perception.pan_joint / "
          "tilt_joint)"));
    }
    index[axis] = model_->joint(*j).position_index;
  }
  return std::pair{index[0], index[1]};
}

grpc::Status PerceptionService::PlanScan(grpc::ServerContext*, const v1::PlanScanRequest* request,
                                         v1::PlanScanResponse* response) {
  if (!(request->margin_m() >= 0 && request->margin_m() <= kMaxScanMarginM)) {
    return wire::ToGrpcStatus(absl::InvalidArgumentError(absl::StrCat(
        "margin_m ", request->margin_m(), " is not within [0, ", kMaxScanMarginM, "] m")));
  }
  if (absl::Status s = AwaitRobot(); !s.ok()) return wire::ToGrpcStatus(s);
  ReaderMutexLock robot(&robot_mutex_);
  if (absl::Status s = RobotReady(); !s.ok()) return wire::ToGrpcStatus(s);
  absl::StatusOr<Eigen::VectorXd> q = PositionsFrom(request->joint_state());
  if (!q.ok()) return wire::ToGrpcStatus(q.status());
  absl::StatusOr<ScanSegment> segment = SegmentOf(*request, map_frame_);
  if (!segment.ok()) return wire::ToGrpcStatus(segment.status());
  absl::StatusOr<geometry::SensorKind> kind =
      wire::FromProto(request->sensor().kind(), "sensor.kind");
  if (!kind.ok()) return wire::ToGrpcStatus(kind.status());
  const absl::Status planned = request->has_sensor() && *kind != geometry::SensorKind::kSwept2d
                                   ? PlanFrame(*request, *q, *segment, response)
                                   : PlanSweep(*request, *q, *segment, response);
  return wire::ToGrpcStatus(planned);
}

absl::Status PerceptionService::PlanSweep(const v1::PlanScanRequest& request,
                                          const Eigen::VectorXd& q, const ScanSegment& segment,
                                          v1::PlanScanResponse* response) const {
  absl::StatusOr<std::pair<int, int>> ptu = PtuIndices(request);
  if (!ptu.ok()) return ptu.status();
  const std::string& frame =
      request.sensor().frame_id().empty() ? sensor_frame_ : request.sensor().frame_id();
  absl::StatusOr<int> sensor = model_->FindLink(frame);
  if (!sensor.ok()) {
    return absl::NotFoundError(
        absl::StrCat("the swept sensor's frame '", frame, "' is not a link of the robot"));
  }
  const double margin = request.margin_m() == 0 ? settings_.scan_margin_m : request.margin_m();
  absl::StatusOr<perception::ScanWindow> window =
      perception::PlanScanWindow(*model_, {.q = q,
                                           .pan_index = ptu->first,
                                           .tilt_index = ptu->second,
                                           .sensor_link = *sensor,
                                           .map_link = map_link_,
                                           .p_MEstimate_M = segment.p_MEstimate_M,
                                           .p_MNear_M = segment.p_MNear_M,
                                           .p_MFar_M = segment.p_MFar_M,
                                           .margin_m = margin});
  if (!window.ok()) return window.status();
  response->set_pan(window->pan);
  response->set_tilt_center((window->tilt_min + window->tilt_max) / 2);
  response->set_tilt_range(window->tilt_max - window->tilt_min);
  response->set_clamped(window->clamped);
  response->set_aim(true);
  response->set_message(absl::StrCat("sweeping ", frame));
  return absl::OkStatus();
}

absl::Status PerceptionService::PlanFrame(const v1::PlanScanRequest& request,
                                          const Eigen::VectorXd& q, const ScanSegment& segment,
                                          v1::PlanScanResponse* response) const {
  const v1::RangeSensorInfo& sensor = request.sensor();
  const std::string name = sensor.id().empty() ? sensor.frame_id() : sensor.id();
  absl::StatusOr<int> mount = model_->FindLink(sensor.mount_link());
  if (!mount.ok()) {
    return absl::NotFoundError(absl::StrCat("sensor '", name, "': mount_link '",
                                            sensor.mount_link(), "' is not a link of the robot"));
  }
  absl::StatusOr<Eigen::Isometry3d> X_LS = wire::FromProto(sensor.mount(), "sensor.mount");
  if (!X_LS.ok()) return X_LS.status();
  absl::StatusOr<geometry::FieldOfView> view = wire::FromProto(sensor.view(), "sensor.view");
  if (!view.ok()) return view.status();
  absl::StatusOr<geometry::SensorKind> kind = wire::FromProto(sensor.kind(), "sensor.kind");
  if (!kind.ok()) return kind.status();
  perception::FrameSensorRequest frame{.q = q,
                                       .sensor_id = name,
                                       .kind = *kind,
                                       .mount_link = *mount,
                                       .X_LS = *X_LS,
                                       .view = *view,
                                       .map_link = map_link_,
                                       .p_MEstimate_M = segment.p_MEstimate_M,
                                       .p_MNear_M = segment.p_MNear_M,
                                       .p_MFar_M = segment.p_MFar_M,
                                       .p_MOrigin_M = segment.p_MOrigin_M,
                                       .max_unseen_near_m = settings_.max_unseen_near_m};
  if (frame.kind == geometry::SensorKind::kPointed3d) {
    absl::StatusOr<std::pair<int, int>> ptu = PtuIndices(request);
    if (!ptu.ok()) return ptu.status();
    std::tie(frame.pan_index, frame.tilt_index) = *ptu;
  }
  absl::StatusOr<perception::FramePlan> plan = perception::PlanFrameSensor(*model_, frame);
  if (!plan.ok()) return plan.status();
  response->set_pan(plan->pan);
  response->set_tilt_center(plan->tilt);
  response->set_tilt_range(0);
  response->set_aim(plan->aim);
  response->set_message(plan->message);
  return absl::OkStatus();
}

}  // namespace designate::perception_service
