// The audit log across a restart: what a designation cut short by a kill leaves behind.
#include "services/orchestrator/audit_log.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

namespace designate::orchestrator_service {
namespace {

using ::testing::HasSubstr;

TEST(AuditLogTest, ADesignationRunningWhenTheProcessDiedIsAbortedWhenTheLogReopens) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("audit_log_test_" + std::to_string(getpid()) + ".db");
  std::filesystem::remove(path);
  {
    std::unique_ptr<AuditLog> log = *AuditLog::Open(path.string());
    ASSERT_TRUE(
        log->Start({.designation_id = "d1", .client_id = "ocu", .outcome = "RUNNING"}).ok());
    AuditRecord done{.designation_id = "d2", .client_id = "ocu", .outcome = "RUNNING"};
    ASSERT_TRUE(log->Start(done).ok());
    done.outcome = "OK";
    ASSERT_TRUE(log->Finish(done).ok());
  }  // the process ends with d1 still running (as a kill -9 leaves it).
  std::unique_ptr<AuditLog> reopened = *AuditLog::Open(path.string());
  absl::StatusOr<std::vector<AuditRecord>> records = reopened->List(10, "");
  ASSERT_TRUE(records.ok());
  ASSERT_EQ(records->size(), 2u);
  for (const AuditRecord& r : *records) {
    if (r.designation_id == "d1") {
      EXPECT_EQ(r.outcome, "ABORTED");
      EXPECT_THAT(r.message, HasSubstr("interrupted"));
    } else {
      EXPECT_EQ(r.outcome, "OK");  // a finished designation is left as it was.
    }
  }
  reopened.reset();
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
}

}  // namespace
}  // namespace designate::orchestrator_service
