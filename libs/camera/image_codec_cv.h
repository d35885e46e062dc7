#pragma once

// Decoding camera frames to OpenCV images: the one place encoded bytes (JPEG, PNG) become a
// cv::Mat. Only code that already works with OpenCV images includes this header; the rest uses
// image_codec.h, which keeps OpenCV out.

#include <opencv2/core/mat.hpp>
#include <string_view>

namespace designate::camera {

enum class ImageColor { kBgr, kGray };

/// `encoded` (JPEG or PNG bytes) as an 8-bit BGR or grey image; an empty Mat when the bytes are
/// empty or do not decode (callers name the source in their error). The bytes are only read.
cv::Mat DecodeImage(std::string_view encoded, ImageColor color = ImageColor::kBgr);

/// True when `bytes` start with the JPEG start-of-image marker (FF D8).
bool IsJpeg(std::string_view bytes);

}  // namespace designate::camera
