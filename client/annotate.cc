#include "client/annotate.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "client/overlay.h"
#include "libs/camera/image_codec.h"
#include "libs/camera/image_codec_cv.h"

namespace designate::client {

absl::StatusOr<std::string> AnnotateDesignation(const std::string& jpeg, const v1::Pixel& clicked,
                                                const v1::DesignateResult& result,
                                                const std::string& file_name) {
  cv::Mat image = camera::DecodeImage(jpeg);
  if (image.empty()) return absl::InvalidArgumentError("the frame does not decode");
  DrawClick(image, clicked);
  DrawPois(image, result);
  DrawBanner(image, DescribeResult(result));
  std::vector<uint8_t> png;
  cv::imencode(".png", image, png);
  return camera::EncodeForFile(std::string(png.begin(), png.end()), file_name);
}

}  // namespace designate::client
