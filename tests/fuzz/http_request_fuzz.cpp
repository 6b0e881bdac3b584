// libFuzzer target: HTTP request handling without the sockets: the target's decoding, routing,
// query strings, static file resolution, guards and every handler, against one live runner.
// Input: "METHOD TARGET\n" then header lines "name: value" until an empty line, then the body.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "engine/runtime/sim_runner.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/http/api.hpp"
#include "server/http/base_path.hpp"

namespace {

using namespace hstsim;

struct World {
  World()
      : root(std::filesystem::temp_directory_path() / "hstsim_fuzz_web"),
        runner(codec::load_scenario("paper-case1")),
        guard(http::GuardOptions{"127.0.0.1", "tok", {"lab.example", "proxy.example:8443"}, {}}) {
    std::filesystem::create_directories(root / "js");
    std::ofstream(root / "index.html") << "<!doctype html>";
    std::ofstream(root / "js" / "app.js") << "1";
    files = std::make_unique<http::StaticFiles>(root);
    sessions.set_root(std::make_shared<http::LiveSession>(runner, "fuzz", runtime::WallClock::steady()));
    api = std::make_unique<http::Api>(sessions, guard, metrics, files.get(), nullptr);
  }
  static http::SessionOptions session_options() {
    http::SessionOptions o;
    o.max_sessions = 4;  // a few created by the inputs, then refused: creation and the cap get fuzzed
    o.initial = {codec::load_scenario("paper-case1"), {}};
    return o;
  }
  std::filesystem::path root;
  runtime::SimRunner runner;
  http::SessionRegistry sessions{session_options(), runtime::WallClock::steady()};
  http::RequestGuard guard;
  http::ServerMetrics metrics;
  std::unique_ptr<http::StaticFiles> files;
  std::unique_ptr<http::Api> api;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static World* world = new World();  // lives for the process: its runner thread too
  const std::string in(reinterpret_cast<const char*>(data), size);
  http::HttpRequest req;
  const std::size_t line_end = in.find('\n');
  const std::string first = in.substr(0, line_end);
  const std::size_t sp = first.find(' ');
  req.method = first.substr(0, sp);
  req.target = sp == std::string::npos ? "/" : first.substr(sp + 1);
  std::size_t pos = line_end == std::string::npos ? in.size() : line_end + 1;
  while (pos < in.size()) {
    const std::size_t end = in.find('\n', pos);
    const std::string line = in.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    pos = end == std::string::npos ? in.size() : end + 1;
    if (line.empty()) break;
    const std::size_t colon = line.find(':');
    if (colon != std::string::npos) req.add_header(line.substr(0, colon), line.substr(colon + 1));
  }
  req.body = in.substr(std::min(pos, in.size()));
  // The guards as the session applies them, then the API.
  world->guard.host_allowed(req.header("host"));
  world->guard.origin_allowed(req);
  if (!http::parse_target(req.target, req.path, req.query)) return 0;
  // Targets under /hstsim go through a proxy's mount point first, the rest straight to the API.
  static const http::BasePath mount("/hstsim/");
  if (req.path.rfind("/hstsim", 0) == 0 && mount.enter(req)) return 0;
  // Commands answer later, from the runner's thread: the callback captures nothing of this frame.
  world->api->handle(std::move(req), [](http::HttpResponse r) {
    if (r.status < 100 || r.status > 599) std::abort();
  });
  return 0;
}
