#pragma once

// Waiting on a condition with a deadline, for tests whose other thread (a driver's reader, a
// server, a motion) gets somewhere in its own time: poll the condition, never sleep a guessed
// interval and assume where the other thread is.

#include <chrono>
#include <thread>

namespace designate::testing {

/// Polls `done()` every `poll` until it is true or `timeout` has passed; its last answer.
template <typename Done>
bool WaitFor(const Done& done, std::chrono::milliseconds timeout = std::chrono::seconds(30),
             std::chrono::milliseconds poll = std::chrono::milliseconds(2)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return done();
    std::this_thread::sleep_for(poll);
  }
  return true;
}

}  // namespace designate::testing
