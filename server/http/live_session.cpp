#include "server/http/live_session.hpp"

#include <algorithm>

namespace hstsim::http {

LiveSession::LiveSession(runtime::SimRunner& runner, std::string foxglove_id, const runtime::WallClock& clock)
    : foxglove_id_(std::move(foxglove_id)),
      runner_(runner),
      clock_(clock),
      broadcaster_(runner),
      last_active_(clock.now().time_since_epoch().count()) {
  serialize_where_published();
}

LiveSession::LiveSession(std::string id, std::string token, std::unique_ptr<runtime::SimRunner> runner,
                         const runtime::WallClock& clock)
    : id_(std::move(id)),
      token_(std::move(token)),
      foxglove_id_(id_),
      owned_(std::move(runner)),
      runner_(*owned_),
      clock_(clock),
      broadcaster_(runner_),
      last_active_(clock.now().time_since_epoch().count()) {
  serialize_where_published();
}

// Before state_ goes: on_publish waits for a call in progress. The root's runner outlives us.
LiveSession::~LiveSession() { runner_.on_publish(nullptr); }

void LiveSession::serialize_where_published() {
  runner_.on_publish([this](const std::shared_ptr<const runtime::Snapshot>& snap) { state_.published(snap); });
}

void LiveSession::join(const std::shared_ptr<StreamClient>& c) {
  std::lock_guard lk(mu_);
  clients_.emplace_back(c.get(), c);
}

void LiveSession::leave(const StreamClient* c) {
  {
    std::lock_guard lk(mu_);
    clients_.erase(std::remove_if(clients_.begin(), clients_.end(), [c](const auto& p) { return p.first == c; }), clients_.end());
  }
  touch();  // idle from when its last client left
}

std::vector<std::weak_ptr<StreamClient>> LiveSession::clients() const {
  std::lock_guard lk(mu_);
  std::vector<std::weak_ptr<StreamClient>> out;
  out.reserve(clients_.size());
  for (const auto& p : clients_) out.push_back(p.second);
  return out;
}

std::size_t LiveSession::client_count() const {
  std::lock_guard lk(mu_);
  return clients_.size();
}

void LiveSession::end() {
  if (owned_) owned_->stop();
  for (const auto& w : clients())
    if (auto c = w.lock()) c->close();
}

}  // namespace hstsim::http
