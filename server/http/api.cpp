#include "server/http/api.hpp"

#include <nlohmann/json.hpp>

#include <charconv>
#include <chrono>
#include <cmath>
#include <memory>

#include "server/codec/api_codec.hpp"
#include "server/codec/preset_library.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server/codec/trace_csv.hpp"

namespace hstsim::http {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kVersion = "0.1.0";

HttpResponse json_response(int status, const json& body) { return {status, "application/json", body.dump(), {}}; }
HttpResponse error(int status, const std::string& field, const std::string& message) {
  return json_response(status, codec::error_json(field, message));
}

/// A query parameter as a number; nullopt when absent; throws CodecError naming it otherwise.
std::optional<double> query_number(const HttpRequest& req, const char* name) {
  auto it = req.query.find(name);
  if (it == req.query.end() || it->second.empty()) return std::nullopt;
  double v = 0.0;
  const char* b = it->second.data();
  const char* e = b + it->second.size();
  auto r = std::from_chars(b, e, v);
  if (r.ec != std::errc() || r.ptr != e || !std::isfinite(v)) throw codec::CodecError(name, "must be a number");
  return v;
}

/// The part of the path after `prefix`, if the path starts with it.
bool strip_prefix(const std::string& path, const std::string& prefix, std::string& rest) {
  if (path.compare(0, prefix.size(), prefix) != 0) return false;
  rest = path.substr(prefix.size());
  return true;
}

bool is_json_body(const HttpRequest& req) {
  const std::string ct = req.header("content-type");
  return ct.compare(0, 16, "application/json") == 0;
}

/// Routes that exist, with their methods, for 405 answers.
struct RouteSpec {
  const char* path;
  const char* methods;
};
const RouteSpec kRoutes[] = {
    {"/api/health", "GET"},           {"/api/state", "GET"},          {"/api/control", "POST"},
    {"/api/speed", "POST"},           {"/api/scenarios", "GET"},      {"/api/scenario", "GET, POST"},
    {"/api/faults", "GET, POST"},     {"/api/gains", "GET, POST"},    {"/api/trace", "GET"},
    {"/api/snapshot.png", "GET"},     {"/api/session/scenario", "GET"}, {"/api/events", "GET"},
    {"/api/openapi.json", "GET"},     {"/metrics", "GET"},
};

}  // namespace

const std::vector<std::string>& snapshot_panels() {
  static const std::vector<std::string> p = {"distance", "error", "speed_error", "force", "healthy"};
  return p;
}

Api::Api(runtime::SimRunner& runner, const RequestGuard& guard, ServerMetrics& metrics, const StaticFiles* files,
         SnapshotService* snapshots)
    : runner_(runner), guard_(guard), metrics_(metrics), files_(files), snapshots_(snapshots) {}

std::string Api::route_of(const std::string& method, const std::string& path) {
  std::string rest;
  if (strip_prefix(path, "/api/faults/", rest)) return method + " /api/faults/{id}";
  for (const RouteSpec& r : kRoutes)
    if (path == r.path) return method + " " + r.path;
  if (path.compare(0, 5, "/api/") == 0) return "unknown";
  return "static";
}

