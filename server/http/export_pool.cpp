#include "server/http/export_pool.hpp"

namespace hstsim::http {

ExportPool::ExportPool(std::size_t workers, std::size_t queue_capacity) : capacity_(queue_capacity) {
  threads_.reserve(workers);
  for (std::size_t i = 0; i < workers; ++i) threads_.emplace_back([this] { work(); });
}

ExportPool::~ExportPool() {
  {
    std::lock_guard lk(mu_);
    stop_ = true;
    queue_.clear();
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
}

bool ExportPool::submit(Job job) {
  {
    std::lock_guard lk(mu_);
    if (stop_ || queue_.size() + running_ >= threads_.size() + capacity_) return false;
    queue_.push_back(std::move(job));
  }
  wake_.notify_one();
  return true;
}

void ExportPool::work() {
  for (;;) {
    Job job;
    {
      std::unique_lock lk(mu_);
      wake_.wait(lk, [&] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      ++running_;
    }
    job(stop_);
    std::lock_guard lk(mu_);
    --running_;
  }
}

}  // namespace hstsim::http
