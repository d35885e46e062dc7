#include "libs/orchestration/write_failures.h"

#include "absl/strings/str_cat.h"

namespace designate::orchestration {
namespace {

bool IsPowerOfTen(int64_t n) {
  while (n >= 10 && n % 10 == 0) n /= 10;
  return n == 1;
}

}  // namespace

void WriteFailures::Record(absl::string_view kind, const absl::Status& status, int64_t stamp_ns) {
  if (status.ok()) return;
  int64_t count = 0;
  {
    MutexLock lock(&mutex_);
    count = ++snapshot_.counts[std::string(kind)];
    snapshot_.last_error = absl::StrCat(kind, ": ", status.message());
    snapshot_.last_error_stamp_ns = stamp_ns;
  }
  if (log_ && IsPowerOfTen(count)) log_(kind, status, count);
}

WriteFailures::Snapshot WriteFailures::Get() const {
  MutexLock lock(&mutex_);
  return snapshot_;
}

}  // namespace designate::orchestration
