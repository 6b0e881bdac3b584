#pragma once
// The API's routes as data: method + path pattern -> handler. A pattern is a literal path, or a
// literal prefix ending in one "{name}" parameter that takes the rest of the path
// ("/api/faults/{id}"). Matching tells a missing route (404) from a route that exists with other
// methods (405, with its Allow list), and gives the pattern that metrics count requests under.

#include <string>
#include <string_view>
#include <vector>

#include "server/http/api_context.hpp"

namespace hstsim::http {

struct Route {
  const char* method;   // "GET", "POST", "DELETE"
  const char* pattern;  // "/api/state", "/api/faults/{id}"
  ApiHandler handler;   // a session's endpoint (null for the server's own)
  bool json_body = false;  // the body must be application/json; parsed before the handler runs
  /// The server's own endpoint, answered without a session (health, the documents, the sessions).
  SessionsHandler server_handler = nullptr;
  bool outside_sessions = false;  // the server's, and not under /s/{id}/ (the sessions themselves)
};

/// Where a request lands in the table. The views point into the table, which lives as long as
/// the program: a match costs no allocation beyond the parameter.
struct RouteMatch {
  const Route* route = nullptr;  // null: the path has no route for this method
  std::string_view pattern;      // the matched pattern; empty when no route has the path
  std::string_view allowed;      // every method of that pattern, "GET, POST"
  std::string param;             // the "{name}" part of the path, when the pattern has one
  /// What metrics count the request under: "GET /api/state", or "OTHER /api/state" for a method
  /// the pattern does not have (any method a client sends is one series, not one each); empty
  /// when no route has the path.
  std::string_view label;
};

/// Whether `path` fits `pattern`; the parameter's text (possibly empty) goes to `param`.
bool pattern_matches(std::string_view pattern, std::string_view path, std::string& param);

class RouteTable {
 public:
  explicit RouteTable(std::vector<Route> routes);

  RouteMatch match(std::string_view method, std::string_view path) const;
  const std::vector<Route>& routes() const { return routes_; }

 private:
  /// The routes of one pattern, with what a match on it answers, made once.
  struct Pattern {
    std::string pattern;
    std::string allowed;      // "GET, POST"
    std::string other_label;  // "OTHER /api/gains"
    std::vector<std::size_t> routes;
  };
  std::vector<Route> routes_;
  std::vector<std::string> labels_;  // of routes_[i]: "GET /api/gains"
  std::vector<Pattern> patterns_;    // in the table's order
};

/// The API's table: every endpoint of server/INTERFACES.md and the handler that answers it.
const RouteTable& api_routes();

}  // namespace hstsim::http
