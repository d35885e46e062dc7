#pragma once

// A recorded RGB-D sequence played back on the rig clock: the frames of a camera and the 3D
// points taken with them, sharing stamps, so a click on frame k is answered from cloud k.
//
// Three layouts (docs/hardware_gateway.md "Recorded sequences"):
// - one organised PCD file (x y z, with rgb or rgba for a colour image): a single frame, looped;
// - a folder of PCD files named by their stamps ("1305031102.175304.pcd", seconds; a stem above
//   1e14 is nanoseconds), played at those stamps (names that are not numbers: `rate_hz` apart,
//   in name order);
// - a TUM RGB-D folder: rgb.txt and depth.txt ("stamp path" lines, '#' comments), 8-bit colour
//   and 16-bit depth PNGs registered to the colour camera, depth in units of 1/depth_scale m
//   (5000: TUM's). Each depth frame is paired with the nearest colour frame within 20 ms.
//
// Points are in the camera's optical frame (+z forward, +x right, +y down). The calibration comes
// from a camera_info YAML, or for an organised PCD without one, from the points themselves (a
// least-squares pinhole fit, refused when it leaves more than a pixel of residual: a cloud
// organised by projecting another sensor's points leaves up to 0.4 px).
//
// Everything that can be checked without decoding the frames is checked when the recording is
// opened (every file exists, every depth image and PCD has the calibration's size, stamps
// increase); a frame that fails to decode later is an error of that capture only.
//
// Thread safety: Load may be called from several threads; it keeps the last frame decoded.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "libs/camera/camera_model.h"
#include "libs/common/mutex.h"

namespace designate::hardware {

struct RecordingOptions {
  std::string path;              // a .pcd file, a folder of .pcd files, or a TUM RGB-D folder.
  std::string camera_info_file;  // empty: fitted from an organised PCD (required for TUM).
  double depth_scale = 5000;     // TUM depth PNG units per metre.
  double rate_hz = 10;           // frame rate when the files carry no stamps.
  bool loop = true;              // false: the last frame holds after the end.
};

struct RecordedFrame {
  std::string jpeg;                     // the colour image; empty when the recording has none.
  std::vector<Eigen::Vector3f> p_SP_S;  // the valid points, optical frame S, m.
};

/// Where playback is at a time: which frame plays and the stamp its showing started at.
struct PlaybackPoint {
  size_t frame = 0;
  int64_t stamp_ns = 0;
};

class Recording {
 public:
  enum class Layout { kPcdFile, kPcdFolder, kTum };

  /// Opens and checks the recording. NOT_FOUND for a missing path or file, INVALID_ARGUMENT
  /// naming the file and the problem otherwise.
  static absl::StatusOr<std::unique_ptr<Recording>> Open(const RecordingOptions& options);

  Layout layout() const { return layout_; }
  size_t size() const { return frames_.size(); }
  /// The calibration; nullopt for an unorganised PCD recording without a camera_info file.
  const std::optional<camera::CameraCalibration>& calibration() const { return calibration_; }
  bool has_colour() const { return has_colour_; }
  /// Frame k's start, seconds after the first frame's.
  double offset_s(size_t k) const { return frames_[k].offset_s; }
  /// The length of one pass, seconds (the last frame lasts as long as the frames before it).
  double period_s() const { return period_s_; }

  /// The frame playing at `t_ns` when playback started at `start_ns` (looping or holding the
  /// last frame); before the start, the first frame.
  PlaybackPoint PlayingAt(int64_t start_ns, int64_t t_ns) const;
  /// The first frame that starts at or after `t_ns`. Without looping, past the end: the last.
  PlaybackPoint NextAt(int64_t start_ns, int64_t t_ns) const;

  /// Frame k decoded (the last one asked for is kept). INVALID_ARGUMENT naming the file when it
  /// does not decode or disagrees with what was checked at Open.
  absl::StatusOr<std::shared_ptr<const RecordedFrame>> Load(size_t k) const;

 private:
  struct Files {
    double offset_s = 0;
    std::string colour;  // TUM: the colour PNG; empty for PCD (its colour is inside).
    std::string depth;   // TUM: the depth PNG; PCD: the cloud.
  };
  Recording() = default;
  absl::Status OpenPcdFolder(const RecordingOptions& options);
  absl::Status OpenTum(const RecordingOptions& options);
  absl::Status SetCalibration(const RecordingOptions& options);
  absl::StatusOr<RecordedFrame> Decode(size_t k) const;
  absl::StatusOr<RecordedFrame> DecodePcd(const std::string& path) const;
  absl::StatusOr<RecordedFrame> DecodeTum(const Files& files) const;

  Layout layout_ = Layout::kPcdFile;
  std::vector<Files> frames_;
  double period_s_ = 0.1;
  bool loop_ = true;
  double depth_scale_ = 5000;
  bool organised_ = false;
  int width_ = 0, height_ = 0;  // the PCDs' organised size, or the TUM images'.
  bool has_colour_ = false;
  std::optional<camera::CameraCalibration> calibration_;
  std::vector<Eigen::Vector3f> rays_;  // TUM: each pixel's ray with z = 1.

  mutable Mutex cache_mutex_;
  mutable size_t cached_index_ ABSL_GUARDED_BY(cache_mutex_) = SIZE_MAX;
  mutable std::shared_ptr<const RecordedFrame> cached_ ABSL_GUARDED_BY(cache_mutex_);
};

/// The pinhole fit of an organised cloud (x, y, z per pixel, row-major, NaN for none): K's fx,
/// fy, cx, cy by least squares over the valid points. INVALID_ARGUMENT when fewer than 100
/// points are valid or the fit leaves an RMS residual above `max_rms_px`.
absl::StatusOr<camera::CameraCalibration> FitPinhole(const std::vector<Eigen::Vector3f>& p_SP_S,
                                                     int width, int height,
                                                     double max_rms_px = 1.0);

}  // namespace designate::hardware
