# Fuzz targets (docs/limits.md "Fuzzing"). In the regular build each links replay_main.cc and a
# ctest replays its seed corpus (corpus/NAME), under the sanitizers too; with DESIGNATE_FUZZ=ON
# (clang, tests/fuzz/run.sh) each links libFuzzer instead and runs as a fuzzer.
function(designate_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  set(target ${name}_fuzz)
  if(DESIGNATE_FUZZ)
    add_executable(${target} ${name}_fuzz.cc)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} ${name}_fuzz.cc replay_main.cc)
    add_test(NAME fuzz_corpus_${name}
      COMMAND ${target} "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  endif()
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} designate_test_support)
  designate_warnings(${target})
endfunction()

designate_fuzz_target(urdf DEPS designate_robot_model)
designate_fuzz_target(scip2 DEPS designate_hardware absl::strings)
designate_fuzz_target(ptu DEPS designate_hardware absl::strings)
designate_fuzz_target(camera_info DEPS designate_camera)
designate_fuzz_target(cloud DEPS designate_perception_service)
designate_fuzz_target(pcd_header DEPS designate_hardware)
designate_fuzz_target(rig_yaml DEPS designate_hardware_drivers designate_hardware yaml-cpp)
designate_fuzz_target(requests DEPS designate_emulators designate_gateway_service
  designate_perception_service designate_kinematics_service designate_orchestrator_service
  designate_hardware_drivers designate_wire spdlog::spdlog)

# The seed writer for requests_fuzz (regular build only: it reads the bad-input suite's cases).
if(NOT DESIGNATE_FUZZ)
  add_executable(request_seeds request_seeds.cc)
  target_link_libraries(request_seeds PRIVATE gRPC::grpc++ absl::strings designate_test_support)
  designate_warnings(request_seeds)
endif()
