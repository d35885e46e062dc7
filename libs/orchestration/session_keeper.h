#pragma once

// When the orchestrator's robot session is kept and when it is started again: the policy, apart
// from the calls that carry it out (the service's hooks, over gRPC).
//
// A session (the robot description, the arm loaded into kinematics, the joint history) is kept
// while
//   - the gateway's description hash is the one the session was started with (another robot or
//     a new config starts a new session, which loads the new arm), and
//   - the kinematics service still holds the session's arm (a restarted kinematics has none, or
//     another client's: the arm is loaded again by starting anew).
// A kept session whose state follower has stopped (a gateway restarted between designations) is
// followed again. Nothing is asked of the peers under the keeper's lock: designations that check
// at once do not wait on each other's calls, and two that both find the session stale start one
// new session between them (the second takes the first's).
//
// Thread safety: every method is thread-safe. The hooks are called without the keeper's lock
// held, from the calling thread, and may be called by several threads at once (but `start` by one
// at a time).

#include <functional>
#include <memory>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "libs/common/mutex.h"

namespace designate::orchestration {

template <typename Session>
class SessionKeeper {
 public:
  struct Hooks {
    /// The hash the session was started with.
    std::function<std::string(const Session&)> hash_of;
    /// The gateway's description hash now.
    std::function<absl::StatusOr<std::string>()> description_hash;
    /// Whether the kinematics service still holds the session's arm.
    std::function<absl::StatusOr<bool>(const Session&)> holds_arm;
    /// A new session, started (its arm loaded).
    std::function<absl::StatusOr<std::shared_ptr<Session>>()> start;
    /// Whether the state follower is running, and (re)starting it for a session.
    std::function<bool()> following;
    std::function<void(std::shared_ptr<Session>)> follow;
  };

  explicit SessionKeeper(Hooks hooks) : hooks_(std::move(hooks)) {}

  /// The session to designate with: the kept one, or a new one. UNAVAILABLE once shut down; the
  /// hooks' errors as they came.
  absl::StatusOr<std::shared_ptr<Session>> Get() ABSL_LOCKS_EXCLUDED(mutex_, start_mutex_) {
    absl::StatusOr<std::shared_ptr<Session>> kept = Current();
    if (!kept.ok()) return kept.status();
    std::shared_ptr<Session> stale = *std::move(kept);
    if (stale != nullptr) {
      absl::StatusOr<bool> keep = StillValid(*stale);
      if (!keep.ok()) return keep.status();
      if (*keep) {
        if (!hooks_.following()) hooks_.follow(stale);
        return stale;
      }
    }
    return StartInsteadOf(stale);
  }

  /// Forgets the session (a peer went away): the next Get starts a new one.
  void Drop() ABSL_LOCKS_EXCLUDED(mutex_) {
    MutexLock lock(&mutex_);
    session_.reset();
  }

  /// No session from here on; Get answers UNAVAILABLE.
  void Shutdown() ABSL_LOCKS_EXCLUDED(mutex_, start_mutex_) {
    MutexLock starting(&start_mutex_);  // waits for a start under way.
    MutexLock lock(&mutex_);
    shut_down_ = true;
    session_.reset();
  }

 private:
  absl::StatusOr<std::shared_ptr<Session>> Current() ABSL_LOCKS_EXCLUDED(mutex_) {
    MutexLock lock(&mutex_);
    if (shut_down_) return absl::UnavailableError("the orchestrator is shutting down");
    return session_;
  }

  absl::StatusOr<bool> StillValid(const Session& session) {
    absl::StatusOr<std::string> hash = hooks_.description_hash();
    if (!hash.ok()) return hash.status();
    if (*hash != hooks_.hash_of(session)) return false;
    return hooks_.holds_arm(session);
  }

  // One start at a time; a start that another caller finished while this one waited is taken.
  absl::StatusOr<std::shared_ptr<Session>> StartInsteadOf(const std::shared_ptr<Session>& stale)
      ABSL_LOCKS_EXCLUDED(mutex_, start_mutex_) {
    MutexLock starting(&start_mutex_);
    {
      MutexLock lock(&mutex_);
      if (shut_down_) return absl::UnavailableError("the orchestrator is shutting down");
      if (session_ != nullptr && session_ != stale) return session_;
    }
    absl::StatusOr<std::shared_ptr<Session>> fresh = hooks_.start();
    if (!fresh.ok()) return fresh.status();
    {
      MutexLock lock(&mutex_);
      session_ = *fresh;
    }
    hooks_.follow(*fresh);
    return fresh;
  }

  const Hooks hooks_;
  Mutex start_mutex_ ABSL_ACQUIRED_BEFORE(mutex_);
  Mutex mutex_;
  std::shared_ptr<Session> session_ ABSL_GUARDED_BY(mutex_);
  bool shut_down_ ABSL_GUARDED_BY(mutex_) = false;
};

}  // namespace designate::orchestration
