#pragma once

// What designate-ocu's window shows: the video (live, or the clicked frame frozen with the plan
// drawn on it and a live inset), a banner with the mode, and a panel below with the stages as they
// stream, the latest messages and the keys.

#include <opencv2/core.hpp>

#include "client/ocu/session.h"

namespace designate::ocu {

/// Height of the panel under the video, pixels.
inline constexpr int kPanelHeight = 130;

/// The window's image: `live` (may be empty) and `session` drawn at the video's own size, the
/// panel below it. `clicked` is session.clicked()'s frame, decoded (the caller keeps it: the
/// window redraws every 30 ms). A click at (x, y) of this image with y < the video's height is
/// pixel (x, y).
/// `reach` (may be null) is the latest reach view; it shades the live video when it is of
/// `camera_id` and session.shade_reach().
cv::Mat ComposeView(const cv::Mat& live, const cv::Mat& clicked, const std::string& camera_id,
                    const OcuSession& session, const v1::ReachView* reach = nullptr);

/// `jpeg` decoded to BGR; empty when it does not decode.
cv::Mat DecodeFrame(const std::string& jpeg);

}  // namespace designate::ocu
