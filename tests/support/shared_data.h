#pragma once

// Where tests find ../shared (real robot descriptions and clouds): $DESIGNATE_SHARED_DIR, else
// the path CMake saw at configure time.

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace designate::testing {

inline std::string SharedDir() {
  const char* env = std::getenv("DESIGNATE_SHARED_DIR");
  return env != nullptr && *env != '\0' ? std::string(env) : std::string(DESIGNATE_SHARED_DIR);
}

inline std::string SharedRobot(const std::string& file) { return SharedDir() + "/robots/" + file; }

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace designate::testing
