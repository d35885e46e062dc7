# The device layer: device interfaces, the rig and its description, the drivers. Pure C++, no
# gRPC (services/hardware_gateway is its gRPC adapter).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(PCL REQUIRED COMPONENTS common io)
include(EmbedAssets)

# The built-in rig description and scenes, compiled in: a library of its own, so that a service
# that only needs the default URDF (perception's self-filter) does not link the device layer.
set(assets rigs/eod_rig.urdf rigs/eod_rig.yaml rigs/variants/rgbd_mast.yaml rigs/variants/rgbd_ptu.yaml
    rigs/variants/lidar3d_mast.yaml scenes/objects_on_ground.yaml scenes/bag_on_table.yaml
    scenes/calibration_board.yaml)
designate_embed_assets(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/assets_data.cc"
                       ROOT "${CMAKE_CURRENT_SOURCE_DIR}/assets" FILES ${assets})
designate_library(designate_assets
  SOURCES "${CMAKE_CURRENT_BINARY_DIR}/assets_data.cc"
  PUBLIC_DEPS absl::strings)

# The organised colour PCD writer (designate-cli record writes what replay/recording.cc reads):
# a library of its own, so the CLI links OpenCV's core and not the device layer or PCL.
designate_library(designate_organised_pcd
  SOURCES replay/organised_pcd.cc
  PUBLIC_DEPS designate_camera absl::status absl::statusor opencv_core Eigen3::Eigen
  DEPS absl::strings)
target_include_directories(designate_organised_pcd PUBLIC ${OpenCV_INCLUDE_DIRS})

# The device interfaces, rig building and the pure simulation models.
designate_library(designate_hardware
  SOURCES aiming.cc device_clock.cc joint_state_store.cc rig.cc scan_lines.cc sensor_config.cc
          sim/shapes.cc sim/scene.cc sim/sim_world.cc sim/lidar_model.cc sim/depth_models.cc
          sim/renderer.cc replay/pcd_header.cc replay/recording.cc device_health.cc pan_tilt_axis.cc
          real/byte_stream.cc real/endpoint_config.cc real/scip2_protocol.cc real/ptu_protocol.cc
          real/sensor_clock.cc
  PUBLIC_DEPS designate_robot_model designate_camera designate_config designate_assets Eigen3::Eigen
              yaml-cpp absl::status absl::statusor absl::strings
  DEPS absl::str_format opencv_core opencv_imgproc opencv_imgcodecs ${PCL_COMMON_LIBRARIES}
       ${PCL_IO_LIBRARIES})
target_include_directories(designate_hardware PRIVATE ${PCL_INCLUDE_DIRS})
if(DESIGNATE_SANITIZE)
  # The sanitizer build compiles at -O1 (tests/run.sh); the ray caster behind every simulated
  # camera frame and lidar line keeps -O2 there, or a 1280x720 frame takes 4-7 s under ASan and
  # clients' deadlines (10 s) expire on a busy machine. Still instrumented: -O2 changes speed only.
  set_source_files_properties(sim/shapes.cc sim/renderer.cc TARGET_DIRECTORY designate_hardware
                              PROPERTIES COMPILE_OPTIONS -O2)
endif()

# Drivers register themselves by name; an object library keeps every registration linked.
add_library(designate_hardware_drivers OBJECT
  sim/sim_pan_tilt.cc sim/sim_arm.cc sim/sim_base.cc sim/sim_camera.cc sim/sim_tilting_lidar.cc sim/sim_frame_sensor.cc
  replay/replay_camera.cc replay/replay_range_sensor.cc replay/recording_devices.cc
  real/flir_ptu.cc real/hokuyo_scip2.cc real/opencv_camera.cc)
target_link_libraries(designate_hardware_drivers PUBLIC designate_hardware opencv_core opencv_imgcodecs
                      opencv_imgproc opencv_videoio Threads::Threads
                      ${PCL_COMMON_LIBRARIES} ${PCL_IO_LIBRARIES})
target_include_directories(designate_hardware_drivers PRIVATE ${PCL_INCLUDE_DIRS})
designate_warnings(designate_hardware_drivers)

# Wire-protocol emulators of the real devices (docs/hardware_gateway.md, "Emulators").
designate_library(designate_emulators
  SOURCES emulators/emulator_server.cc emulators/ptu_emulator.cc emulators/hokuyo_emulator.cc
          emulators/emulated_world.cc emulators/emulated_rig.cc
  PUBLIC_DEPS designate_hardware Threads::Threads)
designate_executable(designate-emulate-ptu SOURCES emulators/emulate_ptu_main.cc
                     DEPS designate_emulators CLI11::CLI11)
designate_executable(designate-emulate-hokuyo SOURCES emulators/emulate_hokuyo_main.cc
                     DEPS designate_emulators CLI11::CLI11)
