#include "engine/runtime/event_log.hpp"

namespace hstsim::runtime {

void EventLog::add(std::vector<RunnerEvent>& events) {
  if (events.empty()) return;
  std::lock_guard lk(mu_);
  for (RunnerEvent& e : events) {
    e.seq = ++seq_;
    events_.push_back(std::move(e));
  }
  while (events_.size() > capacity_) events_.pop_front();
  events.clear();
}

void EventLog::add(RunnerEvent event) {
  std::vector<RunnerEvent> one;
  one.push_back(std::move(event));
  add(one);
}

std::vector<RunnerEvent> EventLog::since(std::uint64_t seq) const {
  std::lock_guard lk(mu_);
  std::vector<RunnerEvent> out;
  for (const RunnerEvent& e : events_)
    if (e.seq > seq) out.push_back(e);
  return out;
}

std::uint64_t EventLog::last_seq() const {
  std::lock_guard lk(mu_);
  return seq_;
}

}  // namespace hstsim::runtime
