// The perception service's camera, scan-window and map RPCs over a real in-process server, with
// a simulated gateway beside it for camera ids and scans.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "designate/v1/hardware_gateway.grpc.pb.h"
#include "designate/v1/perception.grpc.pb.h"
#include "hardware_gateway/assets.h"
#include "hardware_gateway/sim/scene.h"
#include "hardware_gateway/sim/shapes.h"
#include "libs/robot_model/urdf_parser.h"
#include "proto/wire/convert.h"
#include "services/chassis/server.h"
#include "services/hardware_gateway/gateway_service.h"
#include "services/hardware_gateway/proto_convert.h"
#include "services/perception/perception_service.h"

namespace designate {
namespace {

using ::testing::HasSubstr;

v1::CameraInfo SimpleCamera() {
  v1::CameraInfo info;
  info.mutable_header()->set_frame_id("cam");
  info.set_width(640);
  info.set_height(480);
  info.set_distortion_model("plumb_bob");
  for (double d : {0.0, 0.0, 0.0, 0.0, 0.0}) info.add_d(d);
  for (double k : {500.0, 0.0, 320.0, 0.0, 500.0, 240.0, 0.0, 0.0, 1.0}) info.add_k(k);
  return info;
}

// A chunk stream's first chunk: float32 x, y, z in `frame`.
v1::PointCloudChunk Layout(const std::string& frame) {
  v1::PointCloudChunk chunk;
  v1::PointCloud* layout = chunk.mutable_layout();
  layout->mutable_header()->set_frame_id(frame);
  gateway_service::FillXyzLayout(layout);
  return chunk;
}

void Append(const std::vector<Eigen::Vector3f>& points, v1::PointCloudChunk* chunk) {
  std::string* data = chunk->mutable_data();
  const size_t start = data->size();
  data->resize(start + 12 * points.size());
  for (size_t i = 0; i < points.size(); ++i)
    std::memcpy(&(*data)[start + 12 * i], points[i].data(), 12);
}

// A 1 m square wall of points at x = 1.5 m in front of the arm base, 1 cm apart.
std::vector<Eigen::Vector3f> Wall() {
  std::vector<Eigen::Vector3f> points;
  for (int i = 0; i < 100; ++i) {
    for (int j = 0; j < 100; ++j)
      points.emplace_back(1.5f, -0.5f + 0.01f * i + 0.005f, -0.5f + 0.01f * j + 0.005f);
  }
  return points;
}

class PerceptionMapTest : public ::testing::Test {
 protected:
  // The map in the arm base frame, where these tests give their points and rays (the rig's cart
  // never drives here); MapInOdomTest below keeps the default, the odometry frame.
  void SetUp() override {
    Start("perception: {max_cloud_points: 50000, map_frame: arm_base_link}");
  }
  void Start(const std::string& yaml) {
    server_.reset();  // perception first: its follower calls the gateway.
    gateway_server_.reset();
    peers_.SetAll(nullptr);
    chassis::ChassisConfig gateway_config;
    gateway_config.document = YAML::Load("hardware_gateway: {time_scale: 0}");
    std::vector<chassis::NamedService> gateway_services;
    gateway_services.push_back(*gateway_service::BuildHardwareGatewayService(gateway_config));
    gateway_server_ = *chassis::RunningServer::Start({.listen_address = "127.0.0.1:0"},
                                                     std::move(gateway_services));
    peers_.SetAll(gateway_server_->InProcessChannel());
    std::vector<chassis::NamedService> services;
    absl::StatusOr<chassis::NamedService> perception =
        perception_service::BuildPerceptionService(YAML::Load(yaml), "", &peers_);
    ASSERT_TRUE(perception.ok()) << perception.status();
    services.push_back(*std::move(perception));
    server_ =
        *chassis::RunningServer::Start({.listen_address = "127.0.0.1:0"}, std::move(services));
    stub_ = v1::Perception::NewStub(server_->InProcessChannel());
    gateway_ = v1::HardwareGateway::NewStub(gateway_server_->InProcessChannel());
  }

