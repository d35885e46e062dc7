#include "libs/common/check.h"

#include <cstdio>
#include <cstdlib>

namespace designate::internal {

void CheckFailed(const char* condition, const char* file, int line, const char* message) {
  std::fprintf(stderr, "%s:%d: DESIGNATE_CHECK(%s) failed: %s\n", file, line, condition, message);
  std::fflush(stderr);
  std::abort();
}

}  // namespace designate::internal
