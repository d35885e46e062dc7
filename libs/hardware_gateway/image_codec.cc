#include "libs/hardware_gateway/image_codec.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace designate::hardware {

absl::StatusOr<std::string> EncodeForFile(const std::string& encoded, absl::string_view file_name) {
  const std::string name = absl::AsciiStrToLower(file_name);
  const bool png = absl::EndsWith(name, ".png");
  const bool jpeg = absl::EndsWith(name, ".jpg") || absl::EndsWith(name, ".jpeg");
  if (!png && !jpeg) {
    return absl::InvalidArgumentError(absl::StrCat("'", file_name, "' must end in .png, .jpg or .jpeg"));
  }
  const bool is_jpeg = encoded.size() > 2 && static_cast<uint8_t>(encoded[0]) == 0xFF &&
                       static_cast<uint8_t>(encoded[1]) == 0xD8;
  if (jpeg && is_jpeg) return encoded;
  const cv::Mat raw(1, static_cast<int>(encoded.size()), CV_8U, const_cast<char*>(encoded.data()));
  const cv::Mat image = cv::imdecode(raw, cv::IMREAD_COLOR);
  if (image.empty()) return absl::InvalidArgumentError("the image does not decode");
  std::vector<uint8_t> out;
  cv::imencode(png ? ".png" : ".jpg", image, out);
  return std::string(out.begin(), out.end());
}

}  // namespace designate::hardware
