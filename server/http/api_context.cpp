#include "server/http/api_context.hpp"

#include "server/codec/api_codec.hpp"
#include "server/codec/number_text.hpp"
#include "server/http/live_session.hpp"
#include "server/http/request_guard.hpp"

namespace hstsim::http {

using nlohmann::json;

// A message may quote the client's bytes (a query value, a path), which need not be UTF-8:
// replace what is not (U+FFFD) instead of letting the serializer throw out of the handler.
HttpResponse json_response(int status, const json& body) {
  return {status, "application/json", body.dump(-1, ' ', false, json::error_handler_t::replace), {}};
}

int http_status(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::invalid: return 400;
    case ErrorKind::not_found: return 404;
    case ErrorKind::conflict: return 409;
  }
  return 400;
}

HttpResponse error_response(const std::vector<Error>& errors) {
  const int status = errors.empty() ? 400 : http_status(errors.front().kind);
  return json_response(status, codec::error_json(errors));
}

HttpResponse error_response(int status, const std::string& field, const std::string& message) {
  return json_response(status, codec::error_json(field, message));
}

std::optional<double> query_number(const HttpRequest& req, const char* name) {
  auto it = req.query.find(name);
  if (it == req.query.end() || it->second.empty()) return std::nullopt;
  return codec::number_text(it->second, name);
}

SessionAccess session_access(const RequestGuard& guard, const HttpRequest& req, const LiveSession& session, bool allow_query) {
  using Right = SessionAccess::Right;
  if (session.is_root()) {
    if (guard.token_ok(req, allow_query)) return {Right::steer, 0, {}};
    return {Right::refused, 401, "missing or wrong token"};
  }
  switch (guard.steer(req, allow_query, session.token())) {
    case RequestGuard::Steer::allowed: return {Right::steer, 0, {}};
    case RequestGuard::Steer::missing: return {Right::watch, 401, "steering this session needs its token as a bearer token"};
    case RequestGuard::Steer::wrong: break;
  }
  return {Right::refused, 403, "that token does not steer this session"};
}

std::optional<HttpResponse> steering_refusal(const RequestGuard& guard, const HttpRequest& req, const LiveSession& session) {
  const SessionAccess access = session_access(guard, req, session, false);
  if (access.right == SessionAccess::Right::steer) return std::nullopt;
  HttpResponse r = error_response(access.status, "Authorization", access.message);
  if (access.status == 401) r.headers.emplace_back("WWW-Authenticate", "Bearer");
  return r;
}

void submit_command(const ApiContext& ctx, runtime::RunnerCommand cmd, int ok_status, const Respond& respond,
                    bool with_gains) {
  runtime::SimRunner* runner = &ctx.runner;
  const bool queued = ctx.runner.submit(std::move(cmd), [respond, ok_status, with_gains, runner](const runtime::CommandResult& r) {
    if (!r.ok) {
      respond(error_response({r.error}));
      return;
    }
    json body = {{"ok", true}, {"t", r.t}, {"seq", r.seq}};
    if (r.fault_id) body["id"] = r.fault_id;
    if (auto s = runner->latest()) {
      body["state"] = codec::brief_state_json(*s);
      if (with_gains) body["gains"] = codec::gains_to_json(s->controller, s->bounds);
    }
    respond(json_response(ok_status, body));
  });
  if (!queued) respond(error_response(429, "", "the command queue is full; retry shortly"));
}

}  // namespace hstsim::http
