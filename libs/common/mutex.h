#pragma once

// The project's mutexes: std::mutex and std::shared_mutex under the lock annotations of clang's
// thread-safety analysis (absl/base/thread_annotations.h; tests/layout/thread_safety_test.sh),
// with Mutex's shape (Lock, Unlock, TryLock, Await, scoped MutexLock).
//
// Why not Mutex itself: Debian's Abseil is not built for ThreadSanitizer, so TSan cannot
// see an Mutex being taken and reports every access it guards as a race. These wrap the
// C++ library's mutexes, which TSan understands (tests/tsan.sh).
//
// Await: a thread holding the mutex waits until a condition over the guarded state holds; the
// condition is checked again whenever another thread unlocks (no condition variable to notify
// by hand, as with Mutex). Annotate the condition's lambda with
// ABSL_EXCLUSIVE_LOCKS_REQUIRED(the mutex) so the analysis checks its body too.

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <shared_mutex>

#include "absl/base/thread_annotations.h"

namespace designate {

class ABSL_LOCKABLE Mutex {
 public:
  Mutex() = default;
  Mutex(const Mutex&) = delete;
  Mutex& operator=(const Mutex&) = delete;

  void Lock() ABSL_EXCLUSIVE_LOCK_FUNCTION() { mutex_.lock(); }
  void Unlock() ABSL_UNLOCK_FUNCTION() {
    mutex_.unlock();
    changed_.notify_all();  // waiters in Await look again (cheap when there are none).
  }
  bool TryLock() ABSL_EXCLUSIVE_TRYLOCK_FUNCTION(true) { return mutex_.try_lock(); }

  /// With the mutex held: waits, unlocked meanwhile, until `ready()` is true.
  template <typename Ready>
  void Await(const Ready& ready) ABSL_NO_THREAD_SAFETY_ANALYSIS {
    std::unique_lock<std::mutex> held(mutex_, std::adopt_lock);
    changed_.wait(held, ready);
    held.release();  // still locked: the caller's.
  }
  /// As Await, for at most `timeout`; returns ready() (false: timed out).
  template <typename Ready, typename Rep, typename Period>
  bool AwaitWithTimeout(const Ready& ready,
                        std::chrono::duration<Rep, Period> timeout) ABSL_NO_THREAD_SAFETY_ANALYSIS {
    std::unique_lock<std::mutex> held(mutex_, std::adopt_lock);
    const bool done = changed_.wait_for(held, timeout, ready);
    held.release();
    return done;
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
};

/// Holds a Mutex for its scope.
class ABSL_SCOPED_LOCKABLE MutexLock {
 public:
  explicit MutexLock(Mutex* mutex) ABSL_EXCLUSIVE_LOCK_FUNCTION(mutex) : mutex_(mutex) {
    mutex_->Lock();
  }
  ~MutexLock() ABSL_UNLOCK_FUNCTION() { mutex_->Unlock(); }
  MutexLock(const MutexLock&) = delete;
  MutexLock& operator=(const MutexLock&) = delete;

 private:
  Mutex* const mutex_;
};

/// Many readers or one writer.
class ABSL_LOCKABLE SharedMutex {
 public:
  void Lock() ABSL_EXCLUSIVE_LOCK_FUNCTION() { mutex_.lock(); }
  void Unlock() ABSL_UNLOCK_FUNCTION() { mutex_.unlock(); }
  void ReaderLock() ABSL_SHARED_LOCK_FUNCTION() { mutex_.lock_shared(); }
  void ReaderUnlock() ABSL_UNLOCK_FUNCTION() { mutex_.unlock_shared(); }

 private:
  std::shared_mutex mutex_;
};

class ABSL_SCOPED_LOCKABLE ReaderMutexLock {
 public:
  explicit ReaderMutexLock(SharedMutex* mutex) ABSL_SHARED_LOCK_FUNCTION(mutex) : mutex_(mutex) {
    mutex_->ReaderLock();
  }
  ~ReaderMutexLock() ABSL_UNLOCK_FUNCTION() { mutex_->ReaderUnlock(); }
  ReaderMutexLock(const ReaderMutexLock&) = delete;
  ReaderMutexLock& operator=(const ReaderMutexLock&) = delete;

 private:
  SharedMutex* const mutex_;
};

class ABSL_SCOPED_LOCKABLE WriterMutexLock {
 public:
  explicit WriterMutexLock(SharedMutex* mutex) ABSL_EXCLUSIVE_LOCK_FUNCTION(mutex) : mutex_(mutex) {
    mutex_->Lock();
  }
  ~WriterMutexLock() ABSL_UNLOCK_FUNCTION() { mutex_->Unlock(); }
  WriterMutexLock(const WriterMutexLock&) = delete;
  WriterMutexLock& operator=(const WriterMutexLock&) = delete;

 private:
  SharedMutex* const mutex_;
};

}  // namespace designate
