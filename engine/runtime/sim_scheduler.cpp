#include "engine/runtime/sim_scheduler.hpp"

#include <algorithm>
#include <chrono>

#include "engine/runtime/thread_name.hpp"

namespace hstsim::runtime {

SimScheduler::SimScheduler(unsigned threads, const WallClock& clock) : clock_(clock) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  workers_.reserve(threads);
  for (unsigned i = 0; i < threads; ++i)
    workers_.emplace_back([this] {
      name_this_thread("hstsim-sim");
      work();
    });
}

SimScheduler::~SimScheduler() {
  {
    std::lock_guard lk(mu_);
    stop_ = true;
  }
  work_.notify_all();
  for (std::thread& w : workers_) w.join();
}

void SimScheduler::push_due(Task& task, WallClock::time_point at) {
  task.state_ = Task::State::queued_at;
  due_.push_back({at, ++order_, &task});
  std::push_heap(due_.begin(), due_.end());
}

void SimScheduler::unqueue(Task& task) {
  if (task.state_ == Task::State::queued_at) {
    // Erased, not left stale: a removed task may be destroyed before its entry came up.
    due_.erase(std::find_if(due_.begin(), due_.end(), [&](const Due& d) { return d.task == &task; }));
    std::make_heap(due_.begin(), due_.end());
  } else if (task.state_ == Task::State::queued_max) {
    max_.erase(std::find(max_.begin(), max_.end(), &task));
  }
  task.state_ = Task::State::waiting;
}

void SimScheduler::add(Task& task) {
  {
    std::lock_guard lk(mu_);
    if (task.state_ != Task::State::off) return;
    task.remove_requested_ = false;
    task.woken_while_running_ = false;
    push_due(task, clock_.now());
  }
  work_.notify_one();
}

void SimScheduler::wake(Task& task) {
  {
    std::lock_guard lk(mu_);
    switch (task.state_) {
      case Task::State::off:
        return;
      case Task::State::running:
        task.woken_while_running_ = true;
        return;
      case Task::State::queued_at:
      case Task::State::waiting:
      case Task::State::queued_max:
        unqueue(task);
        // Due now, not before every other due task: a task woken over and over (each command
        // sent on the previous one's answer) would else keep a paced task whose time has come
        // from ever running.
        push_due(task, clock_.now());
        break;
    }
  }
  work_.notify_one();
}

void SimScheduler::remove(Task& task) {
  std::unique_lock lk(mu_);
  if (task.state_ == Task::State::running) {
    task.remove_requested_ = true;
    settled_.wait(lk, [&] { return task.state_ == Task::State::off; });
    return;
  }
  if (task.state_ == Task::State::off) return;
  unqueue(task);
  task.state_ = Task::State::off;
}

void SimScheduler::schedule(Task& task, const Next& next, WallClock::time_point now) {
  place(task, next);
  // The worker that ran the slice takes the next task itself. A sleeping one must look again when
  // there is more than one to take, or when the task just placed is due before it would wake
  // (else a paced task could wait for the other worker's max-speed slice).
  // A new earliest task this worker sees to itself when it comes back with nothing else to run
  // (it then waits for that task) or with a max-speed slice (which yields by then); a sleeper is
  // woken for it only when no sleeper waits for it already and this worker will be busy.
  if (sleeping_ == 0) return;
  const bool front_due = !due_.empty() && due_.front().at <= now;
  const bool new_earliest = !due_.empty() && due_.front().task == &task && !front_due;
  const bool unwatched = new_earliest && due_.front().at < timed_ && !max_.empty();
  if (max_.size() + (front_due ? 1 : 0) > 1 || unwatched) work_.notify_one();
}

void SimScheduler::place(Task& task, const Next& next) {
  if (task.woken_while_running_) {
    task.woken_while_running_ = false;
    push_due(task, clock_.now());
    return;
  }
  switch (next.kind) {
    case Next::Kind::woken:
      task.state_ = Task::State::waiting;
      break;
    case Next::Kind::at:
      push_due(task, next.at);
      break;
    case Next::Kind::max:
      task.state_ = Task::State::queued_max;
      max_.push_back(&task);
      break;
  }
}

SimScheduler::Task* SimScheduler::pick(WallClock::time_point now, WallClock::time_point& deadline,
                                       WallClock::time_point& yield_by) {
  Task* t = nullptr;
  if (!due_.empty() && due_.front().at <= now) {
    t = due_.front().task;
    std::pop_heap(due_.begin(), due_.end());
    due_.pop_back();
  } else if (!max_.empty()) {
    t = max_.front();
    max_.pop_front();
  }
  if (t) {
    yield_by = due_.empty() ? WallClock::time_point::max() : due_.front().at;
    // Another task queued for later needs a sleeper waiting for it, as this worker is busy now.
    if (!due_.empty() && due_.front().at < timed_ && sleeping_ > 0) work_.notify_one();
    return t;
  }
  // Nothing due: sleep until the earliest task is, or a while (a wake() notifies anyway; a
  // synthetic clock's wait returns early and the worker looks again).
  deadline = now + kRecheck;
  if (!due_.empty()) deadline = std::min(deadline, due_.front().at);
  return nullptr;
}

void SimScheduler::work() {
  std::unique_lock lk(mu_);
  while (!stop_) {
    WallClock::time_point deadline{}, yield_by{};
    const WallClock::time_point now = clock_.now();
    Task* task = pick(now, deadline, yield_by);
    if (!task) {
      // One sleeper waits for the earliest due task; the others wait for a notification (or the
      // periodic look). Were all of them to wake at that time for the one slice, each paced step
      // would cost every worker a context switch, taken from the I/O threads on a small machine.
      const bool timed = deadline < timed_;
      if (timed) timed_ = deadline;
      else deadline = now + kRecheck;
      ++sleeping_;
      clock_.wait_until(lk, work_, deadline);
      --sleeping_;
      if (timed && timed_ == deadline) timed_ = WallClock::time_point::max();
      continue;
    }
    task->state_ = Task::State::running;
    lk.unlock();
    const Next next = task->run_slice(yield_by);
    lk.lock();
    if (task->remove_requested_) {
      task->remove_requested_ = false;
      task->woken_while_running_ = false;
      task->state_ = Task::State::off;
      settled_.notify_all();
      continue;
    }
    schedule(*task, next, clock_.now());
  }
}

}  // namespace hstsim::runtime
