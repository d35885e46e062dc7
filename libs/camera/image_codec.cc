#include "libs/camera/image_codec.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "libs/camera/image_codec_cv.h"

namespace designate::camera {

cv::Mat DecodeImage(std::string_view encoded, ImageColor color) {
  if (encoded.empty()) return {};
  // imdecode only reads its input; the Mat header wraps the bytes without copying them.
  const cv::Mat raw(1, static_cast<int>(encoded.size()), CV_8U, const_cast<char*>(encoded.data()));
  try {
    return cv::imdecode(raw, color == ImageColor::kGray ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    return {};  // corrupt bytes that OpenCV's decoder rejects by throwing: "does not decode".
  }
}

bool IsJpeg(std::string_view bytes) {
  return bytes.size() > 2 && static_cast<uint8_t>(bytes[0]) == 0xFF &&
         static_cast<uint8_t>(bytes[1]) == 0xD8;
}

absl::StatusOr<std::string> EncodeForFile(const std::string& encoded, absl::string_view file_name) {
  const std::string name = absl::AsciiStrToLower(file_name);
  const bool png = absl::EndsWith(name, ".png");
  const bool jpeg = absl::EndsWith(name, ".jpg") || absl::EndsWith(name, ".jpeg");
  if (!png && !jpeg) {
    return absl::InvalidArgumentError(
        absl::StrCat("'", file_name, "' must end in .png, .jpg or .jpeg"));
  }
  if (jpeg && IsJpeg(encoded)) return encoded;
  const cv::Mat image = DecodeImage(encoded);
  if (image.empty()) return absl::InvalidArgumentError("the image does not decode");
  std::vector<uint8_t> out;
  cv::imencode(png ? ".png" : ".jpg", image, out);
  return std::string(out.begin(), out.end());
}

}  // namespace designate::camera
