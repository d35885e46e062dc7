#include "services/orchestrator/audit_log.h"

#include <sqlite3.h>

#include "absl/strings/str_cat.h"

namespace designate::orchestrator_service {
namespace {

class Statement {
 public:
  Statement(sqlite3* db, const char* sql) { sqlite3_prepare_v2(db, sql, -1, &statement_, nullptr); }
  ~Statement() { sqlite3_finalize(statement_); }
  sqlite3_stmt* get() const { return statement_; }
  void Text(int i, const std::string& s) {
    sqlite3_bind_text(statement_, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
  }
  void Blob(int i, const std::string& s) {
    sqlite3_bind_blob(statement_, i, s.data(), static_cast<int>(s.size()), SQLITE_TRANSIENT);
  }
  void Int(int i, int64_t v) { sqlite3_bind_int64(statement_, i, v); }
  std::string ColumnBytes(int i) const {
    const void* data = sqlite3_column_blob(statement_, i);
    return data == nullptr
               ? ""
               : std::string(static_cast<const char*>(data), sqlite3_column_bytes(statement_, i));
  }

 private:
  sqlite3_stmt* statement_ = nullptr;
};

}  // namespace

absl::StatusOr<std::unique_ptr<AuditLog>> AuditLog::Open(const std::string& path) {
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK) {
    const std::string why = db != nullptr ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    return absl::UnavailableError(absl::StrCat("audit log '", path, "' cannot be opened: ", why));
  }
  std::unique_ptr<AuditLog> log(new AuditLog(db));
  sqlite3_busy_timeout(db, 5000);
  for (const char* sql :
       {"PRAGMA journal_mode=WAL", "PRAGMA synchronous=FULL",
        "CREATE TABLE IF NOT EXISTS designations (id TEXT PRIMARY KEY, client_id TEXT, "
        "started_ns INTEGER, finished_ns INTEGER, request BLOB, outcome TEXT, message TEXT, "
        "result BLOB)",
        // A designation still RUNNING when the log opens was cut short by the process that ran
        // it (a kill, a crash, a power loss): it never finished and never will.
        "UPDATE designations SET outcome = 'ABORTED', message = 'interrupted: the orchestrator "
        "stopped before the designation ended' WHERE outcome = 'RUNNING'"}) {
    if (absl::Status s = log->Exec(sql); !s.ok()) {
      return absl::UnavailableError(absl::StrCat("audit log '", path, "': ", s.message()));
    }
  }
  return log;
}

AuditLog::~AuditLog() { sqlite3_close(db_); }

absl::Status AuditLog::Exec(const char* sql) const {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string why = error != nullptr ? error : "unknown error";
    sqlite3_free(error);
    return absl::InternalError(why);
  }
  return absl::OkStatus();
}

absl::Status AuditLog::Start(const AuditRecord& r) {
  MutexLock lock(&mutex_);
  Statement st(db_, "INSERT INTO designations VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  st.Text(1, r.designation_id);
  st.Text(2, r.client_id);
  st.Int(3, r.started_ns);
  st.Int(4, r.finished_ns);
  st.Blob(5, r.request);
  st.Text(6, r.outcome);
  st.Text(7, r.message);
  st.Blob(8, r.result);
  if (sqlite3_step(st.get()) != SQLITE_DONE)
    return absl::InternalError(absl::StrCat("audit log: ", sqlite3_errmsg(db_)));
  return absl::OkStatus();
}

absl::Status AuditLog::Finish(const AuditRecord& r) {
  MutexLock lock(&mutex_);
  Statement st(db_,
               "UPDATE designations SET finished_ns = ?2, outcome = ?3, message = ?4, result = ?5 "
               "WHERE id = ?1");
  st.Text(1, r.designation_id);
  st.Int(2, r.finished_ns);
  st.Text(3, r.outcome);
  st.Text(4, r.message);
  st.Blob(5, r.result);
  if (sqlite3_step(st.get()) != SQLITE_DONE)
    return absl::InternalError(absl::StrCat("audit log: ", sqlite3_errmsg(db_)));
  return absl::OkStatus();
}

absl::StatusOr<std::vector<AuditRecord>> AuditLog::List(int limit,
                                                        const std::string& client_id) const {
  MutexLock lock(&mutex_);
  Statement st(
      db_,
      client_id.empty()
          ? "SELECT * FROM designations ORDER BY started_ns DESC LIMIT ?1"
          : "SELECT * FROM designations WHERE client_id = ?2 ORDER BY started_ns DESC LIMIT ?1");
  st.Int(1, limit);
  if (!client_id.empty()) st.Text(2, client_id);
  std::vector<AuditRecord> records;
  int rc;
  while ((rc = sqlite3_step(st.get())) == SQLITE_ROW) {
    AuditRecord r;
    r.designation_id = st.ColumnBytes(0);
    r.client_id = st.ColumnBytes(1);
    r.started_ns = sqlite3_column_int64(st.get(), 2);
    r.finished_ns = sqlite3_column_int64(st.get(), 3);
    r.request = st.ColumnBytes(4);
    r.outcome = st.ColumnBytes(5);
    r.message = st.ColumnBytes(6);
    r.result = st.ColumnBytes(7);
    records.push_back(std::move(r));
  }
  if (rc != SQLITE_DONE)
    return absl::InternalError(absl::StrCat("audit log: ", sqlite3_errmsg(db_)));
  return records;
}

}  // namespace designate::orchestrator_service
