// GET, POST /api/sessions and DELETE /api/sessions/{id}: the server's sessions. Creating one
// needs no token (the session cap bounds them); its answer is the only place its token is told.
// Ending one needs its token or the operator's; listing them, the operator's.

#include "server/codec/api_codec.hpp"
#include "server/codec/json_reader.hpp"
#include "server/http/api_handlers.hpp"
#include "server/http/live_session.hpp"
#include "server/http/request_guard.hpp"
#include "server/http/session_registry.hpp"

namespace hstsim::http {

using nlohmann::json;

namespace {

/// Where a session's parts are, under the server's mount point.
json session_links(const std::string& mount, const std::string& id) {
  const std::string base = mount + "s/" + id + "/";
  return {{"dashboard", base}, {"api", base + "api/"}, {"ws", base + "ws"}, {"foxglove", base + "foxglove"}};
}

json session_json(const std::string& mount, const LiveSession& s) {
  const auto snap = s.runner().latest();
  return {{"id", s.id()},
          {"scenario", snap->scenario},
          {"t", snap->t},
          {"running", snap->running},
          {"clients", s.client_count()},
          {"links", session_links(mount, s.id())}};
}

/// The operator's right (--token), which listing every session needs.
std::optional<HttpResponse> not_operator(const ServerContext& ctx, const HttpRequest& req) {
  if (!ctx.guard.token_required())
    return error_response(403, "Authorization", "listing the sessions needs the operator's token, and this server has none (--token)");
  if (ctx.guard.is_operator(req)) return std::nullopt;
  if (req.header("authorization").empty()) {
    HttpResponse r = error_response(401, "Authorization", "listing the sessions needs the operator's token as a bearer token");
    r.headers.emplace_back("WWW-Authenticate", "Bearer");
    return r;
  }
  return error_response(403, "Authorization", "that token is not the operator's");
}

}  // namespace

void get_sessions(const ServerContext& ctx, const ApiCall& call, const Respond& respond) {
  if (auto refused = not_operator(ctx, call.req)) return respond(std::move(*refused));
  json list = json::array();
  for (const auto& s : ctx.sessions.created()) list.push_back(session_json(ctx.mount, *s));
  const SessionCounts n = ctx.sessions.counts();
  respond(json_response(200, {{"sessions", list},
                              {"max_sessions", ctx.sessions.options().max_sessions},
                              {"idle_timeout_s", ctx.sessions.options().idle_timeout.count()},
                              {"root", ctx.sessions.root() != nullptr},
                              {"created", n.created},
                              {"expired", n.expired},
                              {"refused", n.refused}}));
}

void post_sessions(const ServerContext& ctx, const ApiCall& call, const Respond& respond) {
  const HttpRequest& req = call.req;
  runtime::LoadScenario initial = ctx.sessions.options().initial;
  if (!req.body.empty()) {
    const std::string ct = req.header("content-type");
    if (ct.compare(0, 16, "application/json") != 0)
      return respond(error_response(415, "Content-Type", "send the body as application/json (or send none)"));
    initial = std::get<runtime::LoadScenario>(codec::scenario_from_body(codec::parse_json(req.body), ctx.lines, ctx.plugins));
  }
  const std::shared_ptr<LiveSession> s = ctx.sessions.create(std::move(initial));
  if (!s) {
    HttpResponse r = error_response(429, "", "this server holds as many sessions as it may (" +
                                                 std::to_string(ctx.sessions.options().max_sessions) +
                                                 "); end one, or wait for an idle one to expire");
    r.headers.emplace_back("Retry-After", "60");
    return respond(r);
  }
  json body = session_json(ctx.mount, *s);
  body["token"] = s->token();
  HttpResponse r = json_response(201, body);
  r.headers.emplace_back("Location", body["links"]["dashboard"].get<std::string>());
  r.headers.emplace_back("Cache-Control", "no-store");
  respond(r);
}

void delete_session(const ServerContext& ctx, const ApiCall& call, const Respond& respond) {
  const std::shared_ptr<LiveSession> s = ctx.sessions.find(call.param);
  if (!s) return respond(error_response(404, "id", "no such session: it has ended, expired or never existed"));
  if (auto refused = steering_refusal(ctx.guard, call.req, *s)) return respond(std::move(*refused));
  ctx.sessions.remove(call.param);
  respond(json_response(200, {{"ok", true}}));
}

}  // namespace hstsim::http
