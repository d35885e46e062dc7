#include "client/annotate.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "client/overlay.h"
#include "libs/hardware_gateway/image_codec.h"

namespace designate::client {

absl::StatusOr<std::string> AnnotateDesignation(const std::string& jpeg, const v1::Pixel& clicked,
                                                const v1::DesignateResult& result, const std::string& file_name) {
  const cv::Mat raw(1, static_cast<int>(jpeg.size()), CV_8U, const_cast<char*>(jpeg.data()));
  cv::Mat image = cv::imdecode(raw, cv::IMREAD_COLOR);
  if (image.empty()) return absl::InvalidArgumentError("the frame does not decode");
  DrawClick(image, clicked);
  DrawPois(image, result);
  DrawBanner(image, DescribeResult(result));
  std::vector<uint8_t> png;
  cv::imencode(".png", image, png);
  return hardware::EncodeForFile(std::string(png.begin(), png.end()), file_name);
}

}  // namespace designate::client
