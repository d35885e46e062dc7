# Cameras as the pipeline sees them: the calibrated model (pixel <-> ray), camera_info YAML,
# checkerboard calibration, and image decoding. Drivers, perception and clients all use it.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
designate_library(designate_camera
  SOURCES camera_model.cc camera_info_yaml.cc calibration.cc image_codec.cc
  PUBLIC_DEPS Eigen3::Eigen absl::status absl::statusor absl::strings
  DEPS absl::str_format yaml-cpp opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d)
# OpenCV headers stay inside the .cc files, but for image_codec_cv.h, which only code that already
# uses OpenCV includes.
target_include_directories(designate_camera PUBLIC ${OpenCV_INCLUDE_DIRS})
