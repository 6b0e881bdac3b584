// The route table without sockets: what a path and method land on (404 vs 405 and its Allow
// list, the "{id}" parameter, the pattern metrics count under), and the table and the OpenAPI
// document list the same routes.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <set>

#include "engine/core/enum_names.hpp"
#include "server/http/api.hpp"
#include "server/http/api_handlers.hpp"
#include "server/http/route_table.hpp"

namespace hstsim::http {
namespace {

TEST(RouteTable, MethodAndPatternDecideTheRoute) {
  const RouteTable& t = api_routes();
  const RouteMatch get = t.match("GET", "/api/faults");
  ASSERT_NE(get.route, nullptr);
  EXPECT_EQ(get.route->handler, &get_faults);
  EXPECT_EQ(get.allowed, "GET, POST");
  const RouteMatch post = t.match("POST", "/api/faults");
  ASSERT_NE(post.route, nullptr);
  EXPECT_EQ(post.route->handler, &post_fault);
  EXPECT_TRUE(post.route->json_body);

  const RouteMatch del = t.match("DELETE", "/api/faults/12");
  ASSERT_NE(del.route, nullptr);
  EXPECT_EQ(del.route->handler, &delete_fault);
  EXPECT_EQ(del.param, "12");
  EXPECT_EQ(del.pattern, "/api/faults/{id}");
  EXPECT_EQ(t.match("DELETE", "/api/faults/").param, "");  // answered 400 by the handler

  // A path with routes, but not for this method: 405 with the Allow list.
  const RouteMatch put = t.match("PUT", "/api/gains");
  EXPECT_EQ(put.route, nullptr);
  EXPECT_EQ(put.pattern, "/api/gains");
  EXPECT_EQ(put.allowed, "GET, POST");
  EXPECT_EQ(t.match("GET", "/api/faults/3").allowed, "DELETE");
  // A substring of a method is not the method.
  EXPECT_EQ(t.match("OST", "/api/gains").route, nullptr);
  // No route at all: 404.
  EXPECT_TRUE(t.match("GET", "/api/nope").pattern.empty());
  EXPECT_TRUE(t.match("GET", "/api/state/").pattern.empty());
}

std::string label_of(const std::string& method, const std::string& path) {
  HttpRequest req;
  req.method = method;
  req.path = path;
  return std::string(Api::route(req).label);
}

TEST(RouteTable, MetricsCountUnderThePattern) {
  EXPECT_EQ(label_of("DELETE", "/api/faults/77"), "DELETE /api/faults/{id}");
  EXPECT_EQ(label_of("GET", "/api/state"), "GET /api/state");
  EXPECT_EQ(label_of("POST", "/api/gains"), "POST /api/gains");
  // Methods the pattern does not have share one series: a client inventing methods cannot
  // make the metrics grow without bound.
  EXPECT_EQ(label_of("PUT", "/api/state"), "OTHER /api/state");
  EXPECT_EQ(label_of("X-INVENTED-1", "/api/state"), "OTHER /api/state");
  EXPECT_EQ(label_of("GET", "/api/faults/3"), "OTHER /api/faults/{id}");
  EXPECT_EQ(label_of("GET", "/api/whatever"), "unknown");
  EXPECT_EQ(label_of("GET", "/js/main.js"), "static");
  EXPECT_EQ(api_routes().match("GET", "/api/nope").label, "");
}

TEST(RouteTable, TableAndOpenApiDocumentListTheSameRoutes) {
  const nlohmann::json doc = nlohmann::json::parse(openapi_document());
  std::set<std::string> documented, routed;
  for (const auto& [path, item] : doc["paths"].items())
    for (const auto& [method, op] : item.items()) {
      std::string m = method;
      std::transform(m.begin(), m.end(), m.begin(), ::toupper);
      documented.insert(m + " " + path);
    }
  for (const Route& r : api_routes().routes()) routed.insert(std::string(r.method) + " " + r.pattern);
  EXPECT_EQ(documented, routed);
}

/// Every enumeration of the document that holds a controller kind, wherever it is.
void collect_kind_enums(const nlohmann::json& j, std::vector<nlohmann::json>& out) {
  if (j.is_object()) {
    if (j.contains("enum") && j["enum"].is_array() && !j["enum"].empty() && j["enum"][0] == "adaptive") out.push_back(j["enum"]);
    if (j.contains("x-hstsim-enum")) out.push_back(j);  // a marker the generator left: a failure below
    for (const auto& [k, v] : j.items()) collect_kind_enums(v, out);
  } else if (j.is_array()) {
    for (const auto& v : j) collect_kind_enums(v, out);
  }
}

TEST(RouteTable, TheDocumentsControllerKindsAreTheEnginesTable) {
  std::vector<nlohmann::json> found;
  collect_kind_enums(nlohmann::json::parse(openapi_document()), found);
  ASSERT_EQ(found.size(), 3u) << "a scenario's compare list, the live comparison's, a compared run's controller";
  for (const nlohmann::json& e : found) EXPECT_EQ(e, nlohmann::json(kControllerKinds.list()));
}

}  // namespace
}  // namespace hstsim::http
