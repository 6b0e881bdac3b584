#include "server/http/session_registry.hpp"

#include <sys/random.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace hstsim::http {

std::string random_hex(std::size_t bytes) {
  std::vector<unsigned char> raw(bytes);
  std::size_t got = 0;
  // getrandom may return fewer bytes than asked (a signal during a large read) or fail with
  // EINTR (a signal before any byte): both only mean "ask again" for the rest.
  while (got < bytes) {
    const ssize_t n = getrandom(raw.data() + got, bytes - got, 0);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("the system's random generator failed: ") + std::strerror(errno));
    }
    got += static_cast<std::size_t>(n);
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(2 * bytes);
  for (unsigned char b : raw) {
    out.push_back(kHex[b >> 4]);
    out.push_back(kHex[b & 15]);
  }
  return out;
}

std::string instance_name_error(const std::string& name) {
  if (name.empty() || name.size() > 63) return "must be 1 to 63 characters";
  auto alnum = [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'); };
  for (char c : name)
    if (!alnum(c) && c != '-') return "may hold only a-z, 0-9 and '-'";
  if (!alnum(name.front()) || !alnum(name.back())) return "must begin and end with a letter or a digit";
  return "";
}

SessionRegistry::SessionRegistry(SessionOptions options, const runtime::WallClock& clock)
    : opt_(std::move(options)), clock_(clock) {
  if (const std::string why = instance_name_error(opt_.instance); !opt_.instance.empty() && !why.empty())
    throw std::invalid_argument("--instance: \"" + opt_.instance + "\" " + why);
}

SessionRegistry::~SessionRegistry() { end_all(); }

std::shared_ptr<LiveSession> SessionRegistry::create(runtime::LoadScenario initial) {
  {
    std::lock_guard lk(mu_);
    if (sessions_.size() >= opt_.max_sessions) {
      ++refused_;
      return nullptr;
    }
  }
  // The runner is made (its first snapshot, its place on the scheduler) outside the lock, so
  // that lookups do not wait on it.
  auto runner = std::make_unique<runtime::SimRunner>(std::move(initial), opt_.runner);
  std::string id = opt_.instance.empty() ? random_hex(16) : opt_.instance + "-" + random_hex(16);
  auto session = std::make_shared<LiveSession>(std::move(id), random_hex(32), std::move(runner), clock_);
  {
    std::lock_guard lk(mu_);
    if (sessions_.size() < opt_.max_sessions) {
      sessions_.emplace(session->id(), session);
      order_.push_back(session->id());
      ++created_;
      return session;
    }
    ++refused_;  // others were created meanwhile
  }
  session->end();
  return nullptr;
}

std::shared_ptr<LiveSession> SessionRegistry::find(std::string_view id) const {
  std::lock_guard lk(mu_);
  const auto it = sessions_.find(id);
  return it == sessions_.end() ? nullptr : it->second;
}

bool SessionRegistry::remove(std::string_view id) {
  std::shared_ptr<LiveSession> gone;
  {
    std::lock_guard lk(mu_);
    const auto it = sessions_.find(id);
    if (it == sessions_.end()) return false;
    gone = std::move(it->second);
    sessions_.erase(it);
    order_.erase(std::find(order_.begin(), order_.end(), gone->id()));
  }
  gone->end();  // waits for a slice of its runner in progress: outside the lock
  return true;
}

std::vector<std::shared_ptr<LiveSession>> SessionRegistry::created() const {
  std::lock_guard lk(mu_);
  std::vector<std::shared_ptr<LiveSession>> out;
  out.reserve(order_.size());
  for (const std::string& id : order_) out.push_back(sessions_.find(id)->second);
  return out;
}

std::vector<std::shared_ptr<LiveSession>> SessionRegistry::all() const {
  std::vector<std::shared_ptr<LiveSession>> out;
  if (root_) out.push_back(root_);
  for (auto& s : created()) out.push_back(std::move(s));
  return out;
}

std::size_t SessionRegistry::expire() {
  const auto now = clock_.now();
  std::vector<std::shared_ptr<LiveSession>> idle;
  {
    std::lock_guard lk(mu_);
    for (auto it = order_.begin(); it != order_.end();) {
      const auto s = sessions_.find(*it);
      LiveSession& session = *s->second;
      if (session.client_count() == 0 && now - session.last_active() >= opt_.idle_timeout) {
        idle.push_back(std::move(s->second));
        sessions_.erase(s);
        it = order_.erase(it);
        ++expired_;
      } else {
        ++it;
      }
    }
  }
  for (const auto& s : idle) s->end();
  return idle.size();
}

void SessionRegistry::end_all() {
  std::vector<std::shared_ptr<LiveSession>> all;
  {
    std::lock_guard lk(mu_);
    for (auto& [id, s] : sessions_) all.push_back(std::move(s));
    sessions_.clear();
    order_.clear();
  }
  for (const auto& s : all) s->end();
}

SessionCounts SessionRegistry::counts() const {
  std::lock_guard lk(mu_);
  return {sessions_.size(), created_, expired_, refused_};
}

}  // namespace hstsim::http
