#pragma once

// Bounds on the strings and counts a client sends (docs/limits.md). Identifiers and reasons end up
// in the audit log, in every reader's ListDesignations and in log lines, so they are short
// printable text; a count beyond what a service would ever answer is refused rather than wrapped.

#include <cstddef>
#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace designate::wire {

inline constexpr size_t kMaxIdBytes = 128;       // client ids, camera ids, names.
inline constexpr size_t kMaxReasonBytes = 1024;  // a Stop's reason, free text.

/// INVALID_ARGUMENT naming `field` when `value` is longer than `max_bytes`, or holds a control
/// character (a newline or escape would forge log lines).
absl::Status CheckText(absl::string_view value, absl::string_view field, size_t max_bytes);

/// `value` cut to `max_bytes` (marked "..."), control characters replaced by '?': for text that
/// is logged but never refused (a Stop's reason).
std::string Printable(absl::string_view value, size_t max_bytes);

/// INVALID_ARGUMENT naming `field` when `value` is over `max`.
absl::Status CheckAtMost(uint64_t value, absl::string_view field, uint64_t max);

}  // namespace designate::wire
