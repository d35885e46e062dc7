#pragma once

// Who may move the arm: one client at a time holds its lease for the length of an executing
// designation; plan-only designations need none. A lease is an RAII handle: it is released when
// it goes out of scope, whatever path the designation took (an error, a cancellation, a throw).
//
// Thread safety: ArmLeases is thread-safe; a Lease belongs to one thread at a time. The ArmLeases
// must outlive every Lease it gave out.

#include <functional>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "libs/common/mutex.h"

namespace designate::orchestration {

class ArmLeases {
 public:
  /// `on_change` is called with the new holder ("" when released), under the leases' lock: it
  /// must not call back into ArmLeases.
  explicit ArmLeases(std::function<void(const std::string& holder)> on_change = {})
      : on_change_(std::move(on_change)) {}
  ArmLeases(const ArmLeases&) = delete;
  ArmLeases& operator=(const ArmLeases&) = delete;

  class Lease {
   public:
    Lease(Lease&& other) noexcept : owner_(other.owner_), client_(std::move(other.client_)) {
      other.owner_ = nullptr;
    }
    Lease& operator=(Lease&&) = delete;
    Lease(const Lease&) = delete;
    ~Lease() {
      if (owner_ != nullptr) owner_->Release(client_);
    }
    const std::string& client() const { return client_; }

   private:
    friend class ArmLeases;
    Lease(ArmLeases* owner, std::string client) : owner_(owner), client_(std::move(client)) {}
    ArmLeases* owner_;
    std::string client_;
  };

  /// The lease for `client` (not empty); FAILED_PRECONDITION naming the holder while another
  /// client (or this one, in another designation) holds it.
  absl::StatusOr<Lease> Take(const std::string& client) ABSL_LOCKS_EXCLUDED(mutex_);
  /// The client holding the lease, "" when none does.
  std::string holder() const ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  void Release(const std::string& client) ABSL_LOCKS_EXCLUDED(mutex_);

  const std::function<void(const std::string&)> on_change_;
  mutable Mutex mutex_;
  std::string holder_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace designate::orchestration
