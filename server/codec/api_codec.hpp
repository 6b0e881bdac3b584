#pragma once
// The REST and WebSocket bodies of server/INTERFACES.md <-> runtime types. Parsing is strict (types,
// ranges that need no simulation state, unknown fields) and throws Refusal naming the field;
// what depends on the run's state (a motor already failed, an unknown fault id) is the
// simulation's to refuse, and comes back through the command's answer.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "engine/runtime/sim_runner.hpp"
#include "server/codec/json_reader.hpp"
#include "server/codec/line_codec.hpp"
#include "server/codec/plugin_catalog.hpp"

namespace hstsim::codec {

/// Parses text into JSON; throws Refusal("", "malformed JSON: ...").
nlohmann::json parse_json(const std::string& text);

// REST bodies, one per endpoint.
runtime::RunnerCommand control_from_json(const nlohmann::json& body);   // POST /api/control
runtime::RunnerCommand speed_from_json(const nlohmann::json& body);     // POST /api/speed
/// POST /api/scenario: a scenario object or {"preset": NAME}; `"line": "name"` is read by `lines`
/// (the server's lines directory; none: refused).
/// A plugin controller names one of the server's laws by name (`plugins`: PluginCatalog::loader;
/// none: refused).
runtime::RunnerCommand scenario_from_body(const nlohmann::json& body, const LineResolver& lines = {},
                                          const PluginLoader& plugins = {});
runtime::RunnerCommand fault_from_body(const nlohmann::json& body);     // POST /api/faults
/// POST /api/gains: checked against the current settings (ranges, at least one gain).
runtime::RunnerCommand gains_from_body(const nlohmann::json& body, const ControllerSpec& current);

/// A WebSocket command {"type": "command", "id", "op", ...the REST body's fields}.
struct WsCommand {
  nlohmann::json id;  // echoed in the answer (string or number; null if absent)
  std::string op;
  runtime::RunnerCommand command;
};
/// Throws Refusal; `id` is filled in first so that the error can be answered with it.
WsCommand ws_command_from_json(const nlohmann::json& message, nlohmann::json& id,
                               const ControllerSpec& current, const LineResolver& lines = {},
                               const PluginLoader& plugins = {});

// Answers and views.
/// The one error body of REST answers and WebSocket error messages:
///   {"error": {"message", "field", "kind"}}  with "kind" one of invalid | not_found | conflict,
/// and, when the input had several mistakes (a scenario file), "errors": [the same, for each one,
/// in reading order], "error" being the first.
nlohmann::json error_json(const std::vector<Error>& errors);
nlohmann::json error_json(const Error& error);
/// A refusal of the protocol rather than of the input's content or the run's state (401, 403,
/// 405, 413, 415, 429, 500, 503): the same body without "kind".
nlohmann::json error_json(const std::string& field, const std::string& message);
/// A WebSocket error message: {"type": "error", "id", "op" (when known)} beside an error body.
nlohmann::json ws_error_message(const nlohmann::json& id, const std::string& op, nlohmann::json body);
/// The load a snapshot is of (SessionInfo::epoch; 0 for a snapshot without one): every answer
/// about the session carries it as "epoch", so that a client can drop what is of an older load.
std::uint64_t epoch_of(const runtime::Snapshot& s);
/// GET /api/state: the session's fields ("epoch", t, scenario, modes, line, ...), run 0's fields
/// at the top level as well (for scripts that read one run) and "runs": [every run, run_json];
/// `line`: the loaded scenario's line, given as line_profile_json ("line": null without one).
nlohmann::json state_to_json(const runtime::Snapshot& s, const LineSpec* line = nullptr);
/// The profile a dashboard draws under the distance plot, in SI units, column by column:
/// {"name", "sections": {"from": [m], "to": [m], "gradient_permille": [], "curvature": [1/m],
/// "tunnel": [bool], "speed_limit": [m/s], "name": []}, "stations": [{"name", "position" m,
/// "dwell" s}]}.
nlohmann::json line_profile_json(const LineSpec& line);
/// GET /api/gains: every gain of the table by its flat name, and "switching"; a plugin law's
/// declared parameters by their flat names ("plugin.pid.kp").
nlohmann::json gains_to_json(const ControllerSpec& c, const DesignBounds& b);
/// GET /api/gains/schema: the gain table, {"gains": [{name, symbol, unit, description,
/// scenario_field, minimum, exclusive_minimum}], "switching": [names]}, then the declared
/// parameters of the server's plugin laws (with "maximum" and "plugin", the law's name).
nlohmann::json gain_schema_json(const PluginCatalog& plugins = PluginCatalog());
/// GET /api/meta: every enumeration and range of api_vocabulary.hpp, and the controller kinds'
/// labels: what a client builds its selects and input limits from. With plugin laws loaded, the
/// session kinds include plugin.
nlohmann::json meta_json(bool plugins_loaded = false);
/// GET /api/controllers: {"controllers": [{name, form, command, states, params: [{name,
/// gain, default, minimum, maximum}]}]}, the server's plugin laws in name order.
nlohmann::json controllers_json(const PluginCatalog& plugins);
nlohmann::json faults_to_json(const std::vector<runtime::FaultView>& faults);
/// {"type": "event", "seq", "t", "kind", "text", "id", ...the fields of its kind}.
nlohmann::json event_to_json(const runtime::RunnerEvent& e);
/// One run of a state's "runs" (every run, run 0 first; one named "" without a comparison): name,
/// status (reason, diverged_at), metrics so far, and unless `brief` (a batch's) its controller
/// kind, steps and sample.
nlohmann::json run_json(const runtime::RunView& r, bool brief);
/// What a batch's "state" holds: the session's clock and pace (t, running, speed,
/// realtime_factor, steps) and run 0's status, mode and health for a status line.
nlohmann::json session_header_json(const runtime::Snapshot& s);
/// A command's answer's "state": session_header_json and "runs": [every run, brief].
nlohmann::json brief_state_json(const runtime::Snapshot& s);

/// History columns as JSON {"t": [...], ...}: the channels the run fills, named as in the trace
/// CSV (trace_csv.hpp, history_to_csv). `significant` digits per number (0 = shortest
/// round trip); non-finite values are null. Built by hand: these arrays hold up to 10^5 numbers.
std::string history_to_json(const runtime::HistoryColumns& h, int significant);
/// GET /api/trace of one run: {"epoch", "name", ...history_to_json's fields}.
std::string run_history_to_json(const runtime::RunHistoryRead& h, int significant);
/// GET /api/trace?runs=all: {"epoch", "runs": [{"name", ...history_to_json's fields}, ...]},
/// every run of the load, run 0 first (one for a single run).
std::string histories_to_json(const runtime::SessionHistories& h, int significant);
/// Rows as columns of the channels `xi` fills.
runtime::HistoryColumns rows_to_columns(const std::vector<LightSample>& rows, int xi);
/// The /ws "samples" message, gathered once for both of its encodings (batch_to_json here,
/// batch_to_binary in columns_frame.hpp): a batch of rows with the session's state at its end.
struct SamplesMessage {
  std::uint64_t seq = 0, skipped = 0;
  double wall_ms = 0.0;  // when the batch left the server (Unix ms): clients measure delivery latency
  std::uint64_t epoch = 0;
  nlohmann::json state;                        // session_header_json
  std::vector<nlohmann::json> runs;            // run_json brief, aligned with the snapshot's runs
  std::vector<runtime::HistoryColumns> columns;  // each run's rows; every one empty when the batch
                                                 // is of another load than the snapshot
};
SamplesMessage samples_message(const runtime::StreamBatch& b, const runtime::Snapshot& s, double wall_ms);
/// {"type": "samples", "seq", "skipped", "wall", "epoch", "state", "runs": [{run, "t": [...],
/// "x": [...], ...}, ...every run]} for /ws.
std::string batch_to_json(const SamplesMessage& m);
/// {"type": "history", "epoch", "runs": [...]} (the runs as in histories_to_json) sent to a
/// dashboard that joins late.
std::string history_message(const runtime::SessionHistories& h);

}  // namespace hstsim::codec
