#pragma once
// Who may talk to the server: the Host header against the bound address and allowed names (DNS
// rebinding), the Origin of WebSocket upgrades against the server's own, and the bearer token of
// state-changing calls. Beast-free, and the same rules for REST and /ws.

#include <string>
#include <vector>

#include "server/http/http_types.hpp"

namespace hstsim::http {

struct GuardOptions {
  std::string bind = "127.0.0.1";
  int port = 8080;                         // the port actually bound
  std::string token;                       // empty: no token required
  std::vector<std::string> allow_hosts;    // extra Host names (without port)
  std::vector<std::string> allow_origins;  // extra Origins, e.g. "http://dash.example:3000"
};

class RequestGuard {
 public:
  explicit RequestGuard(GuardOptions options) : opt_(std::move(options)) {}

  void set_port(int port) { opt_.port = port; }
  const GuardOptions& options() const { return opt_; }

  /// The Host header names this server: a loopback name or the bound address, or an allowed name,
  /// with this server's port. Binding to all interfaces accepts any IP literal.
  bool host_allowed(const std::string& host) const;
  /// A browser's Origin for /ws: absent (not a browser), this server's own origin, or allowed.
  bool origin_allowed(const std::string& origin, const std::string& host) const;
  /// With a token configured: "Authorization: Bearer T", or ?token=T when `allow_query`.
  bool token_ok(const HttpRequest& req, bool allow_query) const;
  bool token_required() const { return !opt_.token.empty(); }

 private:
  GuardOptions opt_;
};

}  // namespace hstsim::http
