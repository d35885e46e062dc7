#pragma once

// DESIGNATE_CHECK(condition, message): a broken invariant or a precondition a header states,
// checked in every build (release, sanitizer, fuzz; NDEBUG does not turn it off, unlike assert).
// On failure it prints the file, line, condition and message to stderr and aborts: a caller
// passed what the contract forbids, and going on would compute with garbage (Drake's
// DRAKE_DEMAND). Expected failures, bad input from a client among them, are absl::Status
// instead, never a check.
//
// Use it where the cost is one comparison beside real work (a size at a function's entry), not
// inside inner loops.

namespace designate::internal {

[[noreturn]] void CheckFailed(const char* condition, const char* file, int line,
                              const char* message);

}  // namespace designate::internal

#define DESIGNATE_CHECK(condition, message)                                        \
  do {                                                                             \
    if (!(condition)) [[unlikely]] {                                               \
      ::designate::internal::CheckFailed(#condition, __FILE__, __LINE__, message); \
    }                                                                              \
  } while (false)
