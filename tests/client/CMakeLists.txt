find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
designate_test(ocu_session_test SOURCES ocu_session_test.cc
  DEPS designate_ocu_view designate_ocu_session opencv_core opencv_imgcodecs)
# designate-ocu in a real (virtual) window, driven by xdotool.
add_test(NAME ocu_window_test
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/ocu_window_test.sh" "${CMAKE_BINARY_DIR}/bin")
set_tests_properties(ocu_window_test PROPERTIES TIMEOUT 300)
# A fleet file with two robots on loopback (one over mutual TLS) and one down.
add_test(NAME fleet_test
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/fleet_test.sh" "${CMAKE_BINARY_DIR}/bin" "${PROJECT_SOURCE_DIR}/deploy")
set_tests_properties(fleet_test PROPERTIES TIMEOUT 300)
designate_test(fleet_file_test SOURCES fleet_file_test.cc DEPS designate_client)
