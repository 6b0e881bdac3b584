#pragma once
// Who may talk to the server: the Host header against the bound address and allowed names (DNS
// rebinding), the Origin of browsers' state-changing calls and WebSocket upgrades against the
// server's own, and the bearer token of state-changing calls. Beast-free, and the same rules for
// REST and /ws.

#include <string>
#include <string_view>
#include <vector>

#include "server/http/http_types.hpp"

namespace hstsim::http {

struct GuardOptions {
  std::string bind = "127.0.0.1";
  std::string token;                       // empty: no token required
  std::vector<std::string> allow_hosts;    // extra Host names: "lab.example" (any port) or "lab.example:8443"
  std::vector<std::string> allow_origins;  // extra Origins, e.g. "http://dash.example:3000"
};

class RequestGuard {
 public:
  /// Throws std::invalid_argument naming the option when an allowed host is not a host name
  /// (optionally with a port).
  explicit RequestGuard(GuardOptions options);

  const GuardOptions& options() const { return opt_; }

  /// The Host header names this server: a loopback name, the bound address (any IP literal when
  /// bound to all interfaces), or a name given in allow_hosts. The port is not part of the rule
  /// (a proxy or a published container port changes it; a DNS-rebinding page cannot change the
  /// name), except for allowed names given as name:port, which match that port only.
  bool host_allowed(const std::string& host) const;
  /// A browser's Origin (state-changing calls, /ws): absent (not a browser), this server's own
  /// (http or https, the authority of the Host header or of a proxy's X-Forwarded-Host), or allowed.
  bool origin_allowed(const HttpRequest& req) const;
  /// With a token configured: "Authorization: Bearer T", or ?token=T when `allow_query`.
  bool token_ok(const HttpRequest& req, bool allow_query) const;
  /// Who may steer a created session: its own token or the operator's (--token). `missing`: the
  /// request offers none (401); `wrong`: it offers another (403).
  enum class Steer { allowed, missing, wrong };
  Steer steer(const HttpRequest& req, bool allow_query, std::string_view session_token) const;
  /// The operator's right: --token is set and the request offers it.
  bool is_operator(const HttpRequest& req) const { return token_required() && token_ok(req, false); }
  bool token_required() const { return !opt_.token.empty(); }

 private:
  struct AllowedHost {
    std::string name;  // lower case
    std::string port;  // empty: any port
  };

  GuardOptions opt_;
  std::vector<AllowedHost> allowed_;
};

}  // namespace hstsim::http
