#pragma once

// The library boundary for exceptions: OMPL, PCL, FCL, OpenCV and yaml-cpp report some failures
// (a bad allocation, an internal assertion, malformed input deep inside) by throwing. Our
// libraries call them inside Guarded, so such a failure becomes INTERNAL with its cause, never an
// exception crossing into a service.

#include <exception>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace designate::geometry {

/// Runs `body` (returning absl::Status or absl::StatusOr<T>); an exception thrown inside becomes
/// INTERNAL naming `library` and the exception's message.
template <typename Body>
auto Guarded(const char* library, Body&& body) -> decltype(body()) {
  try {
    return std::forward<Body>(body)();
  } catch (const std::exception& e) {
    return absl::InternalError(absl::StrCat(library, " failed: ", e.what()));
  } catch (...) {
    return absl::InternalError(
        absl::StrCat(library, " failed with an exception that is not a std::exception"));
  }
}

}  // namespace designate::geometry
