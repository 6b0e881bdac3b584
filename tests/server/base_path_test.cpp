// `serve --base-path /hstsim/`, as a reverse proxy that keeps the prefix meets it: everything
// (the dashboard, REST, /ws, /metrics) under the prefix, a redirect for the two paths a person
// types, 404 naming the mount point elsewhere, and the static files still contained.

#include <stdexcept>
#include <string>

#include "server/http/api.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/http/base_path.hpp"
#include "server_fixture.hpp"

namespace hstsim::testing_client {
namespace {

using nlohmann::json;

TEST(BasePathOption, NormalisesGoodPrefixesAndNamesWhatIsWrongWithBadOnes) {
  EXPECT_TRUE(http::BasePath("").is_root());
  EXPECT_TRUE(http::BasePath("/").is_root());
  EXPECT_EQ(http::BasePath("/hstsim").prefix(), "/hstsim/");
  EXPECT_EQ(http::BasePath("/hstsim/").prefix(), "/hstsim/");
  EXPECT_EQ(http::BasePath("/lab/sim-2.v1~x_y/").prefix(), "/lab/sim-2.v1~x_y/");
  const std::pair<const char*, const char*> bad[] = {
      {"hstsim/", "must start with /"}, {"/a//b/", "empty segment"},     {"//", "empty segment"},
      {"/a/../", ". or .. segment"},    {"/./", ". or .. segment"},      {"/a b/", "only letters"},
      {"/a%2f/", "only letters"},       {"/a?x/", "only letters"},       {"/caf\xc3\xa9/", "only letters"},
  };
  for (const auto& [text, why] : bad) {
    try {
      http::BasePath p(text);
      ADD_FAILURE() << "accepted " << text << " as " << p.prefix();
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("--base-path: \"") + text + "\""), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(http::BasePath(std::string(201, 'a').insert(0, "/")), std::invalid_argument);
}

TEST(BasePathOption, StripsOnlyItsOwnPrefix) {
  const http::BasePath p("/hstsim/");
  EXPECT_EQ(p.strip("/hstsim/api/state"), "/api/state");
  EXPECT_EQ(p.strip("/hstsim/"), "/");
  EXPECT_EQ(p.strip("/hstsim/ws"), "/ws");
  EXPECT_EQ(p.strip("/hstsim"), std::nullopt);
  EXPECT_EQ(p.strip("/hstsimx/api/state"), std::nullopt);
  EXPECT_EQ(p.strip("/api/state"), std::nullopt);
  EXPECT_EQ(p.strip("/"), std::nullopt);
  EXPECT_EQ(http::BasePath().strip("/api/state"), "/api/state");
  EXPECT_EQ(p.redirect_for("/"), "/hstsim/");
  EXPECT_EQ(p.redirect_for("/hstsim"), "/hstsim/");
  EXPECT_EQ(p.redirect_for("/api/state"), "");
  EXPECT_EQ(http::BasePath().redirect_for("/"), "");
}

class BasePathServer : public ServerFixture {
 protected:
  void SetUp() override {
    ServerFixture::SetUp();
    http::ServerOptions o = options();
    o.base_path = "/hstsim";  // normalised to /hstsim/
    start(o);
  }
};

TEST_F(BasePathServer, ServesEverythingUnderThePrefix) {
  EXPECT_EQ(server_->base_path(), "/hstsim/");
  EXPECT_EQ(get_json("/hstsim/api/health")["status"], "ok");
  EXPECT_EQ(get_json("/hstsim/api/state")["scenario"], "paper-case2");
  const Reply page = request(port_, "GET", "/hstsim/");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("<title>hstsim</title>"), std::string::npos) << page.body;
  EXPECT_EQ(request(port_, "GET", "/hstsim/js/app.js").body, "console.log('hi');");
  // A command, answered through the prefix and applied.
  const Reply speed = post("/hstsim/api/speed", {{"factor", 7}});
  EXPECT_EQ(speed.status, 200) << speed.body;
  EXPECT_EQ(get_json("/hstsim/api/state")["speed"], 7);
  const Reply repair = request(port_, "DELETE", "/hstsim/api/faults/99");
  EXPECT_EQ(repair.status, 404) << repair.body;
  EXPECT_NE(repair.body.find("\"field\":\"id\""), std::string::npos) << repair.body;
  // The OpenAPI document names the mount as its server; its paths are the same.
  const json doc = get_json("/hstsim/api/openapi.json");
  EXPECT_EQ(doc["servers"], json::parse(R"([{"url": "/hstsim", "description": "this server, under its --base-path"}])"));
  EXPECT_EQ(doc["paths"], json::parse(http::openapi_document())["paths"]);
  EXPECT_EQ(json::parse(http::openapi_document())["servers"][0]["url"], "/") << "at the root, the root";
  // Metrics are labelled by the route inside the mount.
  const Reply metrics = request(port_, "GET", "/hstsim/metrics");
  EXPECT_EQ(metrics.status, 200);
  EXPECT_NE(metrics.body.find("route=\"GET /api/state\""), std::string::npos);
}

TEST_F(BasePathServer, TheWebSocketLivesUnderThePrefix) {
  WsClient ws(port_, "/hstsim/ws");
  ASSERT_TRUE(ws.connected());
  const json hello = json::parse(*ws.recv());
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_EQ(json::parse(*ws.recv())["type"], "history");
  ws.send(R"({"type":"command","id":"b1","op":"speed","factor":3})");
  bool acked = false;
  for (int i = 0; i < 20 && !acked; ++i)
    if (auto m = ws.recv()) acked = json::parse(*m).value("id", "") == "b1" && json::parse(*m)["type"] == "ack";
  EXPECT_TRUE(acked);
  WsClient outside(port_, "/ws");
  EXPECT_FALSE(outside.connected());
  EXPECT_EQ(outside.refusal_status(), 404);
}

TEST_F(BasePathServer, OutsideThePrefixRedirectsWhatAPersonTypesAndFindsNothingElse) {
  const Reply root = request(port_, "GET", "/");
  EXPECT_EQ(root.status, 307);
  EXPECT_EQ(root.headers.at("location"), "/hstsim/");
  const Reply bare = request(port_, "GET", "/hstsim?token=abc");
  EXPECT_EQ(bare.status, 307);
  EXPECT_EQ(bare.headers.at("location"), "/hstsim/?token=abc");
  for (const char* target : {"/api/state", "/hstsimx/api/state", "/metrics", "/index.html", "/hstsim.html"}) {
    const Reply r = request(port_, "GET", target);
    EXPECT_EQ(r.status, 404) << target;
    EXPECT_NE(r.body.find("mounted at /hstsim/"), std::string::npos) << target << ": " << r.body;
  }
  const Reply post_outside = post("/api/control", {{"action", "start"}});
  EXPECT_EQ(post_outside.status, 404);
  EXPECT_FALSE(get_json("/hstsim/api/state")["running"].get<bool>()) << "nothing started";
}

TEST_F(BasePathServer, StaticFilesStayInsideTheWebRootUnderThePrefix) {
  for (const char* target : {"/hstsim/../secret.txt", "/hstsim/%2e%2e/secret.txt", "/hstsim/escape.txt",
                             "/hstsim/up/secret.txt", "/hstsim%2f..%2fsecret.txt"}) {
    const Reply r = request(port_, "GET", target);
    EXPECT_EQ(r.status, 404) << target;
    EXPECT_EQ(r.body.find("outside the web root"), std::string::npos) << target;
  }
}

TEST_F(BasePathServer, ABadBasePathIsRefusedAtStart) {
  http::ServerOptions o = options();
  o.base_path = "hstsim";
  runtime::SimRunner runner(codec::load_scenario("paper-case1"));
  EXPECT_THROW(http::HttpServer(runner, nullptr, o), std::invalid_argument);
  runner.stop();
}

}  // namespace
}  // namespace hstsim::testing_client
