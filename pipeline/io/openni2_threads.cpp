#include "pipeline/io/openni2_threads.hpp"

#include <OpenNI.h>

#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

namespace pptrack::openni2 {

struct Task::State {
  std::function<void()> work;
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
};

void Task::Join() {
  if (!state_) return;
  std::unique_lock<std::mutex> lock(state_->mutex);
  state_->cv.wait(lock, [&] { return state_->done; });
}

namespace {

class Pool {
 public:
  Pool() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (int i = 0; i < 2; ++i) Add();
    known_.wait(lock, [&] { return idle_ == 2; });
  }
  std::shared_ptr<Task::State> Submit(std::function<void()> work) {
    auto task = std::make_shared<Task::State>();
    task->work = std::move(work);
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(task);
    if (queue_.size() > std::size_t(idle_)) Add();
    wake_.notify_one();
    return task;
  }

 private:
  void Add() {  // mutex_ held
    threads_.emplace_back([this] { Loop(); });
  }
  void Loop() {
    // Known to OpenNI2 from the start (a wait on no stream, returning at once): a thread that
    // waits later for the first time is what makes it look at the threads it keeps.
    int ready = -1;
    openni::OpenNI::waitForAnyStream(nullptr, 0, &ready, 0);
    for (;;) {
      std::shared_ptr<Task::State> task;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ++idle_;
        known_.notify_all();
        wake_.wait(lock, [&] { return !queue_.empty(); });
        --idle_;
        task = std::move(queue_.front());
        queue_.pop_front();
      }
      task->work();
      task->work = nullptr;
      {
        std::lock_guard<std::mutex> lock(task->mutex);
        task->done = true;
      }
      task->cv.notify_all();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_, known_;
  std::deque<std::shared_ptr<Task::State>> queue_;
  int idle_ = 0;
  std::vector<std::thread> threads_;
};

// Never destroyed: its threads wait for work until the process exits.
Pool& ThePool() {
  static Pool* pool = new Pool;
  return *pool;
}

}  // namespace

Task Start(std::function<void()> work) { return Task(ThePool().Submit(std::move(work))); }

void Run(std::function<void()> work) { Start(std::move(work)).Join(); }

}  // namespace pptrack::openni2
