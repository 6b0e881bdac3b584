// The Host and Origin rules as a reverse proxy or a published container port meets them, over
// real sockets: names on any port (nginx's `Host $host`, `docker run -p 80:8080`), allowed names
// with or without a port, an https Origin behind a TLS proxy, and everything else still refused.

#include <stdexcept>
#include <string>

#include "server_fixture.hpp"

namespace hstsim::testing_client {
namespace {

class ProxyHeaders : public ServerFixture {
 protected:
  int get_state(const std::map<std::string, std::string>& headers) { return request(port_, "GET", "/api/state", "", headers).status; }
  int pause_from(const std::map<std::string, std::string>& headers) {
    return post("/api/control", {{"action", "pause"}}, headers).status;
  }
};

TEST_F(ProxyHeaders, LoopbackNamesAreAcceptedOnAnyPortAndForeignNamesOnNone) {
  start();
  // What a proxy that drops the port, or a published port, sends.
  EXPECT_EQ(get_state({{"Host", "localhost"}}), 200);
  EXPECT_EQ(get_state({{"Host", "localhost:80"}}), 200);
  EXPECT_EQ(get_state({{"Host", "LOCALHOST:443"}}), 200);
  EXPECT_EQ(get_state({{"Host", "127.0.0.1"}}), 200);
  EXPECT_EQ(get_state({{"Host", "127.0.0.1:1"}}), 200);
  EXPECT_EQ(get_state({{"Host", "[::1]:8443"}}), 200);
  // DNS rebinding: the attacker's name, with or without our port.
  EXPECT_EQ(get_state({{"Host", "evil.example"}}), 403);
  EXPECT_EQ(get_state({{"Host", "evil.example:" + std::to_string(port_)}}), 403);
  EXPECT_EQ(get_state({{"Host", "localhost.evil.example"}}), 403);
  EXPECT_EQ(get_state({{"Host", "127.0.0.2"}}), 403) << "another loopback address is not the bound one";
  // Not host names at all.
  EXPECT_EQ(get_state({{"Host", "localhost:"}}), 403);
  EXPECT_EQ(get_state({{"Host", "localhost:0"}}), 403);
  EXPECT_EQ(get_state({{"Host", "localhost:65536"}}), 403);
  EXPECT_EQ(get_state({{"Host", "localhost:8o"}}), 403);
  EXPECT_EQ(get_state({{"Host", "user@localhost"}}), 403);
  EXPECT_EQ(get_state({{"Host", "localhost/x"}}), 403);
  EXPECT_EQ(get_state({{"Host", "[::1"}}), 403);
  const Reply refused = request(port_, "GET", "/api/state", "", {{"Host", "evil.example"}});
  EXPECT_NE(refused.body.find("\"field\":\"Host\""), std::string::npos) << refused.body;
  const std::string no_host = raw_exchange(port_, "GET /api/state HTTP/1.1\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(no_host.rfind("HTTP/1.1 403", 0), 0u) << no_host;
}

TEST_F(ProxyHeaders, AllowedNamesMatchAnyPortUnlessGivenWithOne) {
  http::ServerOptions o = options();
  o.allow_hosts = {"lab.example", "Proxy.Example:8443"};
  start(o);
  EXPECT_EQ(get_state({{"Host", "lab.example"}}), 200);
  EXPECT_EQ(get_state({{"Host", "LAB.example:443"}}), 200);
  EXPECT_EQ(get_state({{"Host", "lab.example:" + std::to_string(port_)}}), 200);
  EXPECT_EQ(get_state({{"Host", "proxy.example:8443"}}), 200);
  EXPECT_EQ(get_state({{"Host", "proxy.example:08443"}}), 200);
  EXPECT_EQ(get_state({{"Host", "proxy.example"}}), 403);
  EXPECT_EQ(get_state({{"Host", "proxy.example:443"}}), 403);
  EXPECT_EQ(get_state({{"Host", "sub.lab.example"}}), 403);
  EXPECT_EQ(get_state({{"Host", "lab.example.evil"}}), 403);
  // The WebSocket follows the same rule.
  WsClient ws(port_, "/ws", {{"Host", "lab.example"}});
  EXPECT_TRUE(ws.connected());
  WsClient rebind(port_, "/ws", {{"Host", "rebind.example"}});
  EXPECT_FALSE(rebind.connected());
  EXPECT_EQ(rebind.refusal_status(), 403);
}

TEST_F(ProxyHeaders, AnAllowedHostThatIsNotAHostNameIsRefusedAtStart) {
  for (const std::string bad : {"http://lab.example", "lab.example/hstsim", "lab.example:99999", "lab.example:", "",
                                "lab example", "[::1", "lab.example:80:80"}) {
    http::ServerOptions o = options();
    o.allow_hosts = {"lab.example", bad};
    runtime::SimRunner runner(codec::load_scenario("paper-case1"));
    try {
      http::HttpServer server(runner, nullptr, o);
      ADD_FAILURE() << "accepted --allow-host \"" << bad << "\"";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--allow-host: \"" + bad + "\""), std::string::npos) << e.what();
    }
    runner.stop();
  }
  // And the binary says so and exits 2.
  const std::string cmd = std::string(HSTSIM_BIN) + " serve --port 0 --allow-host http://lab.example 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[256];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = ::pclose(p);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << status << ": " << out;
  EXPECT_NE(out.find("--allow-host: \"http://lab.example\" is not a host name"), std::string::npos) << out;
}

TEST_F(ProxyHeaders, ThePagesOwnOriginBehindATlsProxyIsAcceptedAndOthersAreNot) {
  http::ServerOptions o = options();
  o.allow_hosts = {"lab.example"};
  start(o);
  // nginx with `Host $host` on 443: the Origin has no port, the scheme is https.
  EXPECT_EQ(pause_from({{"Host", "lab.example"}, {"Origin", "https://lab.example"}}), 200);
  EXPECT_EQ(pause_from({{"Host", "lab.example:443"}, {"Origin", "https://lab.example"}}), 200);
  EXPECT_EQ(pause_from({{"Host", "lab.example"}, {"Origin", "http://lab.example:80"}}), 200);
  // On another port, `Host $host` drops it: the proxy's X-Forwarded-Host carries what the browser used.
  EXPECT_EQ(pause_from({{"Host", "lab.example"}, {"Origin", "https://lab.example:8443"}}), 403);
  EXPECT_EQ(pause_from({{"Host", "lab.example"}, {"X-Forwarded-Host", "lab.example:8443"}, {"Origin", "https://lab.example:8443"}}), 200);
  EXPECT_EQ(pause_from({{"Host", "lab.example"}, {"X-Forwarded-Host", "lab.example:8443, inner.proxy"}, {"Origin", "https://lab.example:8443"}}), 200);
  // `Host $http_host` keeps the port: no forwarded header needed.
  EXPECT_EQ(pause_from({{"Host", "lab.example:8443"}, {"Origin", "https://lab.example:8443"}}), 200);
  // Other sites, whatever the headers say about us.
  EXPECT_EQ(pause_from({{"Host", "lab.example"}, {"X-Forwarded-Host", "lab.example"}, {"Origin", "https://evil.example"}}), 403);
  EXPECT_EQ(pause_from({{"Host", "lab.example"}, {"Origin", "https://lab.example:444"}}), 403);
  EXPECT_EQ(pause_from({{"Host", "lab.example"}, {"Origin", "ftp://lab.example"}}), 403);
  EXPECT_EQ(pause_from({{"Host", "lab.example"}, {"Origin", "null"}}), 403);
  EXPECT_EQ(pause_from({{"Host", "lab.example"}, {"Origin", "https://lab.example.evil.example"}}), 403);
  // The WebSocket handshake, as the dashboard makes it through such a proxy.
  WsClient own(port_, "/ws", {{"Host", "lab.example"}, {"X-Forwarded-Host", "lab.example:8443"}, {"Origin", "https://lab.example:8443"}});
  EXPECT_TRUE(own.connected());
  WsClient foreign(port_, "/ws", {{"Host", "lab.example"}, {"X-Forwarded-Host", "lab.example:8443"}, {"Origin", "https://evil.example"}});
  EXPECT_FALSE(foreign.connected());
  EXPECT_EQ(foreign.refusal_status(), 403);
}

}  // namespace
}  // namespace hstsim::testing_client
