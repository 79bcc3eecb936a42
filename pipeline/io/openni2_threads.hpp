#pragma once
/// @file The threads pptrack waits for OpenNI2 frames on (waitForAnyStream, readFrame): threads
/// that live until the process exits.
///
/// OpenNI2 keeps an event for each thread that ever waited for a frame, keyed by its pthread_t
/// (Context::getThreadEvent). Debian's libOpenNI2 (2.2.0.33+dfsg), when a thread waits for the
/// first time, looks at every thread it keeps with pthread_kill(thread, 0) to drop the dead ones.
/// On a thread that has exited and whose stack glibc has since unmapped, that reads unmapped
/// memory: SIGSEGV inside oniWaitForAnyStream (1 run in 8 of the virtual camera's DeviceFaults
/// tests on a loaded machine, each source then reading on a thread of its own). Threads that
/// never exit are never dead: every OpenNI2 frame pptrack reads is read on one of these. Two are
/// started, and known to OpenNI2, when the first is asked for; more are added only while more
/// readers run at once.
#include <functional>
#include <memory>

namespace pptrack::openni2 {

/// A piece of work started on an OpenNI2 thread.
class Task {
 public:
  struct State;
  Task() = default;
  explicit Task(std::shared_ptr<State> state) : state_(std::move(state)) {}
  /// Waits until the work has returned (at once for a task never started).
  void Join();

 private:
  std::shared_ptr<State> state_;
};

/// @brief Starts `work` on an idle OpenNI2 thread (a new one when none is idle) and returns.
Task Start(std::function<void()> work);

/// @brief Runs `work` on an OpenNI2 thread and waits for it.
void Run(std::function<void()> work);

}  // namespace pptrack::openni2
