#include "hardware_gateway/replay/recording.h"

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "hardware_gateway/replay/pcd_header.h"
#include "libs/camera/camera_info_yaml.h"

namespace designate::hardware {
namespace {

namespace fs = std::filesystem;

constexpr double kMaxColourDepthGapS = 0.02;  // TUM's own association tolerance.

bool IsFile(const std::string& path) {
  std::error_code error;
  return fs::is_regular_file(path, error);
}

/// Seconds from a file stem that is a stamp: seconds, or nanoseconds above 1e14.
bool StampFromStem(const std::string& stem, double* seconds) {
  double value = 0;
  if (!absl::SimpleAtod(stem, &value) || !std::isfinite(value) || value < 0) return false;
  *seconds = value > 1e14 ? value * 1e-9 : value;
  return true;
}

/// A PNG's size from its IHDR chunk, without decoding it.
absl::Status CheckPngSize(const std::string& path, int width, int height) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return absl::NotFoundError(absl::StrCat("image '", path, "' cannot be read"));
  unsigned char header[24] = {};
  if (!file.read(reinterpret_cast<char*>(header), sizeof header) || header[1] != 'P' ||
      header[2] != 'N' || header[3] != 'G') {
    return absl::InvalidArgumentError(absl::StrCat("image '", path, "' is not a PNG file"));
  }
  const auto be32 = [&](int at) {
    return (header[at] << 24) | (header[at + 1] << 16) | (header[at + 2] << 8) | header[at + 3];
  };
  if (be32(16) != width || be32(20) != height) {
    return absl::InvalidArgumentError(absl::StrCat("image '", path, "' is ", be32(16), "x",
                                                   be32(20), ", the camera ", width, "x", height));
  }
  return absl::OkStatus();
}

/// TUM's list files: "stamp path" per line, '#' comments; paths relative to the folder.
absl::StatusOr<std::vector<std::pair<double, std::string>>> ReadTumList(const fs::path& folder,
                                                                        const std::string& name) {
  const std::string list = (folder / name).string();
  std::ifstream file(list);
  if (!file) return absl::NotFoundError(absl::StrCat("'", list, "' cannot be read"));
  std::vector<std::pair<double, std::string>> entries;
  std::string line;
  for (int number = 1; std::getline(file, line); ++number) {
    if (line.empty() || line[0] == '#' || line.find_first_not_of(" \t\r") == std::string::npos)
      continue;
    std::vector<std::string> words =
        absl::StrSplit(line, absl::ByAnyChar(" \t\r"), absl::SkipEmpty());
    double stamp = 0;
    if (words.size() < 2 || !absl::SimpleAtod(words[0], &stamp) || !std::isfinite(stamp)) {
      return absl::InvalidArgumentError(
          absl::StrCat("'", list, "' line ", number, ": expected 'stamp path', got '", line, "'"));
    }
    if (!entries.empty() && stamp <= entries.back().first) {
      return absl::InvalidArgumentError(
          absl::StrCat("'", list, "' line ", number, ": stamp ", words[0], " does not increase"));
    }
    const std::string path = (folder / words[1]).string();
    if (!IsFile(path)) {
      return absl::NotFoundError(
          absl::StrCat("'", list, "' line ", number, ": '", path, "' does not exist"));
    }
    entries.emplace_back(stamp, path);
  }
  if (entries.empty())
    return absl::InvalidArgumentError(absl::StrCat("'", list, "' lists no frame"));
  return entries;
}

std::string EncodeJpeg(const cv::Mat& bgr) {
  std::vector<uint8_t> bytes;
  cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, 95});
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace

