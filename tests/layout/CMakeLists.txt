# The dependency rule on includes (docs/architecture.md), and a check that the checker fails on a
# planted violation.
add_test(NAME layout_test COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/layout_test.sh" "${PROJECT_SOURCE_DIR}")
add_test(NAME layout_self_test COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/layout_test.sh" --self-test)
# clang-format's output is the project's format: the check fails on any file it would change.
add_test(NAME format_test COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/format_test.sh" "${PROJECT_SOURCE_DIR}")
