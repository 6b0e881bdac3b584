#include "server/http/api.hpp"

#include <nlohmann/json.hpp>

#include "server/codec/api_codec.hpp"

namespace hstsim::http {

namespace {

bool is_api_path(const std::string& path) { return path.compare(0, 5, "/api/") == 0 || path == "/metrics"; }

bool is_json_body(const HttpRequest& req) {
  const std::string ct = req.header("content-type");
  return ct.compare(0, 16, "application/json") == 0;
}

HttpResponse with_allow(HttpResponse r, const std::string& allowed) {
  r.headers.emplace_back("Allow", allowed);
  return r;
}

}  // namespace

Api::Api(runtime::SimRunner& runner, const RequestGuard& guard, ServerMetrics& metrics, const StaticFiles* files,
         SnapshotService* snapshots, const BasePath& mount, std::string lines_dir)
    : openapi_(openapi_document(mount)),
      lines_dir_(std::move(lines_dir)),
      lines_(lines_dir_.empty() ? codec::LineResolver{} : codec::lines_in_directory(lines_dir_)),
      ctx_{runner, guard, metrics, files, snapshots, exports_, openapi_, state_, lines_dir_, lines_} {}

std::string openapi_document(const BasePath& mount) {
  if (mount.is_root()) return openapi_document();
  nlohmann::json doc = nlohmann::json::parse(openapi_document());
  const std::string& p = mount.prefix();
  doc["servers"] = {{{"url", p.substr(0, p.size() - 1)}, {"description", "this server, under its --base-path"}}};
  return doc.dump(1);
}

Api::Routed Api::route(const HttpRequest& req) {
  if (!is_api_path(req.path)) return {{}, kStaticLabel};
  Routed r{api_routes().match(req.method, req.path), {}};
  r.label = r.match.pattern.empty() ? std::string_view("unknown") : r.match.label;
  return r;
}

void Api::handle(const HttpRequest& req, const Routed& routed, Respond respond) {
  const std::string& m = req.method;
  if (routed.label == kStaticLabel) {  // route() decided: not an API path
    if (m != "GET" && m != "HEAD")
      return respond(with_allow(error_response(405, "", "static files answer GET and HEAD only"), "GET, HEAD"));
    if (!ctx_.files) return respond(error_response(404, "", "not found"));
    return respond(ctx_.files->serve(req.path, m == "HEAD"));
  }

  // State-changing calls, whatever their path: the token, then an Origin of our own (no
  // cross-site form posts).
  if (m == "POST" || m == "DELETE" || m == "PUT" || m == "PATCH") {
    if (!ctx_.guard.token_ok(req, false)) {
      HttpResponse r = error_response(401, "Authorization", "missing or wrong bearer token");
      r.headers.emplace_back("WWW-Authenticate", "Bearer");
      return respond(r);
    }
    if (!ctx_.guard.origin_allowed(req))
      return respond(error_response(403, "Origin", "cross-origin requests are not allowed"));
  }

  try {
    const RouteMatch& match = routed.match;
    if (match.pattern.empty()) return respond(error_response(404, "", "no such endpoint"));
    if (!match.route) {
      const std::string allowed(match.allowed);
      return respond(with_allow(error_response(405, "", "method not allowed here; allowed: " + allowed), allowed));
    }
    nlohmann::json body;
    if (match.route->json_body) {
      if (!is_json_body(req)) return respond(error_response(415, "Content-Type", "send the body as application/json"));
      if (req.body.size() > kMaxBody) return respond(error_response(413, "", "body larger than 1 MiB"));
      body = codec::parse_json(req.body);
    }
    const ApiCall call{req, body, match.param, ctx_.runner.latest()};
    match.route->handler(ctx_, call, respond);
  } catch (const codec::CodecError& e) {
    respond(error_response(e.errors()));
  }
}

}  // namespace hstsim::http