absl::StatusOr<camera::CameraCalibration> FitPinhole(const std::vector<Eigen::Vector3f>& p_SP_S,
                                                     int width, int height, double max_rms_px) {
  // u = fx * x/z + cx and v = fy * y/z + cy: two independent line fits.
  Eigen::Matrix2d A_u = Eigen::Matrix2d::Zero(), A_v = Eigen::Matrix2d::Zero();
  Eigen::Vector2d b_u = Eigen::Vector2d::Zero(), b_v = Eigen::Vector2d::Zero();
  int valid = 0;
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const Eigen::Vector3f& p = p_SP_S[static_cast<size_t>(row) * width + col];
      if (!p.allFinite() || p.z() <= 0) continue;
      const Eigen::Vector2d a_u(p.x() / p.z(), 1.0), a_v(p.y() / p.z(), 1.0);
      A_u += a_u * a_u.transpose();
      b_u += a_u * col;
      A_v += a_v * a_v.transpose();
      b_v += a_v * row;
      ++valid;
    }
  }
  if (valid < 100) {
    return absl::InvalidArgumentError(
        absl::StrCat("only ", valid, " valid points to fit the camera from (100 needed)"));
  }
  const Eigen::Vector2d u = A_u.ldlt().solve(b_u), v = A_v.ldlt().solve(b_v);
  double sum_sq = 0;
  for (int row = 0; row < height; ++row) {
    for (int col = 0; col < width; ++col) {
      const Eigen::Vector3f& p = p_SP_S[static_cast<size_t>(row) * width + col];
      if (!p.allFinite() || p.z() <= 0) continue;
      const double du = u[0] * p.x() / p.z() + u[1] - col, dv = v[0] * p.y() / p.z() + v[1] - row;
      sum_sq += du * du + dv * dv;
    }
  }
  const double rms = std::sqrt(sum_sq / valid);
  if (!(rms <= max_rms_px) || !(u[0] > 0) || !(v[0] > 0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("the points do not fit a pinhole camera (RMS ", rms,
                     " px): it is not a camera's organised cloud, so give its camera_info_file"));
  }
  camera::CameraCalibration calibration;
  calibration.width = width;
  calibration.height = height;
  calibration.D = {0, 0, 0, 0, 0};
  calibration.K = {u[0], 0, u[1], 0, v[0], v[1], 0, 0, 1};
  return calibration;
}

absl::StatusOr<std::unique_ptr<Recording>> Recording::Open(const RecordingOptions& options) {
  if (!(options.depth_scale > 0) || !std::isfinite(options.depth_scale))
    return absl::InvalidArgumentError(absl::StrCat(
        "depth_scale must be > 0 (depth PNG units per metre), got ", options.depth_scale));
  if (!(options.rate_hz > 0) || !std::isfinite(options.rate_hz))
    return absl::InvalidArgumentError(absl::StrCat("rate_hz must be > 0, got ", options.rate_hz));
  std::unique_ptr<Recording> recording(new Recording());
  recording->loop_ = options.loop;
  recording->depth_scale_ = options.depth_scale;
  std::error_code error;
  const fs::path path(options.path);
  absl::Status status;
  if (IsFile(options.path)) {
    recording->layout_ = Layout::kPcdFile;
    recording->frames_.push_back({0.0, "", options.path});
    recording->period_s_ = 1.0 / options.rate_hz;
  } else if (fs::is_directory(path, error) && fs::exists(path / "depth.txt", error)) {
    recording->layout_ = Layout::kTum;
    status = recording->OpenTum(options);
  } else if (fs::is_directory(path, error)) {
    recording->layout_ = Layout::kPcdFolder;
    status = recording->OpenPcdFolder(options);
  } else {
    return absl::NotFoundError(absl::StrCat("recording '", options.path, "' does not exist"));
  }
  if (status.ok()) status = recording->SetCalibration(options);
  if (!status.ok()) return status;
  return recording;
}

