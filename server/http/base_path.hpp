#pragma once
// Where a reverse proxy mounts the server (`hstsim serve --base-path /hstsim/`): requests arrive
// with the prefix, which is taken off before routing, so that the dashboard, REST, /ws and
// /metrics all live under it. The dashboard's own URLs are relative, so it needs nothing else.

#include <optional>
#include <string>
#include <string_view>

#include "server/http/http_types.hpp"

namespace hstsim::http {

class BasePath {
 public:
  /// "" or "/": the root. Otherwise "/seg/.../" of letters, digits and . _ ~ - (the trailing slash
  /// is added when missing); throws std::invalid_argument naming --base-path for anything else.
  explicit BasePath(std::string_view text = "");

  bool is_root() const { return prefix_ == "/"; }
  /// "/" or "/hstsim/".
  const std::string& prefix() const { return prefix_; }
  /// The path inside the mount ("/hstsim/api/state" -> "/api/state", "/hstsim/" -> "/"), or
  /// nullopt for a path outside it.
  std::optional<std::string> strip(const std::string& path) const;
  /// For a path outside the mount that a person may type, "/" or the prefix without its slash:
  /// the prefix, where to send them. Empty for anything else.
  std::string redirect_for(const std::string& path) const;
  /// Takes the prefix off `req.path`, or answers a request outside the mount: a temporary
  /// redirect to the prefix (the query kept) for "/" and the prefix without its slash, 404 naming
  /// the mount point otherwise.
  std::optional<HttpResponse> enter(HttpRequest& req) const;

 private:
  std::string prefix_ = "/";
};

}  // namespace hstsim::http
