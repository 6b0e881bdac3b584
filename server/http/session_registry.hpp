#pragma once
// SessionRegistry: the sessions a server holds. The root session (unless the server has none)
// and those clients created (POST /api/sessions), each with an id of 128 random bits (behind the
// instance's name, when the process has one) and a token of 256, both URL-safe hex; at most `max_sessions` created ones (a create beyond is refused);
// one that has had no client connected and no request for `idle_timeout` is ended by expire().
// Time is the given WallClock's, so that tests expire sessions on a synthetic clock.
// Thread-safe.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "engine/runtime/sim_runner.hpp"
#include "engine/runtime/wall_clock.hpp"
#include "server/http/live_session.hpp"

namespace hstsim::http {

struct SessionOptions {
  std::size_t max_sessions = 64;                   // created sessions at once (the root aside)
  std::chrono::seconds idle_timeout{30 * 60};      // no client and no request for this long: ended
  runtime::RunnerOptions runner;                   // each created session's runner
  runtime::LoadScenario initial;                   // what a session created without a body loads
  /// This process's name among several behind one proxy (--instance): every id it makes starts
  /// with "NAME-", so that the proxy sends a session's traffic to the process that holds it.
  /// Empty: ids are the random part alone. Check it with instance_name_error() first.
  std::string instance;
};

/// Why `name` cannot be an instance name (1..63 of a-z, 0-9 and '-', a letter or digit at each
/// end: a DNS label, as a Kubernetes pod's name is), or "" when it can.
std::string instance_name_error(const std::string& name);

/// The figures Prometheus reads (hstsim_sessions_*).
struct SessionCounts {
  std::size_t open = 0;  // created sessions open now
  std::uint64_t created = 0, expired = 0, refused = 0;
};

class SessionRegistry {
 public:
  SessionRegistry(SessionOptions options, const runtime::WallClock& clock);
  ~SessionRegistry();

  /// The root session (null: none, --no-root-session). Set once, before serving.
  void set_root(std::shared_ptr<LiveSession> root) { root_ = std::move(root); }
  const std::shared_ptr<LiveSession>& root() const { return root_; }

  /// A new session with `initial` loaded, paused; null when max_sessions are open (counted as
  /// refused). `initial` must be valid (validate it first).
  std::shared_ptr<LiveSession> create(runtime::LoadScenario initial);
  /// The created session `id`; null when there is none (an id is never the root's "").
  std::shared_ptr<LiveSession> find(std::string_view id) const;
  /// Ends and forgets session `id`; false when there is none.
  bool remove(std::string_view id);
  /// The created sessions, oldest first.
  std::vector<std::shared_ptr<LiveSession>> created() const;
  /// Every session the server streams to: the root (if any) first.
  std::vector<std::shared_ptr<LiveSession>> all() const;
  /// Ends the sessions idle for idle_timeout by the clock: no client connected, no request.
  /// Returns how many.
  std::size_t expire();
  /// Ends every created session (the server is stopping).
  void end_all();

  SessionCounts counts() const;
  const SessionOptions& options() const { return opt_; }
  const runtime::WallClock& clock() const { return clock_; }

 private:
  SessionOptions opt_;
  const runtime::WallClock& clock_;
  std::shared_ptr<LiveSession> root_;
  mutable std::mutex mu_;
  std::map<std::string, std::shared_ptr<LiveSession>, std::less<>> sessions_;  // guarded by mu_
  std::vector<std::string> order_;                                              // guarded by mu_: creation order
  std::uint64_t created_ = 0, expired_ = 0, refused_ = 0;                       // guarded by mu_
};

/// `bytes` random bytes from the operating system's generator, as lower-case hex.
std::string random_hex(std::size_t bytes);

}  // namespace hstsim::http