absl::Status Recording::OpenPcdFolder(const RecordingOptions& options) {
  std::vector<fs::path> files;
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(options.path, error)) {
    if (entry.is_regular_file() && entry.path().extension() == ".pcd")
      files.push_back(entry.path());
  }
  if (error)
    return absl::NotFoundError(absl::StrCat("recording '", options.path, "': ", error.message()));
  if (files.empty())
    return absl::InvalidArgumentError(absl::StrCat(
        "recording '", options.path, "' holds no .pcd file and no depth.txt (TUM layout)"));
  std::vector<std::pair<double, std::string>> stamped;
  bool all_stamped = true;
  for (const fs::path& file : files) {
    double seconds = 0;
    all_stamped &= StampFromStem(file.stem().string(), &seconds);
    stamped.emplace_back(seconds, file.string());
  }
  if (all_stamped) {
    std::sort(stamped.begin(), stamped.end());
  } else {
    std::sort(stamped.begin(), stamped.end(),
              [](const auto& a, const auto& b) { return a.second < b.second; });
    for (size_t i = 0; i < stamped.size(); ++i) stamped[i].first = i / options.rate_hz;
  }
  for (size_t i = 1; i < stamped.size(); ++i) {
    if (stamped[i].first <= stamped[i - 1].first)
      return absl::InvalidArgumentError(absl::StrCat("recording '", options.path, "': '",
                                                     stamped[i].second, "' has the stamp of '",
                                                     stamped[i - 1].second, "'"));
  }
  for (const auto& [seconds, file] : stamped)
    frames_.push_back({seconds - stamped.front().first, "", file});
  period_s_ = frames_.size() == 1 ? 1.0 / options.rate_hz
                                  : frames_.back().offset_s * frames_.size() / (frames_.size() - 1);
  return absl::OkStatus();
}

absl::Status Recording::OpenTum(const RecordingOptions& options) {
  if (options.camera_info_file.empty())
    return absl::InvalidArgumentError(
        absl::StrCat("recording '", options.path,
                     "' (TUM layout) needs camera_info_file: its depth images "
                     "carry no intrinsics"));
  const fs::path folder(options.path);
  absl::StatusOr<std::vector<std::pair<double, std::string>>> depth =
      ReadTumList(folder, "depth.txt");
  if (!depth.ok()) return depth.status();
  absl::StatusOr<std::vector<std::pair<double, std::string>>> colour =
      ReadTumList(folder, "rgb.txt");
  if (!colour.ok()) return colour.status();
  for (const auto& [stamp, file] : *depth) {
    const double t = stamp;  // a structured binding cannot be captured before C++20 in clang 14.
    const auto nearest = std::min_element(colour->begin(), colour->end(), [t](auto& a, auto& b) {
      return std::abs(a.first - t) < std::abs(b.first - t);
    });
    if (std::abs(nearest->first - stamp) > kMaxColourDepthGapS) continue;
    frames_.push_back({stamp - depth->front().first, nearest->second, file});
  }
  if (frames_.empty())
    return absl::InvalidArgumentError(absl::StrCat(
        "recording '", options.path, "': no depth frame has a colour frame within 20 ms"));
  const double first = frames_.front().offset_s;
  for (Files& f : frames_) f.offset_s -= first;
  period_s_ = frames_.size() == 1 ? 1.0 / options.rate_hz
                                  : frames_.back().offset_s * frames_.size() / (frames_.size() - 1);
  has_colour_ = true;
  return absl::OkStatus();
}

