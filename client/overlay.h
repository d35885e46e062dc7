#pragma once

// Drawing a designation onto an image: the clicked pixel, and the estimated and refined POIs and
// the goal projected back through the clicked camera's model at the frame's capture pose. Shared
// by designate-cli's annotated image and designate-ocu's window. Clients only: OpenCV is fine here.

#include <opencv2/core.hpp>
#include <string>

#include "designate/v1/orchestrator.pb.h"

namespace designate::client {

/// A cross at `clicked` (image pixels), labelled.
void DrawClick(cv::Mat& image, const v1::Pixel& clicked);

/// The POIs (and the goal position) of `result`, projected with result.camera_info() from
/// result.camera_pose(). Points behind the camera or outside the image are left out.
void DrawPois(cv::Mat& image, const v1::DesignateResult& result);

/// Where the robot would stand after the approach `result` suggests (result.approach()'s
/// outline, and its route from where it stands), projected like the POIs. Nothing without an
/// outline or a camera pose; what lies behind the camera is cut at a plane just in front of it.
void DrawApproach(cv::Mat& image, const v1::DesignateResult& result);

/// The reach view's cells tinted over `image` (scaled when its size differs from the view's):
/// green where the arm reaches now, blue where it would after an approach; the rest untouched.
void DrawReach(cv::Mat& image, const v1::ReachView& view);

/// A band across the top of `image` (black by default) holding `text` in white; `row` 1 puts it
/// just below the first.
void DrawBanner(cv::Mat& image, const std::string& text,
                const cv::Scalar& background = cv::Scalar(0, 0, 0), int row = 0);

/// "designation ID  ik 6D  path N points  plan only|EXECUTED".
std::string DescribeResult(const v1::DesignateResult& result);

}  // namespace designate::client
