#pragma once

// Where tests find ../shared (real robot descriptions and clouds): $DESIGNATE_SHARED_DIR, else
// the path CMake saw at configure time.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace designate::testing {

inline std::string SharedDir() {
  const char* env = std::getenv("DESIGNATE_SHARED_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(DESIGNATE_SHARED_DIR);
}

/// True when `relative` (say "robots/ur5.urdf") exists under SharedDir().
inline bool HaveShared(const std::string& relative) {
  std::error_code error;
  return std::filesystem::exists(SharedDir() + "/" + relative, error);
}

inline std::string SharedRobot(const std::string& file) { return SharedDir() + "/robots/" + file; }

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace designate::testing

/// Skips the current test (ctest lists it as skipped) when ../shared lacks `relative`: a user
/// who clones the project alone has no ../shared, and every other test still runs.
#define DESIGNATE_SKIP_WITHOUT_SHARED(relative)                                             \
  do {                                                                                      \
    if (!::designate::testing::HaveShared(relative)) {                                      \
      GTEST_SKIP() << "needs " << ::designate::testing::SharedDir() << "/" << (relative)    \
                   << " (the project's shared/ data beside the checkout), which is absent"; \
    }                                                                                       \
  } while (false)