absl::Status Recording::SetCalibration(const RecordingOptions& options) {
  if (!options.camera_info_file.empty()) {
    absl::StatusOr<camera::NamedCalibration> info =
        camera::LoadCameraInfoYaml(options.camera_info_file);
    if (!info.ok()) return info.status();
    calibration_ = info->calibration;
  }
  if (layout_ == Layout::kTum) {
    width_ = calibration_->width;
    height_ = calibration_->height;
    organised_ = true;
    for (const Files& f : frames_) {
      for (const std::string& image : {f.colour, f.depth}) {
        if (absl::Status s = CheckPngSize(image, width_, height_); !s.ok()) return s;
      }
    }
    absl::StatusOr<camera::CameraModel> model = camera::CameraModel::Create(*calibration_);
    if (!model.ok()) return model.status();
    rays_.resize(static_cast<size_t>(width_) * height_);
    for (int row = 0; row < height_; ++row) {
      for (int col = 0; col < width_; ++col) {
        absl::StatusOr<Eigen::Vector3d> ray = model->PixelToRay(Eigen::Vector2d(col, row));
        if (!ray.ok()) return ray.status();
        rays_[static_cast<size_t>(row) * width_ + col] = (*ray / ray->z()).cast<float>();
      }
    }
    return absl::OkStatus();
  }
  // PCD: every file's shape agrees with the first's and with the camera.
  for (size_t k = 0; k < frames_.size(); ++k) {
    PcdShape shape;
    if (absl::Status s = CheckPcdFile(frames_[k].depth, &shape); !s.ok()) return s;
    if (!shape.Has("x") || !shape.Has("y") || !shape.Has("z"))
      return absl::InvalidArgumentError(
          absl::StrCat("pcd_file '", frames_[k].depth, "' has no x, y, z fields"));
    const bool colour = shape.Has("rgb") || shape.Has("rgba");
    if (k == 0) {
      width_ = static_cast<int>(shape.width);
      height_ = static_cast<int>(shape.height);
      organised_ = shape.height > 1;
      has_colour_ = colour && organised_;
    } else if (shape.width != width_ || shape.height != height_ ||
               (colour && organised_) != has_colour_) {
      return absl::InvalidArgumentError(
          absl::StrCat("pcd_file '", frames_[k].depth, "' is ", shape.width, "x", shape.height,
                       colour ? " with" : " without", " colour, unlike '", frames_[0].depth, "'"));
    }
  }
  if (calibration_ && organised_ &&
      (calibration_->width != width_ || calibration_->height != height_)) {
    return absl::InvalidArgumentError(
        absl::StrCat("pcd_file '", frames_[0].depth, "' is organised ", width_, "x", height_,
                     " but camera_info_file '", options.camera_info_file, "' says ",
                     calibration_->width, "x", calibration_->height));
  }
  if (!calibration_ && organised_) {
    // The fit needs the points in pixel order, NaN included: read the first cloud as it is.
    pcl::PCLPointCloud2 blob;
    pcl::PCDReader reader;
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    if (reader.read(frames_[0].depth, blob) < 0)
      return absl::InvalidArgumentError(
          absl::StrCat("pcd_file '", frames_[0].depth, "' is not a readable PCD file"));
    pcl::PointCloud<pcl::PointXYZ> cloud;
    pcl::fromPCLPointCloud2(blob, cloud);
    std::vector<Eigen::Vector3f> points;
    points.reserve(cloud.size());
    for (const auto& p : cloud.points) points.emplace_back(p.x, p.y, p.z);
    absl::StatusOr<camera::CameraCalibration> fitted = FitPinhole(points, width_, height_);
    if (!fitted.ok())
      return absl::InvalidArgumentError(
          absl::StrCat("pcd_file '", frames_[0].depth, "': ", fitted.status().message()));
    calibration_ = *fitted;
  }
  return absl::OkStatus();
}

PlaybackPoint Recording::PlayingAt(int64_t start_ns, int64_t t_ns) const {
  const double t_s = std::max<int64_t>(0, t_ns - start_ns) * 1e-9;
  double cycle_s = 0, within_s = t_s;
  if (loop_) {
    cycle_s = std::floor(t_s / period_s_) * period_s_;
    within_s = t_s - cycle_s;
  }
  const auto after = std::upper_bound(frames_.begin(), frames_.end(), within_s,
                                      [](double t, const Files& f) { return t < f.offset_s; });
  const size_t k = after == frames_.begin() ? 0 : static_cast<size_t>(after - frames_.begin()) - 1;
  return {k, start_ns + static_cast<int64_t>(std::llround((cycle_s + frames_[k].offset_s) * 1e9))};
}

PlaybackPoint Recording::NextAt(int64_t start_ns, int64_t t_ns) const {
  const PlaybackPoint now = PlayingAt(start_ns, t_ns);
  if (now.stamp_ns >= t_ns) return now;
  if (now.frame + 1 < frames_.size()) {
    return {
        now.frame + 1,
        now.stamp_ns + static_cast<int64_t>(std::llround(
                           (frames_[now.frame + 1].offset_s - frames_[now.frame].offset_s) * 1e9))};
  }
  if (!loop_) return now;
  return {0, now.stamp_ns + static_cast<int64_t>(
                                std::llround((period_s_ - frames_[now.frame].offset_s) * 1e9))};
}