  grpc::Status Insert(const std::vector<v1::PointCloudChunk>& chunks,
                      v1::InsertCloudResponse* response) {
    grpc::ClientContext context;
    auto writer = stub_->InsertCloud(&context, response);
    for (const auto& chunk : chunks) writer->Write(chunk);
    writer->WritesDone();
    return writer->Finish();
  }
  uint64_t MapPoints() {
    grpc::ClientContext context;
    v1::MapInfo info;
    EXPECT_TRUE(stub_->GetMapInfo(&context, {}, &info).ok());
    return info.points();
  }
  grpc::Status Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                    v1::CastRayResponse* response,
                    v1::CastRayRequest::Mode mode = v1::CastRayRequest::REFINED) {
    grpc::ClientContext context;
    v1::CastRayRequest request;
    wire::ToProto(o, request.mutable_ray()->mutable_origin());
    wire::ToProto(d, request.mutable_ray()->mutable_direction());
    request.set_mode(mode);
    return stub_->CastRay(&context, request, response);
  }

  chassis::PeerChannels peers_;
  std::unique_ptr<chassis::RunningServer> gateway_server_, server_;
  std::unique_ptr<v1::Perception::Stub> stub_;
  std::unique_ptr<v1::HardwareGateway::Stub> gateway_;
};

TEST_F(PerceptionMapTest, PixelToRayFromACalibrationOrACameraTheGatewayKnows) {
  grpc::ClientContext context;
  v1::PixelToRayRequest request;
  *request.mutable_camera_info() = SimpleCamera();
  request.mutable_pixel()->set_u(320);
  request.mutable_pixel()->set_v(240);
  request.mutable_x_target_camera()->mutable_header()->set_frame_id("arm_base_link");
  request.mutable_x_target_camera()->mutable_transform()->mutable_translation()->set_z(1.0);
  request.mutable_x_target_camera()->mutable_transform()->mutable_rotation()->set_w(1.0);
  v1::PixelToRayResponse response;
  ASSERT_TRUE(stub_->PixelToRay(&context, request, &response).ok());
  EXPECT_NEAR(response.ray_camera().direction().z(), 1.0, 1e-12);
  EXPECT_NEAR(response.ray().origin().z(), 1.0, 1e-12);
  EXPECT_EQ(response.ray().header().frame_id(), "arm_base_link");

  grpc::ClientContext outside_context;
  request.mutable_pixel()->set_u(700);
  const grpc::Status outside = stub_->PixelToRay(&outside_context, request, &response);
  EXPECT_EQ(outside.error_code(), grpc::StatusCode::INVALID_ARGUMENT);

  grpc::ClientContext by_id_context;
  v1::PixelToRayRequest by_id;
  by_id.set_camera_id("mast_camera");
  by_id.mutable_pixel()->set_u(640);
  by_id.mutable_pixel()->set_v(360);
  ASSERT_TRUE(stub_->PixelToRay(&by_id_context, by_id, &response).ok());
  EXPECT_NEAR(response.ray_camera().direction().z(), 1.0,
              1e-9);  // the mast camera's principal point.
  grpc::ClientContext unknown_context;
  by_id.set_camera_id("nose");
  const grpc::Status unknown = stub_->PixelToRay(&unknown_context, by_id, &response);
  EXPECT_EQ(unknown.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_THAT(unknown.error_message(), HasSubstr("gateway"));
}

// PointCloud2 as drivers write it: rows padded past width x point_step are read row by row, a
// field named twice is refused naming it, and every point dropped is counted with its reason.
TEST_F(PerceptionMapTest, PaddedRowsAreReadAndEveryDroppedPointIsCounted) {
  // Two rows of two points, 16 bytes a point (x y z and 4 bytes of intensity), each row padded
  // to 40 bytes: the rows' last 8 bytes are not points.
  v1::PointCloudChunk chunk = Layout("arm_base_link");
  v1::PointCloud* layout = chunk.mutable_layout();
  layout->set_point_step(16);
  layout->set_width(2);
  layout->set_height(2);
  layout->set_row_step(40);
  const std::vector<Eigen::Vector3f> points = {
      {1.5f, 0.1f, 0.0f}, {1.5f, 0.2f, 0.0f}, {1.5f, 0.3f, 0.0f}, {1e30f, 0.0f, 0.0f}};
  std::string data(80, '\x7f');  // padding that would read as a huge finite float.
  for (int row = 0; row < 2; ++row) {
    for (int i = 0; i < 2; ++i)
      std::memcpy(&data[row * 40 + i * 16], points[row * 2 + i].data(), 12);
  }
  *chunk.mutable_data() = data;
  v1::InsertCloudResponse inserted;
  ASSERT_TRUE(Insert({chunk}, &inserted).ok());
  EXPECT_EQ(inserted.points_received(), 4u);
  EXPECT_EQ(inserted.points_inserted(), 3u);
  EXPECT_EQ(inserted.points_outside_map(), 1u);  // 1e30 m out.
  EXPECT_EQ(inserted.points_received(),
            inserted.points_inserted() + inserted.points_self_filtered() +
                inserted.points_invalid() + inserted.points_outside_map());
  // Data that is not whole rows, and a field named twice.
  v1::PointCloudChunk short_row = chunk;
  short_row.mutable_data()->resize(72);
  EXPECT_THAT(Insert({short_row}, &inserted).error_message(), HasSubstr("whole rows of 40"));
  v1::PointCloudChunk twice = Layout("arm_base_link");
  *twice.mutable_layout()->add_fields() = twice.layout().fields(0);  // x again.
  Append({{1.5f, 0.0f, 0.0f}}, &twice);
  const grpc::Status status = Insert({twice}, &inserted);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("field 'x' is named twice"));
}

TEST_F(PerceptionMapTest, InsertCastClearAndInfo) {
  v1::CastRayResponse hit;
  EXPECT_EQ(Cast(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), &hit).error_code(),
            grpc::StatusCode::FAILED_PRECONDITION);
  v1::PointCloudChunk first = Layout("arm_base_link");
  std::vector<Eigen::Vector3f> wall = Wall();
  wall.emplace_back(NAN, 0, 0);
  Append(wall, &first);
  v1::InsertCloudResponse inserted;
  ASSERT_TRUE(Insert({first}, &inserted).ok());
  EXPECT_EQ(inserted.points_received(), 10001u);
  EXPECT_EQ(inserted.points_invalid(), 1u);
  EXPECT_EQ(inserted.points_inserted(), 10000u);
  EXPECT_EQ(MapPoints(), 10000u);
  ASSERT_TRUE(Cast(Eigen::Vector3d(0, 0.013, 0.021), Eigen::Vector3d::UnitX(), &hit).ok());
  EXPECT_NEAR(hit.poi().x(), 1.5, 1e-3);
  EXPECT_NEAR(hit.poi().y(), 0.013, 1e-6);
  EXPECT_EQ(hit.frame_id(), "arm_base_link");
  EXPECT_GT(hit.confidence(), 0.5);
  ASSERT_TRUE(Cast(Eigen::Vector3d(0, 0.013, 0.021), Eigen::Vector3d::UnitX(), &hit,
                   v1::CastRayRequest::PAPER)
                  .ok());
  EXPECT_NEAR(hit.poi().x(), 1.5, 1e-6);
  EXPECT_TRUE(hit.found());
  // Nothing behind the ray's origin: an answer, found = false, saying what was crossed.
  hit.Clear();
  ASSERT_TRUE(Cast(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitX(), &hit).ok());
  EXPECT_FALSE(hit.found());
  EXPECT_THAT(hit.message(), HasSubstr("hit nothing"));
  EXPECT_EQ(Cast(Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::UnitX(), &hit).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(Cast(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), &hit).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
  grpc::ClientContext frame_context;
  v1::CastRayRequest moon;
  moon.mutable_ray()->mutable_header()->set_frame_id("moon");
  moon.mutable_ray()->mutable_direction()->set_x(1);
  EXPECT_EQ(stub_->CastRay(&frame_context, moon, &hit).error_code(), grpc::StatusCode::NOT_FOUND);

  grpc::ClientContext refine_context;
  v1::RefineRequest refine;
  *refine.mutable_camera_info() = SimpleCamera();
  refine.mutable_pixel()->set_u(320);
  refine.mutable_pixel()->set_v(240);
  // The optical frame looks along the base's +x: z_C = x_B, x_C = -y_B, y_C = -z_B.
  v1::Transform* X = refine.mutable_x_map_camera()->mutable_transform();
  const Eigen::Quaterniond q(
      Eigen::Matrix3d((Eigen::Matrix3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished()));
  X->mutable_rotation()->set_w(q.w());
  X->mutable_rotation()->set_x(q.x());
  X->mutable_rotation()->set_y(q.y());
  X->mutable_rotation()->set_z(q.z());
  X->mutable_translation()->set_y(0.013);
  X->mutable_translation()->set_z(0.021);
  ASSERT_TRUE(stub_->Refine(&refine_context, refine, &hit).ok());
  EXPECT_NEAR(hit.poi().x(), 1.5, 1e-3);

  grpc::ClientContext clear_context;
  v1::ClearMapResponse cleared;
  ASSERT_TRUE(stub_->ClearMap(&clear_context, {}, &cleared).ok());
  EXPECT_EQ(MapPoints(), 0u);
}

// The planner's caller asks only for what the arm can touch: the voxels whose cube reaches into
// a sphere; radius 0 is the whole map, and a bad sphere is refused naming the field.
TEST_F(PerceptionMapTest, OccupiedVoxelsWithinASphere) {
  v1::PointCloudChunk chunk = Layout("arm_base_link");
  Append(Wall(), &chunk);
  v1::InsertCloudResponse inserted;
  ASSERT_TRUE(Insert({chunk}, &inserted).ok());
  auto voxels = [&](const v1::GetOccupiedVoxelsRequest& request, v1::VoxelSet* out) {
    grpc::ClientContext context;
    return stub_->GetOccupiedVoxels(&context, request, out);
  };
  v1::VoxelSet all, near;
  ASSERT_TRUE(voxels({}, &all).ok());
  v1::GetOccupiedVoxelsRequest request;
  request.mutable_within()->mutable_center()->set_x(1.5);
  request.mutable_within()->set_radius(0.2);
  ASSERT_TRUE(voxels(request, &near).ok());
  const double reach = 0.2 + all.resolution_m() * std::sqrt(3.0) / 2;
  int expected = 0;
  for (const v1::Point& c : all.centers()) {
    expected += Eigen::Vector3d(c.x() - 1.5, c.y(), c.z()).norm() <= reach;
  }
  EXPECT_GT(expected, 0);
  EXPECT_LT(expected, all.centers_size());
  EXPECT_EQ(near.centers_size(), expected);
  for (const v1::Point& c : near.centers()) {
    EXPECT_LE(Eigen::Vector3d(c.x() - 1.5, c.y(), c.z()).norm(), reach);
  }
  request.mutable_within()->set_radius(-1);
  const grpc::Status negative = voxels(request, &near);
  EXPECT_EQ(negative.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(negative.error_message(), HasSubstr("within.radius"));
  request.mutable_within()->set_radius(0.2);
  request.mutable_within()->mutable_center()->set_y(NAN);
  EXPECT_EQ(voxels(request, &near).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

TEST_F(PerceptionMapTest, MalformedCloudsAreRefusedAndTheMapIsUnchanged) {
  v1::PointCloudChunk good = Layout("arm_base_link");
  Append(Wall(), &good);
  v1::InsertCloudResponse response;
  ASSERT_TRUE(Insert({good}, &response).ok());
  struct Case {
    const char* what;
    std::function<void(std::vector<v1::PointCloudChunk>*)> damage;
    grpc::StatusCode code;
    const char* message;
  } cases[] = {
      {"offset past point_step",
       [](auto* c) { (*c)[0].mutable_layout()->mutable_fields(2)->set_offset(10); },
       grpc::StatusCode::INVALID_ARGUMENT, "runs past point_step"},
      {"partial point", [](auto* c) { (*c)[0].mutable_data()->push_back('x'); },
       grpc::StatusCode::INVALID_ARGUMENT, "not whole points"},
      {"unknown datatype",
       [](auto* c) {
         (*c)[0].mutable_layout()->mutable_fields(0)->set_datatype(
             static_cast<v1::PointField::DataType>(42));
       },
       grpc::StatusCode::INVALID_ARGUMENT, "unknown datatype 42"},
      {"no z", [](auto* c) { (*c)[0].mutable_layout()->mutable_fields(2)->set_name("intensity"); },
       grpc::StatusCode::INVALID_ARGUMENT, "needs fields x, y and z"},
      {"short data",
       [](auto* c) {
         (*c)[0].mutable_layout()->set_width(200);
         (*c)[0].mutable_layout()->set_height(100);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "width 200 x height 100"},
      {"no layout", [](auto* c) { (*c)[0].clear_layout(); }, grpc::StatusCode::INVALID_ARGUMENT,
       "layout"},
      {"unknown frame",
       [](auto* c) { (*c)[0].mutable_layout()->mutable_header()->set_frame_id("moon"); },
       grpc::StatusCode::NOT_FOUND, "'moon'"},
      {"too many points",
       [](auto* c) {
         c->push_back((*c)[0]);
         c->push_back((*c)[0]);
         c->push_back((*c)[0]);
         c->push_back((*c)[0]);
         c->push_back((*c)[0]);
       },
       grpc::StatusCode::RESOURCE_EXHAUSTED, "max_cloud_points"},
      {"NaN pose",
       [](auto* c) {
         (*c)[0].mutable_sensor_pose()->mutable_transform()->mutable_translation()->set_x(NAN);
       },
       grpc::StatusCode::INVALID_ARGUMENT, "sensor_pose"},
  };
  for (const Case& c : cases) {
    std::vector<v1::PointCloudChunk> chunks = {good};
    c.damage(&chunks);
    const grpc::Status status = Insert(chunks, &response);
    EXPECT_EQ(status.error_code(), c.code) << c.what << ": " << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr(c.message)) << c.what;
    EXPECT_EQ(MapPoints(), 10000u) << c.what;
  }
}

TEST_F(PerceptionMapTest, TheRobotsOwnPointsAreFilteredAtTheChunksJointState) {
  v1::PointCloudChunk chunk = Layout("arm_base_link");
  std::vector<Eigen::Vector3f> points = Wall();
  for (int i = 0; i < 50; ++i)
    points.emplace_back(0.0f, 0.0f, 0.01f + 0.002f * i);  // inside the arm's base.
  Append(points, &chunk);
  v1::InsertCloudResponse response;
  ASSERT_TRUE(Insert({chunk}, &response).ok());
  EXPECT_EQ(response.points_self_filtered(), 50u);
  EXPECT_EQ(response.points_inserted(), 10000u);
}

// The whole perception path on the simulated rig: a gateway sweep streamed into the map, then
// a ray from the mast camera through the red box is cast into it.
TEST_F(PerceptionMapTest, AGatewaySweepIntoTheMapThenARayHitsTheClickedObject) {
  grpc::ClientContext description_context;
  v1::RobotDescription description;
  ASSERT_TRUE(gateway_->GetRobotDescription(&description_context, {}, &description).ok());
  grpc::ClientContext scan_context;
  v1::ScanRequest scan_request;
  scan_request.set_use_look_at(true);
  const Eigen::Vector3d p_WBox(1.05, 0.35, 0.06), p_WB(0.3, 0, 0.35);  // box centre, arm base.
  wire::ToProto(Eigen::Vector3d(p_WBox - p_WB), scan_request.mutable_look_at()->mutable_point());
  scan_request.set_extent_m(0.8);
  auto scan = gateway_->Scan(&scan_context, scan_request);
  grpc::ClientContext insert_context;
  v1::InsertCloudResponse inserted;
  auto writer = stub_->InsertCloud(&insert_context, &inserted);
  v1::ScanChunk chunk;
  while (scan->Read(&chunk)) {
    if (!chunk.last()) writer->Write(chunk.cloud());
  }
  ASSERT_TRUE(scan->Finish().ok());
  writer->WritesDone();
  ASSERT_TRUE(writer->Finish().ok());
  EXPECT_GT(inserted.points_inserted(), 20000u);
  // A ray from above, straight down onto the box's top face (z = 0.12 in W, -0.23 in B).
  const Eigen::Vector3d o_B = Eigen::Vector3d(p_WBox - p_WB) + Eigen::Vector3d(0.01, 0.02, 1.0);
  v1::CastRayResponse hit;
  ASSERT_TRUE(Cast(o_B, -Eigen::Vector3d::UnitZ(), &hit).ok());
  EXPECT_NEAR(hit.poi().z(), 0.12 - 0.35, 0.01);
  EXPECT_NEAR(hit.poi().x(), o_B.x(), 1e-9);
}

TEST_F(PerceptionMapTest, PlanScanCoversTheRaysSegmentInsideTheSphere) {
  grpc::ClientContext context;
  v1::PlanScanRequest request;
  // From the mast camera (B frame) towards a point on the ground 1.4 m ahead of the rig.
  const Eigen::Vector3d o(-0.54, 0, 0.70), target(1.1, 0.0, -0.35);
  wire::ToProto(o, request.mutable_ray()->mutable_origin());
  wire::ToProto(Eigen::Vector3d((target - o).normalized()),
                request.mutable_ray()->mutable_direction());
  wire::ToProto(target, request.mutable_estimate()->mutable_poi());
  request.mutable_estimate()->set_segment_valid(true);
  request.mutable_estimate()->set_segment_near_m(1.3);
  request.mutable_estimate()->set_segment_far_m((target - o).norm());
  v1::PlanScanResponse window;
  ASSERT_TRUE(stub_->PlanScan(&context, request, &window).ok());
  EXPECT_NEAR(window.pan(), 0.0, 1e-6);
  EXPECT_GT(window.tilt_center(), 0.0);  // looking down.
  EXPECT_FALSE(window.clamped());
  // At each end of the sweep the lidar's scan plane passes through one end of the segment,
  // pushed out by the default 0.15 m margin.
  grpc::ClientContext description_context;
  v1::RobotDescription description;
  ASSERT_TRUE(gateway_->GetRobotDescription(&description_context, {}, &description).ok());
  absl::StatusOr<robot_model::RobotModel> model = robot_model::ParseUrdf(description.urdf());
  ASSERT_TRUE(model.ok());
  Eigen::VectorXd q = model->DefaultPositions();
  const int pan = model->joint(*model->FindJoint("ptu_pan")).position_index;
  const int tilt = model->joint(*model->FindJoint("ptu_tilt")).position_index;
  const Eigen::Vector3d u = (target - o).normalized();
  const Eigen::Vector3d ends_B[] = {o + (1.3 - 0.15) * u, o + ((target - o).norm() + 0.15) * u};
  q[pan] = window.pan();
  for (const double t : {window.tilt_center() - window.tilt_range() / 2,
                         window.tilt_center() + window.tilt_range() / 2}) {
    q[tilt] = t;
    const Eigen::Isometry3d X_SB = model->CalcRelativePose(*model->FindLink("lidar_link"),
                                                           *model->FindLink("arm_base_link"), q);
    const double offset =
        std::min(std::abs((X_SB * ends_B[0]).z()), std::abs((X_SB * ends_B[1]).z()));
    EXPECT_LT(offset, 1e-5) << "tilt " << t;
  }
  grpc::ClientContext bad_context;
  request.mutable_ray()->mutable_header()->set_frame_id("moon");
  EXPECT_EQ(stub_->PlanScan(&bad_context, request, &window).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

// The `perception` section: a good one builds; every bad value is INVALID_ARGUMENT naming its key.
TEST(PerceptionConfigTest, EveryBadValueNamesItsKey) {
  ASSERT_TRUE(perception_service::BuildPerceptionService(
                  YAML::Load("perception: {resolution_m: 0.05, self_filter: false, "
                             "description_wait_s: 2, stream_rate_hz: 5, map_frame: arm_base_link}"),
                  "", nullptr)
                  .ok());
  for (const auto& [yaml, key] : std::vector<std::pair<std::string, std::string>>{
           {"{resolution: 1}", "unknown key 'resolution'"},
           {"{resolution_m: -1}", "perception.resolution_m"},
           {"{max_points_per_voxel: 2e6}", "perception.max_points_per_voxel"},
           {"{description_wait_s: 0}", "perception.description_wait_s"},
           {"{stream_rate_hz: 1000}", "perception.stream_rate_hz"},
           {"{self_filter: maybe}", "perception.self_filter"},
           {"{pan_joint: [a]}", "perception.pan_joint"}}) {
    absl::StatusOr<chassis::NamedService> built =
        perception_service::BuildPerceptionService(YAML::Load("perception: " + yaml), "", nullptr);
    EXPECT_EQ(built.status().code(), absl::StatusCode::kInvalidArgument) << yaml;
    EXPECT_THAT(std::string(built.status().message()), HasSubstr(key)) << yaml;
  }
}

}  // namespace
}  // namespace designate
