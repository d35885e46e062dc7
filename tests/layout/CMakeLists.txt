# The dependency rule on includes (docs/architecture.md), and a check that the checker fails on a
# planted violation.
add_test(NAME layout_test COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/layout_test.sh" "${PROJECT_SOURCE_DIR}")
add_test(NAME layout_self_test COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/layout_test.sh" --self-test)
# clang-format's output is the project's format: the check fails on any file it would change.
add_test(NAME format_test COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/format_test.sh" "${PROJECT_SOURCE_DIR}")
# clang's -Wthread-safety over the sources with annotated members (the build itself is GCC).
add_test(NAME thread_safety_test
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/thread_safety_test.sh" "${PROJECT_SOURCE_DIR}" "${CMAKE_BINARY_DIR}")
set_tests_properties(thread_safety_test PROPERTIES TIMEOUT 900)
add_test(NAME thread_safety_self_test
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/thread_safety_test.sh" --self-test)
