#include "server/http/api.hpp"

#include <nlohmann/json.hpp>

#include "server/codec/api_codec.hpp"
#include "server/codec/api_vocabulary.hpp"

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

Api::Api(SessionRegistry& sessions, const RequestGuard& guard, ServerMetrics& metrics, const StaticFiles* files,
         SnapshotService* snapshots, const BasePath& mount, std::string lines_dir, codec::PluginCatalog controllers)
    : openapi_(openapi_document(mount, !controllers.empty())),
      mount_(mount.prefix()),
      lines_dir_(std::move(lines_dir)),
      lines_(lines_dir_.empty() ? codec::LineResolver{} : codec::lines_in_directory(lines_dir_)),
      controllers_(std::move(controllers)),
      plugins_(controllers_.loader()),
      sessions_(sessions),
      guard_(guard),
      metrics_(metrics),
      files_(files),
      snapshots_(snapshots) {}

std::string openapi_document(const BasePath& mount, bool plugins_loaded) {
  if (mount.is_root() && !plugins_loaded) return openapi_document();
  nlohmann::json doc = nlohmann::json::parse(openapi_document());
  if (!mount.is_root()) {
    const std::string& p = mount.prefix();
    doc["servers"] = {{{"url", p.substr(0, p.size() - 1)}, {"description", "this server, under its --base-path"}}};
  }
  // GET /api/meta answers what this server's sessions take (codec::meta_json).
  if (plugins_loaded)
    doc["components"]["schemas"]["Meta"]["properties"]["enums"]["properties"]["session_controller_kind"]["const"] =
        codec::session_controller_kinds(true);
  return doc.dump(1);
}

Api::Routed Api::route(const HttpRequest& req) {
  if (!is_api_path(req.path)) return {RouteKind::static_file, {}, kStaticLabel};
  Routed r{RouteKind::session, api_routes().match(req.method, req.path), {}};
  r.label = r.match.pattern.empty() ? std::string_view("unknown") : r.match.label;
  if (r.match.pattern.empty()) r.kind = RouteKind::no_endpoint;
  else if (!r.match.route) r.kind = RouteKind::wrong_method;
  else if (r.match.route->server_handler) r.kind = r.match.route->outside_sessions ? RouteKind::server_only : RouteKind::server;
  return r;
}

Api::Entered Api::enter_session(HttpRequest& req) const {
  if (req.path.compare(0, 3, "/s/") != 0) return {sessions_.root(), std::nullopt};
  const std::size_t end = req.path.find('/', 3);
  const std::string_view id = std::string_view(req.path).substr(3, end == std::string::npos ? std::string::npos : end - 3);
  std::shared_ptr<LiveSession> session = sessions_.find(id);
  // The id is not echoed: an answer says no more of it than the request did.
  if (!session) return {nullptr, error_response(404, "session", "no such session: it has ended, expired or never existed")};
  if (end == std::string::npos) {  // "/s/ID": the dashboard is at "/s/ID/"
    HttpResponse r{308, "text/plain; charset=utf-8", "", {}};
    r.headers.emplace_back("Location", mount_ + req.path.substr(1) + "/" + (req.target.find('?') == std::string::npos
                                                                               ? ""
                                                                               : req.target.substr(req.target.find('?'))));
    return {nullptr, std::move(r)};
  }
  req.path.erase(0, end);
  return {std::move(session), std::nullopt};
}

void Api::handle(HttpRequest req, Respond respond) {
  Entered entered = enter_session(req);
  if (entered.refusal) return respond(std::move(*entered.refusal));
  const Routed routed = route(req);
  handle(req, routed, entered.session, std::move(respond));
}

void Api::handle(const HttpRequest& req, const Routed& routed, const std::shared_ptr<LiveSession>& session, Respond respond) {
  const std::string& m = req.method;
  const RouteMatch& match = routed.match;
  if (session) session->touch();
  switch (routed.kind) {
    case RouteKind::static_file:
      if (m != "GET" && m != "HEAD")
        return respond(with_allow(error_response(405, "", "static files answer GET and HEAD only"), "GET, HEAD"));
      if (!files_) return respond(error_response(404, "", "not found"));
      return respond(files_->serve(req.path, m == "HEAD"));
    case RouteKind::server_only:
      if (session && !session->is_root())
        return respond(error_response(404, "", "the sessions are the server's: ask at /api/sessions, not inside one"));
      break;
    case RouteKind::session:
      if (!session) return respond(error_response(404, "session", "this server has no root session: create one with POST /api/sessions"));
      break;
    case RouteKind::no_endpoint:
    case RouteKind::wrong_method:
    case RouteKind::server: break;
  }
  const bool server_endpoint = routed.kind == RouteKind::server || routed.kind == RouteKind::server_only;

  // State-changing calls, whatever their path: the right to steer (anything under a session but
  // the server's own endpoints, which check theirs), then an Origin of our own (no cross-site
  // form posts).
  if (m == "POST" || m == "DELETE" || m == "PUT" || m == "PATCH") {
    if (!server_endpoint && session)
      if (std::optional<HttpResponse> refused = steering_refusal(guard_, req, *session)) return respond(std::move(*refused));
    if (!guard_.origin_allowed(req))
      return respond(error_response(403, "Origin", "cross-origin requests are not allowed"));
  }

  try {
    if (routed.kind == RouteKind::no_endpoint) return respond(error_response(404, "", "no such endpoint"));
    if (routed.kind == RouteKind::wrong_method) {
      const std::string allowed(match.allowed);
      return respond(with_allow(error_response(405, "", "method not allowed here; allowed: " + allowed), allowed));
    }
    nlohmann::json body;
    if (match.route->json_body) {
      if (!is_json_body(req)) return respond(error_response(415, "Content-Type", "send the body as application/json"));
      if (req.body.size() > kMaxBody) return respond(error_response(413, "", "body larger than 1 MiB"));
      body = codec::parse_json(req.body);
    }
    if (server_endpoint) {
      const ServerContext ctx{sessions_, session.get(), guard_, metrics_, snapshots_, openapi_, lines_dir_, lines_, mount_,
                                controllers_, plugins_};
      const ApiCall call{req, body, match.param, nullptr};
      return match.route->server_handler(ctx, call, respond);
    }
    const ApiContext ctx{session->runner(), session, guard_, metrics_, files_, snapshots_, exports_,
                         session->state(), lines_dir_, lines_, &sessions_, controllers_, plugins_};
    const ApiCall call{req, body, match.param, session->runner().latest()};
    match.route->handler(ctx, call, respond);
  } catch (const Refusal& e) {
    respond(error_response(e.errors()));
  }
}

}  // namespace hstsim::http
