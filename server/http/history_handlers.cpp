// GET /api/trace (the history as JSON columns for plots; CSV and MAT files as an exact replay)
// and GET /api/events.

#include <optional>
#include <stdexcept>
#include <string_view>

#include "server/codec/api_codec.hpp"
#include "server/codec/trace_csv.hpp"
#include "server/codec/trace_export.hpp"
#include "server/codec/trace_mat.hpp"
#include "hstsim_version.hpp"
#include "server/http/api_handlers.hpp"
#include "server/http/export_pool.hpp"
#include "server/http/trace_query.hpp"

namespace hstsim::http {

using nlohmann::json;

namespace {

/// The index of the run `asked` names in `session`: 0 without a name; a name the session does
/// not compare is a 404 naming the runs it does.
std::size_t run_index(const runtime::SessionInfo& session, const std::optional<std::string_view>& asked) {
  if (!asked) return 0;
  if (const auto k = session.find(*asked)) return *k;
  throw Refusal({Error{ErrorKind::not_found, "run",
                       !session.compared() ? "this session compares no controllers"
                                           : "no compared run \"" + std::string(*asked) + "\" (" +
                                                 codec::join_names(session.names()) + ")"}});
}

}  // namespace

void get_trace(const ApiContext& ctx, const ApiCall& call, const Respond& respond) {
  const TraceQuery q = trace_query_from(call.req);
  const std::optional<std::string_view> asked = q.run_view();
  // Each answer is of one read: the run is looked up in the load its history (or export) is of.
  if (!q.file()) {
    if (q.all_runs)
      return respond({200, "application/json",
                      codec::histories_to_json(ctx.runner.histories(q.from, q.to, q.max_points), 0), {}});
    const runtime::RunHistoryRead h = ctx.runner.history(asked, q.from, q.to, q.max_points);
    if (!h.run) run_index(*h.session, asked);  // throws the 404 naming the session's runs
    return respond({200, "application/json", codec::run_history_to_json(h, 0), {}});
  }

  // A file of the run over [from, to]: replayed from the session on the export pool, never read
  // from the history (whose older part is min/max envelopes), so every row is the state at its
  // time stamp, as `hstsim run` on the session export writes it.
  runtime::SimRunner::RecordedSession session = ctx.runner.export_recorded_session();
  const std::size_t run = run_index(*session.session, asked);
  // A compared run is replayed alone: its trajectory is the one it has by itself.
  // Its file is named for it, as `hstsim run --compare` names it.
  const std::string stem = session.compare.empty() ? "trace" : "trace-" + session.compare[run].name;
  if (!session.compare.empty()) session.scenario = std::move(session.compare[run].scenario);
  codec::TraceExportRequest er;
  er.from = std::max(q.from, 0.0);
  er.to = std::min(q.to, session.t);
  er.every_steps = q.every_steps;
  er.max_rows = q.max_points;
  if (codec::export_row_bound(session.scenario, er) > static_cast<double>(er.max_rows))
    codec::replay_trace(session.scenario, er, {});  // throws the refusal naming the parameter
  const bool queued = ctx.exports.submit([sc = std::move(session.scenario), er, format = q.format, mat_version = q.mat_version, stem,
                                          respond](const std::atomic<bool>& stop) {
    try {
      if (format == TraceFormat::csv) {
        HttpResponse r{200, "text/csv; charset=utf-8", codec::replay_trace_csv(sc, er, &stop), {}};
        r.headers.emplace_back("Content-Disposition", "attachment; filename=\"" + stem + ".csv\"");
        return respond(std::move(r));
      }
      // The same replay, its rows kept in columns for matio (8 bytes per value, as the file).
      codec::TraceTable table(trace_shape(sc.controller));
      codec::replay_trace(sc, er, [&](const LightSample& row) { table.append(row); }, &stop);
      const codec::TraceMatInfo info{sc.name, sc.dt, codec::trace_spacing_text(sc, er.every_steps),
                                     "hstsim serve: replay of the live session", kVersion};
      HttpResponse r{200, "application/x-matlab-data", codec::trace_mat_bytes(table, info, mat_version), {}};
      r.headers.emplace_back("Content-Disposition", "attachment; filename=\"" + stem + ".mat\"");
      respond(std::move(r));
    } catch (const codec::ExportCancelled&) {
      // The server is shutting down: nobody is left to answer.
    } catch (const Refusal& e) {
      respond(error_response(e.errors()));
    } catch (const std::exception& e) {
      respond(error_response(500, "", std::string("export failed: ") + e.what()));
    }
  });
  if (!queued)
    respond(error_response(503, "", "the server is already replaying " +
                                        std::to_string(ctx.exports.workers() + ctx.exports.capacity()) +
                                        " exports; retry shortly"));
}

void get_events(const ApiContext& ctx, const ApiCall& call, const Respond& respond) {
  const double since = query_number(call.req, "since").value_or(0);
  json list = json::array();
  for (const runtime::RunnerEvent& e : ctx.runner.events_since(since > 0 ? static_cast<std::uint64_t>(since) : 0))
    list.push_back(codec::event_to_json(e));
  respond(json_response(200, {{"events", list}, {"last", ctx.runner.last_event_seq()}}));
}

}  // namespace hstsim::http
