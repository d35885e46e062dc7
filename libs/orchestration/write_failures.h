#pragma once

// Writes that failed where the caller cannot fail in turn (an audit-log row, a joint state into
// the orchestrator's joint history): nothing is dropped silently. Each failure is counted by
// kind, the last one kept with its time, and `log` is called for the 1st, 10th, 100th, ...
// failure of a kind (a flood is told, not repeated). The orchestrator shows the counts in
// GetDiagnostics, as a device of its own ("orchestrator").
//
// Thread safety: every method may be called concurrently; `log` runs on the recording thread,
// outside the lock.

#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "libs/common/mutex.h"

namespace designate::orchestration {

class WriteFailures {
 public:
  using Log =
      std::function<void(absl::string_view kind, const absl::Status& status, int64_t count)>;
  explicit WriteFailures(Log log = {}) : log_(std::move(log)) {}

  /// Counts `status` (not OK) under `kind` ("audit_write_failures"); `stamp_ns` is when.
  void Record(absl::string_view kind, const absl::Status& status, int64_t stamp_ns)
      ABSL_LOCKS_EXCLUDED(mutex_);

  struct Snapshot {
    std::map<std::string, int64_t> counts;  // by kind; kinds never failed are absent.
    std::string last_error;                 // "kind: message"; empty when none failed.
    int64_t last_error_stamp_ns = 0;
  };
  Snapshot Get() const ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  const Log log_;
  mutable Mutex mutex_;
  Snapshot snapshot_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace designate::orchestration
