#include "libs/camera/camera_info_yaml.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"

namespace designate::camera {
namespace {

absl::StatusOr<std::vector<double>> ReadMatrix(const YAML::Node& doc, const char* key, int rows,
                                               int cols, bool any_cols = false) {
  const YAML::Node m = doc[key];
  if (!m) return absl::InvalidArgumentError(absl::StrCat("missing '", key, "'"));
  if (!m.IsMap() || !m["data"] || !m["data"].IsSequence()) {
    return absl::InvalidArgumentError(absl::StrCat("'", key, "' needs rows, cols and a data list"));
  }
  std::vector<double> data;
  for (const auto& value : m["data"]) data.push_back(value.as<double>());
  if (m["rows"] && m["cols"]) {
    const int r = m["rows"].as<int>(), c = m["cols"].as<int>();
    if (r * c != static_cast<int>(data.size())) {
      return absl::InvalidArgumentError(
          absl::StrCat("'", key, "' says ", r, "x", c, " but holds ", data.size(), " values"));
    }
  }
  if (!any_cols && static_cast<int>(data.size()) != rows * cols) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", key, "' must hold ", rows * cols, " values, got ", data.size()));
  }
  return data;
}

absl::StatusOr<NamedCalibration> Read(const YAML::Node& doc) {
  NamedCalibration out;
  camera::CameraCalibration& c = out.calibration;
  if (!doc.IsMap() || !doc["image_width"] || !doc["image_height"]) {
    return absl::InvalidArgumentError("needs image_width and image_height");
  }
  c.width = doc["image_width"].as<int>();
  c.height = doc["image_height"].as<int>();
  if (doc["camera_name"]) out.camera_name = doc["camera_name"].as<std::string>();
  c.distortion_model =
      doc["distortion_model"] ? doc["distortion_model"].as<std::string>() : "plumb_bob";
  absl::StatusOr<std::vector<double>> K = ReadMatrix(doc, "camera_matrix", 3, 3);
  if (!K.ok()) return K.status();
  std::copy(K->begin(), K->end(), c.K.begin());
  if (doc["distortion_coefficients"]) {
    absl::StatusOr<std::vector<double>> D = ReadMatrix(doc, "distortion_coefficients", 1, 0, true);
    if (!D.ok()) return D.status();
    c.D = *D;
  }
  if (doc["rectification_matrix"]) {
    absl::StatusOr<std::vector<double>> R = ReadMatrix(doc, "rectification_matrix", 3, 3);
    if (!R.ok()) return R.status();
    std::copy(R->begin(), R->end(), c.R.begin());
  }
  if (doc["projection_matrix"]) {
    absl::StatusOr<std::vector<double>> P = ReadMatrix(doc, "projection_matrix", 3, 4);
    if (!P.ok()) return P.status();
    std::copy(P->begin(), P->end(), c.P.begin());
  }
  if (absl::StatusOr<camera::CameraModel> model = camera::CameraModel::Create(c); !model.ok()) {
    return model.status();
  }
  return out;
}

std::string Matrix(const char* key, int rows, int cols, const double* data, int count) {
  std::vector<std::string> values;
  for (int i = 0; i < count; ++i) values.push_back(absl::StrFormat("%.12g", data[i]));
  return absl::StrCat(key, ":\n  rows: ", rows, "\n  cols: ", cols, "\n  data: [",
                      absl::StrJoin(values, ", "), "]\n");
}

}  // namespace

absl::StatusOr<NamedCalibration> ParseCameraInfoYaml(absl::string_view text,
                                                     absl::string_view source) {
  try {
    absl::StatusOr<NamedCalibration> camera = Read(YAML::Load(std::string(text)));
    if (!camera.ok())
      return absl::InvalidArgumentError(absl::StrCat(source, ": ", camera.status().message()));
    return camera;
  } catch (const YAML::Exception& e) {
    return absl::InvalidArgumentError(absl::StrCat(source, ": ", e.what()));
  }
}

absl::StatusOr<NamedCalibration> LoadCameraInfoYaml(const std::string& path) {
  std::ifstream file(path);
  if (!file)
    return absl::NotFoundError(absl::StrCat("camera_info file '", path, "' cannot be read"));
  std::ostringstream text;
  text << file.rdbuf();
  return ParseCameraInfoYaml(text.str(), path);
}

std::string FormatCameraInfoYaml(const NamedCalibration& camera) {
  const camera::CameraCalibration& c = camera.calibration;
  std::array<double, 12> P = c.P;
  if (std::all_of(P.begin(), P.end(), [](double v) { return v == 0.0; })) {
    P = {c.K[0], c.K[1], c.K[2], 0, c.K[3], c.K[4], c.K[5], 0, c.K[6], c.K[7], c.K[8], 0};
  }
  return absl::StrCat("image_width: ", c.width, "\nimage_height: ", c.height,
                      "\ncamera_name: ", camera.camera_name.empty() ? "camera" : camera.camera_name,
                      "\n", Matrix("camera_matrix", 3, 3, c.K.data(), 9),
                      "distortion_model: ", c.distortion_model, "\n",
                      Matrix("distortion_coefficients", 1, static_cast<int>(c.D.size()), c.D.data(),
                             static_cast<int>(c.D.size())),
                      Matrix("rectification_matrix", 3, 3, c.R.data(), 9),
                      Matrix("projection_matrix", 3, 4, P.data(), 12));
}

}  // namespace designate::camera
