#include "server/http/route_table.hpp"

#include <algorithm>

#include "server/codec/json_reader.hpp"
#include "server/http/api_handlers.hpp"

namespace hstsim::http {

bool pattern_matches(std::string_view pattern, std::string_view path, std::string& param) {
  const std::size_t brace = pattern.find('{');
  if (brace == std::string_view::npos) return pattern == path;
  const std::string_view prefix = pattern.substr(0, brace);
  if (path.substr(0, prefix.size()) != prefix) return false;
  param.assign(path.substr(prefix.size()));
  return true;
}

RouteTable::RouteTable(std::vector<Route> routes) : routes_(std::move(routes)) {
  for (std::size_t i = 0; i < routes_.size(); ++i) {
    const Route& r = routes_[i];
    labels_.push_back(std::string(r.method) + " " + r.pattern);
    auto p = std::find_if(patterns_.begin(), patterns_.end(), [&](const Pattern& q) { return q.pattern == r.pattern; });
    if (p == patterns_.end()) p = patterns_.insert(p, Pattern{r.pattern, "", "OTHER " + std::string(r.pattern), {}});
    p->routes.push_back(i);
  }
  // The Allow list, "GET, POST": the pattern's methods in the table's order.
  for (Pattern& p : patterns_) {
    std::vector<const char*> methods;
    for (std::size_t i : p.routes) methods.push_back(routes_[i].method);
    p.allowed = codec::join_names(methods);
  }
}

RouteMatch RouteTable::match(std::string_view method, std::string_view path) const {
  RouteMatch m;
  for (const Pattern& p : patterns_) {
    if (!pattern_matches(p.pattern, path, m.param)) continue;
    m.pattern = p.pattern;
    m.allowed = p.allowed;
    m.label = p.other_label;
    for (std::size_t i : p.routes)
      if (method == routes_[i].method) {
        m.route = &routes_[i];
        m.label = labels_[i];
      }
    return m;
  }
  return m;
}

const RouteTable& api_routes() {
  // Parameterised patterns after the literal ones they could shadow (none do today).
  static const RouteTable table({
      {"GET", "/api/health", nullptr, false, get_health},
      {"GET", "/api/state", get_state},
      {"POST", "/api/control", post_control, true},
      {"POST", "/api/speed", post_speed, true},
      {"GET", "/api/scenarios", nullptr, false, get_scenarios},
      {"GET", "/api/lines", nullptr, false, get_lines},
      {"GET", "/api/scenario", get_scenario},
      {"POST", "/api/scenario", post_scenario, true},
      {"GET", "/api/faults", get_faults},
      {"POST", "/api/faults", post_fault, true},
      {"DELETE", "/api/faults/{id}", delete_fault},
      {"GET", "/api/gains", get_gains},
      {"POST", "/api/gains", post_gains, true},
      {"GET", "/api/gains/schema", nullptr, false, get_gain_schema},
      {"GET", "/api/meta", nullptr, false, get_meta},
      {"GET", "/api/controllers", nullptr, false, get_controllers},
      {"GET", "/api/trace", get_trace},
      {"GET", "/api/snapshot.png", get_snapshot},
      {"GET", "/api/session/scenario", get_session_scenario},
      {"GET", "/api/events", get_events},
      {"GET", "/api/openapi.json", nullptr, false, get_openapi},
      {"GET", "/metrics", nullptr, false, get_metrics},
      {"GET", "/api/sessions", nullptr, false, get_sessions, true},
      {"POST", "/api/sessions", nullptr, false, post_sessions, true},
      {"DELETE", "/api/sessions/{id}", nullptr, false, delete_session, true},
  });
  return table;
}

}  // namespace hstsim::http