void Api::command(runtime::RunnerCommand cmd, int ok_status, Respond respond, bool with_gains) {
  runtime::SimRunner* runner = &runner_;
  const bool queued = runner_.submit(std::move(cmd), [respond, ok_status, with_gains, runner](const runtime::CommandResult& r) {
    if (!r.ok) {
      respond(error(r.error.kind == ErrorKind::not_found ? 404 : 409, r.error.path, r.error.message));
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
  if (!queued) respond(error(429, "", "the command queue is full; retry shortly"));
}

void Api::handle(const HttpRequest& req, Respond respond) {
  const std::string& m = req.method;
  const std::string& p = req.path;
  const bool api = p.compare(0, 5, "/api/") == 0 || p == "/metrics";

  if (!api) {
    if (m != "GET" && m != "HEAD") {
      HttpResponse r = error(405, "", "static files answer GET and HEAD only");
      r.headers.emplace_back("Allow", "GET, HEAD");
      return respond(r);
    }
    if (!files_) return respond(error(404, "", "not found"));
    return respond(files_->serve(p, m == "HEAD"));
  }

  // State-changing calls: the token, an Origin of our own (no cross-site form posts), JSON bodies.
  const bool mutating = m == "POST" || m == "DELETE" || m == "PUT" || m == "PATCH";
  if (mutating) {
    if (!guard_.token_ok(req, false)) {
      HttpResponse r = error(401, "Authorization", "missing or wrong bearer token");
      r.headers.emplace_back("WWW-Authenticate", "Bearer");
      return respond(r);
    }
    if (!guard_.origin_allowed(req.header("origin"), req.header("host")))
      return respond(error(403, "Origin", "cross-origin requests are not allowed"));
  }

  try {
    std::string id_text;
    if (strip_prefix(p, "/api/faults/", id_text)) {
      if (m != "DELETE") {
        HttpResponse r = error(405, "", "use DELETE /api/faults/{id} to repair a fault");
        r.headers.emplace_back("Allow", "DELETE");
        return respond(r);
      }
      int id = 0;
      auto res = std::from_chars(id_text.data(), id_text.data() + id_text.size(), id);
      if (res.ec != std::errc() || res.ptr != id_text.data() + id_text.size() || id < 1)
        return respond(error(400, "id", "the fault id must be a positive integer"));
      return command(Command{RepairFault{id}}, 200, respond, false);
    }

    const RouteSpec* route = nullptr;
    for (const RouteSpec& r : kRoutes)
      if (p == r.path) route = &r;
    if (!route) return respond(error(404, "", "no such endpoint"));
    const std::string allowed = route->methods;
    const bool method_ok = allowed.find(m) != std::string::npos && !m.empty() && (m == "GET" || m == "POST");
    if (!method_ok) {
      HttpResponse r = error(405, "", "method not allowed here; allowed: " + allowed);
      r.headers.emplace_back("Allow", allowed);
      return respond(r);
    }
    json body;
    if (m == "POST") {
      if (!is_json_body(req)) return respond(error(415, "Content-Type", "send the body as application/json"));
      if (req.body.size() > kMaxBody) return respond(error(413, "", "body larger than 1 MiB"));
      body = codec::parse_json(req.body);
    }
    const std::shared_ptr<const runtime::Snapshot> snap = runner_.latest();

    if (p == "/api/health") {
      return respond(json_response(200, {{"status", "ok"},
                                         {"version", kVersion},
                                         {"renderer", snapshots_ ? snapshots_->backend() : "none"}}));
    }
    if (p == "/api/state") return respond(json_response(200, codec::state_to_json(*snap)));
    if (p == "/api/control") return command(codec::control_from_json(body), 200, respond, false);
    if (p == "/api/speed") return command(codec::speed_from_json(body), 200, respond, false);
    if (p == "/api/scenarios") {
      json list = json::array();
      for (const std::string& n : codec::preset_names()) {
        const json preset = json::parse(codec::preset_text(n));
        list.push_back({{"name", n}, {"description", preset.value("description", "")}});
      }
      return respond(json_response(200, {{"presets", list}, {"current", snap->scenario}}));
    }
    if (p == "/api/scenario") {
      if (m == "GET") {
        Scenario base = runner_.export_session();
        base.schedule.clear();
        return respond(json_response(200, codec::scenario_to_json(base)));
      }
      return command(codec::scenario_from_body(body), 200, respond, false);
    }
    if (p == "/api/faults") {
      if (m == "GET") return respond(json_response(200, codec::faults_to_json(snap->faults)));
      return command(codec::fault_from_body(body), 201, respond, false);
    }
    if (p == "/api/gains") {
      if (m == "GET") return respond(json_response(200, codec::gains_to_json(snap->controller, snap->bounds)));
      return command(codec::gains_from_body(body, snap->controller), 200, respond, true);
    }
    if (p == "/api/trace") {
      const double from = query_number(req, "from").value_or(-kInf);
      const double to = query_number(req, "to").value_or(kInf);
      if (to < from) return respond(error(400, "to", "must not be before from"));
      const double mp = query_number(req, "max_points").value_or(5000);
      if (!(mp >= 2 && mp <= 1e6) || std::floor(mp) != mp)
        return respond(error(400, "max_points", "must be an integer within 2..1000000"));
      std::string format = "json";
      if (auto it = req.query.find("format"); it != req.query.end()) format = it->second;
      if (format != "json" && format != "csv") return respond(error(400, "format", "must be json or csv"));
      const runtime::HistoryColumns h = runner_.history(from, to, static_cast<std::size_t>(mp));
      if (format == "csv") {
        HttpResponse r{200, "text/csv; charset=utf-8", codec::history_to_csv(h), {}};
        r.headers.emplace_back("Content-Disposition", "attachment; filename=\"trace.csv\"");
        return respond(r);
      }
      return respond({200, "application/json", codec::history_to_json(h, 0), {}});
    }
    if (p == "/api/snapshot.png") {
      SnapshotService::Request sr;
      const double w = query_number(req, "width").value_or(1280), h = query_number(req, "height").value_or(720);
      if (!(w >= 64 && w <= 4096) || std::floor(w) != w) return respond(error(400, "width", "must be an integer within 64..4096"));
      if (!(h >= 64 && h <= 4096) || std::floor(h) != h) return respond(error(400, "height", "must be an integer within 64..4096"));
      sr.width = static_cast<int>(w);
      sr.height = static_cast<int>(h);
      sr.from = query_number(req, "from").value_or(0.0);
      sr.to = query_number(req, "to").value_or(0.0);
      if (req.query.count("to") && sr.to <= sr.from) return respond(error(400, "to", "must be after from"));
      if (auto it = req.query.find("theme"); it != req.query.end()) sr.theme = it->second;
      if (sr.theme != "light" && sr.theme != "print") return respond(error(400, "theme", "must be light or print"));
      std::string panels = "distance,error";
      if (auto it = req.query.find("panels"); it != req.query.end() && !it->second.empty()) panels = it->second;
      for (std::size_t start = 0; start <= panels.size();) {
        const std::size_t comma = panels.find(',', start);
        const std::string name = panels.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        const auto& known = snapshot_panels();
        if (std::find(known.begin(), known.end(), name) == known.end())
          return respond(error(400, "panels", "unknown panel (distance, error, speed_error, force, healthy)"));
        sr.panels.push_back(name);
        if (comma == std::string::npos) break;
        start = comma + 1;
      }
      if (!snapshots_) return respond(error(503, "", "no renderer is available in this server"));
      ServerMetrics* metrics = &metrics_;
      const auto t0 = Clock::now();
      const bool queued = snapshots_->render(sr, [respond, metrics, t0](std::vector<std::uint8_t> png, std::string err) {
        const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
        metrics->render(err.empty(), secs);
        if (!err.empty()) return respond(error(500, "", "render failed: " + err));
        HttpResponse r{200, "image/png", std::string(png.begin(), png.end()), {}};
        r.headers.emplace_back("Cache-Control", "no-store");
        respond(r);
      });
      if (!queued) return respond(error(503, "", "the renderer is busy; retry shortly"));
      return;
    }
    if (p == "/api/session/scenario") {
      const Scenario s = runner_.export_session();
      HttpResponse r{200, "application/json", codec::scenario_to_json(s).dump(2), {}};
      r.headers.emplace_back("Content-Disposition", "attachment; filename=\"" + s.name + "-session.json\"");
      return respond(r);
    }
    if (p == "/api/events") {
      const double since = query_number(req, "since").value_or(0);
      json list = json::array();
      for (const runtime::RunnerEvent& e : runner_.events_since(since > 0 ? static_cast<std::uint64_t>(since) : 0))
        list.push_back(codec::event_to_json(e));
      return respond(json_response(200, {{"events", list}, {"last", runner_.last_event_seq()}}));
    }
    if (p == "/api/openapi.json") return respond({200, "application/json", openapi_document(), {}});
    if (p == "/metrics") return respond({200, "text/plain; version=0.0.4; charset=utf-8", metrics_.scrape(runner_.stats()), {}});
    respond(error(404, "", "no such endpoint"));
  } catch (const codec::CodecError& e) {
    respond(error(400, e.path(), e.what()));
  }
}

}  // namespace hstsim::http
