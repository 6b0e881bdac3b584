#include "server/http/server_state.hpp"

#include <algorithm>

namespace hstsim::http {

void ServerState::join(const std::shared_ptr<WebSocketSession>& s) {
  std::lock_guard lk(mu_);
  sessions_.emplace_back(s.get(), s);
}

void ServerState::leave(WebSocketSession* s) {
  std::lock_guard lk(mu_);
  sessions_.erase(std::remove_if(sessions_.begin(), sessions_.end(), [s](const auto& p) { return p.first == s; }), sessions_.end());
}

std::vector<std::weak_ptr<WebSocketSession>> ServerState::sessions() const {
  std::lock_guard lk(mu_);
  std::vector<std::weak_ptr<WebSocketSession>> out;
  out.reserve(sessions_.size());
  for (const auto& p : sessions_) out.push_back(p.second);
  return out;
}

std::size_t ServerState::session_count() const {
  std::lock_guard lk(mu_);
  return sessions_.size();
}

}  // namespace hstsim::http
