#include "server/study/sample_scheduler.hpp"

#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "engine/runtime/thread_name.hpp"
#include "server/study/sample_runner.hpp"

namespace hstsim::study {

namespace {

class Scheduler {
 public:
  Scheduler(const ScheduleRequest& r, const RowSink& sink)
      : r_(r), sink_(sink), size_(r.shard.size(r.campaign->total())), t0_(std::chrono::steady_clock::now()) {
    window_ = r.window ? r.window : 64 * static_cast<std::size_t>(std::max(1, r.jobs));
    progress_.total = size_;
    progress_.failed = r.done_failed;
    if (r.done)
      for (bool d : *r.done) progress_.done += d ? 1 : 0;
  }

  ScheduleOutcome run() {
    std::vector<std::thread> workers;
    const int jobs = std::max(1, r_.jobs);
    for (int j = 0; j < jobs; ++j) workers.emplace_back([this] {
      runtime::name_this_thread("hstsim-worker");
      work();
    });
    for (std::thread& t : workers) t.join();
    // Whatever finished after a gap left by an abandoned sample, still in order.
    for (auto& [k, rows] : pending_) write(k, rows);
    pending_.clear();
    ScheduleOutcome out;
    out.progress = progress_;
    out.progress.elapsed_s = elapsed();
    out.interrupted = progress_.done < size_ || !error_.empty();
    out.error = error_;
    return out;
  }

 private:
  bool halted() const { return halt_.load(std::memory_order_relaxed) || (r_.stop && r_.stop->load(std::memory_order_relaxed)); }
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(); }
  bool is_done(std::uint64_t k) const { return r_.done && !r_.done->empty() && (*r_.done)[k]; }

  void work() {
    const auto interrupted = [this] { return halted(); };
    for (;;) {
      std::uint64_t k;
      {
        std::unique_lock lock(m_);
        // Timed: a signal sets `stop` without notifying anyone.
        while (!(halted() || next_claim_ >= size_ || next_claim_ < next_write_ + window_))
          cv_.wait_for(lock, std::chrono::milliseconds(100));
        if (halted() || next_claim_ >= size_) {
          cv_.notify_all();
          return;
        }
        k = next_claim_++;
      }
      std::string rows;
      int failed = 0;
      const bool skip = is_done(k);
      if (!skip) {
        try {
          SampleResult res = run_sample(*r_.campaign, r_.shard.sample(k), interrupted);
          rows = std::move(res.rows);
          failed = res.failed;
        } catch (const SampleInterrupted&) {
          std::lock_guard lock(m_);
          cv_.notify_all();
          return;
        }
      }
      std::lock_guard lock(m_);
      if (!skip) {
        ++progress_.done;
        ++progress_.ran;
        progress_.failed += failed ? 1 : 0;
      }
      pending_.emplace(k, std::move(rows));
      while (!pending_.empty() && pending_.begin()->first == next_write_) {
        write(next_write_, pending_.begin()->second);
        pending_.erase(pending_.begin());
        ++next_write_;
      }
      if (!skip && r_.on_progress) {
        progress_.elapsed_s = elapsed();
        r_.on_progress(progress_);
      }
      cv_.notify_all();
    }
  }

  /// With the lock held.
  void write(std::uint64_t k, const std::string& rows) {
    if (rows.empty() || !error_.empty()) return;
    try {
      sink_(r_.shard.sample(k), rows);
    } catch (const std::exception& e) {
      error_ = e.what();
      halt_.store(true);
    }
  }

  const ScheduleRequest& r_;
  const RowSink& sink_;
  const std::uint64_t size_;
  const std::chrono::steady_clock::time_point t0_;
  std::size_t window_;
  std::mutex m_;
  std::condition_variable cv_;
  std::uint64_t next_claim_ = 0, next_write_ = 0;
  std::map<std::uint64_t, std::string> pending_;
  Progress progress_;
  std::atomic<bool> halt_{false};
  std::string error_;
};

}  // namespace

ScheduleOutcome run_samples(const ScheduleRequest& request, const RowSink& sink) {
  if (!request.campaign) throw std::invalid_argument("run_samples: no campaign");
  return Scheduler(request, sink).run();
}

}  // namespace hstsim::study
