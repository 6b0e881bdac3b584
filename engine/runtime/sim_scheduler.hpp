#pragma once
// SimScheduler: a pool of worker threads that steps many live sessions, so that a hundred paced
// sessions need not a hundred threads. Each session (a SimRunner) is a Task: a worker runs one
// slice of it (its queued commands, the steps that are due or a bounded burst, its publication)
// and the slice says when the task is next due: at a wall time (paced), as soon as a worker is
// free (max speed), or not until it is woken (paused). Tasks whose wall time has come go before
// max-speed slices, earliest first, so a session at max speed gets only what the paced ones
// leave and cannot make them fall behind; max-speed tasks share that rest in turn.
//
// Time is the given WallClock's, so that tests schedule on a synthetic clock; every task on a
// scheduler paces against that same clock. No Beast, no JSON.
//
// Threads: everything public is callable from any thread but a worker's own slice (remove() of
// the task it runs would wait for itself). A task's slices never overlap, and each one
// happens-after the previous one, whichever workers ran them: the task's state needs no lock of
// its own between slices.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "engine/runtime/wall_clock.hpp"

namespace hstsim::runtime {

class SimScheduler {
 public:
  /// When a task wants its next slice.
  struct Next {
    enum class Kind { woken, at, max };
    Kind kind = Kind::woken;
    WallClock::time_point at{};  // for Kind::at

    /// Not until wake() (paused, ended).
    static Next when_woken() { return {}; }
    /// Once the clock reaches `t`.
    static Next at_time(WallClock::time_point t) { return {Kind::at, t}; }
    /// Whenever a worker has nothing due: what the due tasks leave.
    static Next max_speed() { return {Kind::max, {}}; }
  };

  class Task {
   public:
    virtual ~Task() = default;
    /// One slice; must return promptly (a bounded burst of work) and say when the next is due.
    /// `yield_by`: when the earliest other queued task falls due (time_point::max() when none).
    /// Work that could go on (a max-speed burst) ends by then, so that a task falling due waits
    /// for no whole burst, even when the clock moved between the choice of this slice and its
    /// first reading of the clock.
    virtual Next run_slice(WallClock::time_point yield_by) = 0;

   private:
    friend class SimScheduler;
    // Guarded by the scheduler's mutex.
    enum class State { off, waiting, queued_at, queued_max, running } state_ = State::off;
    bool woken_while_running_ = false;
    bool remove_requested_ = false;
  };

  /// `threads` workers (0: std::thread::hardware_concurrency(), at least 1), named hstsim-sim.
  explicit SimScheduler(unsigned threads = 0, const WallClock& clock = WallClock::steady());
  /// Joins the workers; remove every task first.
  ~SimScheduler();
  SimScheduler(const SimScheduler&) = delete;
  SimScheduler& operator=(const SimScheduler&) = delete;

  unsigned threads() const { return static_cast<unsigned>(workers_.size()); }
  const WallClock& clock() const { return clock_; }

  /// Adds `task`, due now (its first slice runs once a worker is free, after the tasks due before
  /// it). It must stay alive until remove() has returned.
  void add(Task& task);
  /// Makes `task` due now (behind tasks due earlier), ahead of max-speed slices (a command came);
  /// if a slice of it is running, another is due when it ends. A removed task stays removed.
  void wake(Task& task);
  /// Takes `task` off: waits for a slice of it in progress, and no worker touches it afterwards.
  /// Idempotent. Not from the task's own slice.
  void remove(Task& task);

 private:
  struct Due {
    WallClock::time_point at;
    std::uint64_t order;  // ties in arrival order
    Task* task;
    // The heap's top is the earliest.
    bool operator<(const Due& o) const { return at != o.at ? at > o.at : order > o.order; }
  };

  /// How long a worker sleeps at most before it looks again.
  static constexpr std::chrono::seconds kRecheck{1};

  void work();
  /// The next task to run and when the next queued one falls due (its `yield_by`), or null when
  /// none is to run (the lock held); `deadline` is then when to look again.
  Task* pick(WallClock::time_point now, WallClock::time_point& deadline, WallClock::time_point& yield_by);
  void push_due(Task& task, WallClock::time_point at);
  void unqueue(Task& task);
  /// Queues `task` as its slice said, waking a sleeping worker when it has something to take.
  void schedule(Task& task, const Next& next, WallClock::time_point now);
  void place(Task& task, const Next& next);

  const WallClock& clock_;
  std::mutex mu_;
  std::condition_variable work_;     // a task became due, or stop
  std::condition_variable settled_;  // a slice ended (remove() waits on it)
  std::vector<Due> due_;             // a heap, one entry per task queued_at: by wall time (woken: now)
  std::deque<Task*> max_;            // max-speed tasks, in turn
  std::uint64_t order_ = 0;
  int sleeping_ = 0;  // workers waiting in work()
  // What the one sleeper that waits for a due task waits for (max: no sleeper does).
  WallClock::time_point timed_ = WallClock::time_point::max();
  bool stop_ = false;
  std::vector<std::thread> workers_;  // last: they start once everything above is constructed
};

}  // namespace hstsim::runtime
