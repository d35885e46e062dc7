#pragma once

// The designation audit log: one row per designation, failed ones too, in SQLite with a
// write-ahead log and full sync, so it survives a restart and a kill -9. Rows are written when a
// designation starts (outcome "RUNNING") and updated when it ends. Thread safe.

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "libs/common/mutex.h"

struct sqlite3;

namespace designate::orchestrator_service {

struct AuditRecord {
  std::string designation_id;
  std::string client_id;
  int64_t started_ns = 0;
  int64_t finished_ns = 0;
  std::string request;  // serialized DesignateRequest.
  std::string outcome;  // "RUNNING", "OK" or a status code name.
  std::string message;
  std::string result;  // serialized DesignateResult (stage times and whatever was reached).
};

class AuditLog {
 public:
  /// Opens or creates the database at `path` (":memory:" for tests). UNAVAILABLE naming the
  /// path when it cannot be opened. Rows left RUNNING by a process that died are marked ABORTED
  /// ("interrupted: ..."): one orchestrator owns a log, so nothing else can still be running them.
  static absl::StatusOr<std::unique_ptr<AuditLog>> Open(const std::string& path);
  ~AuditLog();

  absl::Status Start(const AuditRecord& record);
  absl::Status Finish(const AuditRecord& record);
  /// Newest first; empty client_id: every client.
  absl::StatusOr<std::vector<AuditRecord>> List(int limit, const std::string& client_id) const;

 private:
  explicit AuditLog(sqlite3* db) : db_(db) {}
  absl::Status Exec(const char* sql) const;
  mutable Mutex mutex_;
  sqlite3* const db_;  // its statements run under mutex_ (SQLite's connection is not shared).
};

}  // namespace designate::orchestrator_service
