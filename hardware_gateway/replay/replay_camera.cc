// The replay camera (driver "replay"): one recorded image (PNG or JPEG) with its ROS
// camera_info YAML. Every capture returns that image, stamped now.
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "hardware_gateway/driver_registry.h"
#include "libs/camera/camera_info_yaml.h"
#include "libs/camera/image_codec_cv.h"
#include "libs/config/config_node.h"

namespace designate::hardware {
namespace {

class ReplayCamera final : public Camera {
 public:
  ReplayCamera(std::string id, std::string frame_id, camera::CameraCalibration calibration,
               std::string jpeg, double rate_hz, DeviceClock* clock)
      : id_(std::move(id)),
        frame_id_(std::move(frame_id)),
        calibration_(std::move(calibration)),
        jpeg_(std::move(jpeg)),
        rate_hz_(rate_hz),
        clock_(clock) {}

  const std::string& id() const override { return id_; }
  const std::string& frame_id() const override { return frame_id_; }
  const camera::CameraCalibration& calibration() const override { return calibration_; }
  double rate_hz() const override { return rate_hz_; }
  absl::StatusOr<CameraImage> Capture() override {
    return CameraImage{jpeg_, calibration_.width, calibration_.height, clock_->NowNs()};
  }

 private:
  std::string id_, frame_id_;
  camera::CameraCalibration calibration_;
  std::string jpeg_;
  double rate_hz_;
  DeviceClock* clock_;
};

absl::StatusOr<std::string> LoadImageAsJpeg(const std::string& path,
                                            const camera::CameraCalibration& c) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return absl::NotFoundError(absl::StrCat("image_file '", path, "' cannot be read"));
  std::ostringstream bytes;
  bytes << file.rdbuf();
  const std::string data = bytes.str();
  const cv::Mat image = camera::DecodeImage(data);
  if (image.empty())
    return absl::InvalidArgumentError(
        absl::StrCat("image_file '", path, "' is not a PNG or JPEG image"));
  if (image.cols != c.width || image.rows != c.height) {
    return absl::InvalidArgumentError(absl::StrCat("image_file '", path, "' is ", image.cols, "x",
                                                   image.rows, " but its camera_info says ",
                                                   c.width, "x", c.height));
  }
  if (camera::IsJpeg(data)) return data;
  std::vector<uint8_t> jpeg;
  cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
  return std::string(jpeg.begin(), jpeg.end());
}

absl::StatusOr<std::unique_ptr<Camera>> MakeReplayCamera(const config::ConfigNode& node,
                                                         RigContext& context) {
  if (absl::Status s =
          node.CheckKeys({"id", "driver", "frame_id", "image_file", "camera_info_file", "rate_hz"});
      !s.ok()) {
    return s;
  }
  absl::StatusOr<std::string> id = node.String("id", "");
  absl::StatusOr<std::string> frame_id = node.String("frame_id", "");
  absl::StatusOr<std::string> image_file = node.String("image_file", "");
  absl::StatusOr<std::string> info_file = node.String("camera_info_file", "");
  absl::StatusOr<double> rate = node.Positive("rate_hz", 10.0);
  for (const auto* v : {&id, &frame_id, &image_file, &info_file}) {
    if (!v->ok()) return v->status();
    if ((*v)->empty())
      return node.Error("", "a replay camera needs id, frame_id, image_file and camera_info_file");
  }
  if (!rate.ok()) return rate.status();
  if (!context.model->HasLink(*frame_id)) {
    return node.Error("frame_id", absl::StrCat("'", *frame_id, "' is not a link of the URDF"));
  }
  absl::StatusOr<camera::NamedCalibration> info =
      camera::LoadCameraInfoYaml(context.Resolve(*info_file));
  if (!info.ok()) return info.status();
  absl::StatusOr<std::string> jpeg =
      LoadImageAsJpeg(context.Resolve(*image_file), info->calibration);
  if (!jpeg.ok()) return jpeg.status();
  return std::make_unique<ReplayCamera>(*id, *frame_id, info->calibration, *std::move(jpeg), *rate,
                                        context.clock);
}

}  // namespace

DESIGNATE_REGISTER_DRIVER(Camera, "replay", MakeReplayCamera);

}  // namespace designate::hardware
