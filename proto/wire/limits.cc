#include "proto/wire/limits.h"

#include "absl/strings/str_cat.h"

namespace designate::wire {
namespace {

/// A byte that would break or forge a log line (newline, escape, DEL ...).
bool IsControl(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u < 0x20 || u == 0x7f;
}

}  // namespace

absl::Status CheckText(absl::string_view value, absl::string_view field, size_t max_bytes) {
  if (value.size() > max_bytes) {
    return absl::InvalidArgumentError(
        absl::StrCat(field, " is ", value.size(), " bytes long, over the limit of ", max_bytes));
  }
  for (size_t i = 0; i < value.size(); ++i) {
    if (IsControl(value[i])) {
      return absl::InvalidArgumentError(absl::StrCat(
          field, " holds a control character (byte ",
          static_cast<int>(static_cast<unsigned char>(value[i])), " at offset ", i, ")"));
    }
  }
  return absl::OkStatus();
}

std::string Printable(absl::string_view value, size_t max_bytes) {
  std::string out(value.substr(0, max_bytes));
  for (char& c : out) {
    if (IsControl(c)) c = '?';
  }
  if (value.size() > max_bytes) out += "...";
  return out;
}

absl::Status CheckAtMost(uint64_t value, absl::string_view field, uint64_t max) {
  if (value <= max) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(field, " ", value, " is over the limit of ", max));
}

}  // namespace designate::wire
