// GET /api/trace (the history as JSON columns or CSV) and GET /api/events.

#include <cmath>

#include "server/codec/api_codec.hpp"
#include "server/codec/trace_csv.hpp"
#include "server/http/api_handlers.hpp"

namespace hstsim::http {

using nlohmann::json;

void get_trace(const ApiContext& ctx, const ApiCall& call, const Respond& respond) {
  const HttpRequest& req = call.req;
  const double from = query_number(req, "from").value_or(-kInf);
  const double to = query_number(req, "to").value_or(kInf);
  if (to < from) throw codec::CodecError("to", "must not be before from");
  const double mp = query_number(req, "max_points").value_or(5000);
  if (!(mp >= 2 && mp <= 1e6) || std::floor(mp) != mp)
    throw codec::CodecError("max_points", "must be an integer within 2..1000000");
  std::string format = "json";
  if (auto it = req.query.find("format"); it != req.query.end()) format = it->second;
  if (format != "json" && format != "csv") throw codec::CodecError("format", "must be json or csv");
  const runtime::HistoryColumns h = ctx.runner.history(from, to, static_cast<std::size_t>(mp));
  if (format == "csv") {
    HttpResponse r{200, "text/csv; charset=utf-8", codec::history_to_csv(h), {}};
    r.headers.emplace_back("Content-Disposition", "attachment; filename=\"trace.csv\"");
    return respond(r);
  }
  respond({200, "application/json", codec::history_to_json(h, 0), {}});
}

void get_events(const ApiContext& ctx, const ApiCall& call, const Respond& respond) {
  const double since = query_number(call.req, "since").value_or(0);
  json list = json::array();
  for (const runtime::RunnerEvent& e : ctx.runner.events_since(since > 0 ? static_cast<std::uint64_t>(since) : 0))
    list.push_back(codec::event_to_json(e));
  respond(json_response(200, {{"events", list}, {"last", ctx.runner.last_event_seq()}}));
}

}  // namespace hstsim::http
