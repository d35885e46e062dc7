// The simulated camera (driver "sim"): renders the scene and the robot's own links from its
// optical frame at the joint state of the capture time, and JPEG-encodes the frame. The
// per-pixel rays are built on the first capture, so a rig starts fast.
#include <mutex>
#include <optional>

#include "absl/strings/str_cat.h"
#include "hardware_gateway/driver_registry.h"
#include "hardware_gateway/sim/renderer.h"
#include "hardware_gateway/sim/sim_world.h"
#include "libs/camera/camera_info_yaml.h"
#include "libs/config/config_node.h"

namespace designate::hardware {
namespace {

class SimCamera final : public Camera {
 public:
  SimCamera(std::string id, std::string frame_id, int frame_link,
            camera::CameraCalibration calibration, int supersample, double rate_hz,
            int jpeg_quality, SimWorld* world, DeviceClock* clock)
      : id_(std::move(id)),
        frame_id_(std::move(frame_id)),
        frame_link_(frame_link),
        calibration_(std::move(calibration)),
        supersample_(supersample),
        rate_hz_(rate_hz),
        jpeg_quality_(jpeg_quality),
        world_(world),
        clock_(clock) {
    lighting_.direction_W = world->scene().light_direction_W;
    lighting_.ambient = world->scene().ambient;
  }

  const std::string& id() const override { return id_; }
  const std::string& frame_id() const override { return frame_id_; }
  const camera::CameraCalibration& calibration() const override { return calibration_; }
  double rate_hz() const override { return rate_hz_; }

  absl::StatusOr<CameraImage> Capture() override {
    std::call_once(rays_built_, [this] {
      absl::StatusOr<SceneRenderer> renderer = SceneRenderer::Create(calibration_, supersample_);
      if (renderer.ok()) renderer_ = *std::move(renderer);  // checked when the camera was made.
    });
    if (!renderer_) return absl::InternalError(absl::StrCat("camera '", id_, "' has no renderer"));
    const JointSnapshot joints = world_->joints().Get();
    const int64_t stamp = clock_->NowNs();
    const Eigen::Isometry3d X_WC = world_->model().CalcLinkPose(frame_link_, joints.positions);
    const std::vector<uint8_t> bgr =
        renderer_->Render(world_->At(joints.positions), X_WC, lighting_);
    return CameraImage{renderer_->EncodeJpeg(bgr, jpeg_quality_), renderer_->width(),
                       renderer_->height(), stamp};
  }

 private:
  std::string id_, frame_id_;
  int frame_link_;
  camera::CameraCalibration calibration_;
  int supersample_;
  std::once_flag rays_built_;
  std::optional<SceneRenderer> renderer_;
  double rate_hz_;
  int jpeg_quality_;
  SimWorld* world_;
  DeviceClock* clock_;
  Lighting lighting_;
};

absl::StatusOr<camera::CameraCalibration> ReadCalibration(const config::ConfigNode& node,
                                                          RigContext& context) {
  absl::StatusOr<std::string> info_file = node.String("camera_info_file", "");
  if (!info_file.ok()) return info_file.status();
  if (!info_file->empty()) {
    absl::StatusOr<camera::NamedCalibration> named =
        camera::LoadCameraInfoYaml(context.Resolve(*info_file));
    if (!named.ok()) return named.status();
    return named->calibration;
  }
  camera::CameraCalibration c;
  absl::StatusOr<int> width = node.Int("width", 1280);
  absl::StatusOr<int> height = node.Int("height", 720);
  if (!width.ok()) return width.status();
  if (!height.ok()) return height.status();
  c.width = *width;
  c.height = *height;
  absl::StatusOr<double> fx = node.Positive("fx", 0.72 * c.width);
  absl::StatusOr<double> fy = node.Positive("fy", fx.ok() ? *fx : 1.0);
  absl::StatusOr<double> cx = node.Double("cx", (c.width - 1) / 2.0);
  absl::StatusOr<double> cy = node.Double("cy", (c.height - 1) / 2.0);
  for (const auto* v : {&fx, &fy, &cx, &cy}) {
    if (!v->ok()) return v->status();
  }
  c.K = {*fx, 0, *cx, 0, *fy, *cy, 0, 0, 1};
  absl::StatusOr<std::vector<double>> d = node.Doubles("distortion", {0, 0, 0, 0, 0});
  if (!d.ok()) return d.status();
  if (d->size() != 5 && d->size() != 8) {
    return node.Error(
        "distortion",
        absl::StrCat("needs 5 (plumb_bob) or 8 (rational_polynomial) coefficients, got ",
                     d->size()));
  }
  c.D = *d;
  c.distortion_model = d->size() == 5 ? "plumb_bob" : "rational_polynomial";
  return c;
}

absl::StatusOr<std::unique_ptr<Camera>> MakeSimCamera(const config::ConfigNode& node,
                                                      RigContext& context) {
  if (absl::Status s = node.CheckKeys({"id", "driver", "frame_id", "width", "height", "fx", "fy",
                                       "cx", "cy", "distortion", "camera_info_file", "rate_hz",
                                       "jpeg_quality", "supersample"});
      !s.ok()) {
    return s;
  }
  absl::StatusOr<std::string> id = node.String("id", "");
  absl::StatusOr<std::string> frame_id = node.String("frame_id", "");
  absl::StatusOr<double> rate = node.Positive("rate_hz", 10.0);
  absl::StatusOr<int> quality = node.Int("jpeg_quality", 90);
  absl::StatusOr<int> supersample = node.Int("supersample", 1);
  if (!id.ok()) return id.status();
  if (!frame_id.ok()) return frame_id.status();
  if (!rate.ok()) return rate.status();
  if (!quality.ok()) return quality.status();
  if (!supersample.ok()) return supersample.status();
  if (id->empty()) return node.Error("id", "every camera needs an id");
  if (*quality < 1 || *quality > 100) return node.Error("jpeg_quality", "must be in 1..100");
  absl::StatusOr<int> link = context.model->FindLink(*frame_id);
  if (!link.ok())
    return node.Error("frame_id", absl::StrCat("'", *frame_id, "' is not a link of the URDF"));
  absl::StatusOr<camera::CameraCalibration> calibration = ReadCalibration(node, context);
  if (!calibration.ok()) return calibration.status();
  if (absl::Status s = SceneRenderer::Check(*calibration, *supersample); !s.ok())
    return node.Error("", std::string(s.message()));
  absl::StatusOr<SimWorld*> world = context.World();
  if (!world.ok()) return world.status();
  return std::make_unique<SimCamera>(*id, *frame_id, *link, *calibration, *supersample, *rate,
                                     *quality, *world, context.clock);
}

}  // namespace

DESIGNATE_REGISTER_DRIVER(Camera, "sim", MakeSimCamera);

}  // namespace designate::hardware