absl::StatusOr<std::shared_ptr<const RecordedFrame>> Recording::Load(size_t k) const {
  if (k >= frames_.size())
    return absl::OutOfRangeError(absl::StrCat("frame ", k, " of ", frames_.size()));
  {
    MutexLock lock(&cache_mutex_);
    if (cached_index_ == k) return cached_;
  }
  absl::StatusOr<RecordedFrame> frame = Decode(k);
  if (!frame.ok()) return frame.status();
  auto shared = std::make_shared<const RecordedFrame>(*std::move(frame));
  MutexLock lock(&cache_mutex_);
  cached_index_ = k;
  cached_ = shared;
  return shared;
}

absl::StatusOr<RecordedFrame> Recording::Decode(size_t k) const {
  try {
    return layout_ == Layout::kTum ? DecodeTum(frames_[k]) : DecodePcd(frames_[k].depth);
  } catch (const std::exception& e) {  // PCL and OpenCV throw on what they cannot read.
    return absl::InvalidArgumentError(
        absl::StrCat("recording frame '", frames_[k].depth, "': ", e.what()));
  }
}

absl::StatusOr<RecordedFrame> Recording::DecodePcd(const std::string& path) const {
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  if (reader.read(path, blob) < 0)
    return absl::InvalidArgumentError(absl::StrCat("pcd_file '", path, "' is not readable"));
  if (static_cast<int>(blob.width) != width_ || static_cast<int>(blob.height) != height_)
    return absl::InvalidArgumentError(absl::StrCat("pcd_file '", path, "' changed size"));
  RecordedFrame frame;
  if (has_colour_) {
    pcl::PointCloud<pcl::PointXYZRGB> cloud;  // PCL reads an OpenNI rgba (U) field as rgb too.
    pcl::fromPCLPointCloud2(blob, cloud);
    cv::Mat bgr(height_, width_, CV_8UC3);
    for (int row = 0; row < height_; ++row) {
      for (int col = 0; col < width_; ++col) {
        const pcl::PointXYZRGB& p = cloud.points[static_cast<size_t>(row) * width_ + col];
        bgr.at<cv::Vec3b>(row, col) = cv::Vec3b(p.b, p.g, p.r);
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
          frame.p_SP_S.emplace_back(p.x, p.y, p.z);
      }
    }
    frame.jpeg = EncodeJpeg(bgr);
    return frame;
  }
  pcl::PointCloud<pcl::PointXYZ> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  frame.p_SP_S.reserve(cloud.size());
  for (const auto& p : cloud.points) {
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      frame.p_SP_S.emplace_back(p.x, p.y, p.z);
  }
  return frame;
}

absl::StatusOr<RecordedFrame> Recording::DecodeTum(const Files& files) const {
  const cv::Mat depth = cv::imread(files.depth, cv::IMREAD_ANYDEPTH);
  if (depth.empty() || depth.type() != CV_16UC1)
    return absl::InvalidArgumentError(
        absl::StrCat("depth image '", files.depth, "' is not a 16-bit single-channel PNG"));
  const cv::Mat colour = cv::imread(files.colour, cv::IMREAD_COLOR);
  if (colour.empty())
    return absl::InvalidArgumentError(
        absl::StrCat("colour image '", files.colour, "' does not decode"));
  if (depth.cols != width_ || depth.rows != height_ || colour.cols != width_ ||
      colour.rows != height_)
    return absl::InvalidArgumentError(
        absl::StrCat("'", files.depth, "' or '", files.colour, "' is not ", width_, "x", height_));
  RecordedFrame frame;
  frame.p_SP_S.reserve(static_cast<size_t>(width_) * height_ / 2);
  const float metres_per_unit = static_cast<float>(1.0 / depth_scale_);
  for (int row = 0; row < height_; ++row) {
    const uint16_t* units = depth.ptr<uint16_t>(row);
    for (int col = 0; col < width_; ++col) {
      if (units[col] == 0) continue;  // no return.
      frame.p_SP_S.push_back(rays_[static_cast<size_t>(row) * width_ + col] *
                             (units[col] * metres_per_unit));
    }
  }
  frame.jpeg = EncodeJpeg(colour);
  return frame;
}

}  // namespace designate::hardware
