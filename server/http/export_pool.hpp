#pragma once
// The threads that replay sessions for exact exports (GET /api/trace?format=csv|mat), apart from
// the simulation thread and the I/O threads: a replay runs at thousands of times real time but may
// still take seconds, and it must neither stall the live run nor an I/O thread. Bounded: a few
// workers and a short queue; beyond that a request is refused (503) rather than piled up.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace hstsim::http {

class ExportPool {
 public:
  /// A job gets the pool's stop flag: true once the pool is being destroyed (give up early).
  using Job = std::function<void(const std::atomic<bool>& stop)>;

  ExportPool(std::size_t workers, std::size_t queue_capacity);
  ~ExportPool();  // stops and joins; queued jobs are dropped, running ones see the stop flag
  ExportPool(const ExportPool&) = delete;
  ExportPool& operator=(const ExportPool&) = delete;

  /// Queues a job; false (and the job is dropped) when workers + queue_capacity jobs are already
  /// running or waiting.
  bool submit(Job job);
  std::size_t workers() const { return threads_.size(); }
  std::size_t capacity() const { return capacity_; }

 private:
  void work();

  const std::size_t capacity_;  // jobs waiting, beyond the running ones
  std::mutex mu_;
  std::condition_variable wake_;
  std::deque<Job> queue_;
  std::size_t running_ = 0;  // jobs taken by a worker and not yet done
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;  // last: start after the rest
};

}  // namespace hstsim::http
