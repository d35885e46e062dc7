#include "libs/orchestration/arm_lease.h"

#include "absl/strings/str_cat.h"

namespace designate::orchestration {

absl::StatusOr<ArmLeases::Lease> ArmLeases::Take(const std::string& client) {
  if (client.empty()) return absl::InvalidArgumentError("an arm lease needs a client name");
  MutexLock lock(&mutex_);
  if (!holder_.empty()) {
    return absl::FailedPreconditionError(
        absl::StrCat("the arm is held by client '", holder_,
                     "' until its designation ends; plan-only requests still run"));
  }
  holder_ = client;
  if (on_change_) on_change_(holder_);
  return Lease(this, client);
}

std::string ArmLeases::holder() const {
  MutexLock lock(&mutex_);
  return holder_;
}

void ArmLeases::Release(const std::string& client) {
  MutexLock lock(&mutex_);
  if (holder_ != client) return;
  holder_.clear();
  if (on_change_) on_change_(holder_);
}

}  // namespace designate::orchestration
