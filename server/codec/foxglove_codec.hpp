#pragma once
// The Foxglove WebSocket protocol's messages (foxglove.websocket.v1, also offered as
// foxglove.sdk.v1), without Beast: the server's JSON messages, the JSON schemas of the channels
// it advertises (and, for a comparison's runs, unadvertises), the payloads of samples, of each
// compared run's samples and of events, the binary messageData frame, and the gains as Foxglove
// parameters. server/http/foxglove_protocol.* speaks it; server/INTERFACES.md
// ("Foxglove WebSocket") documents it.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/runtime/sim_runner.hpp"

namespace hstsim::codec::foxglove {

/// The subprotocols served, in the order preferred when a client offers both.
inline constexpr std::string_view kSubprotocols[] = {"foxglove.sdk.v1", "foxglove.websocket.v1"};
/// The Foxglove subprotocol to answer for a Sec-WebSocket-Protocol header (a comma-separated
/// list), or "" when the client offers none of them.
std::string pick_subprotocol(std::string_view offered);

/// The channels every client is advertised.
enum ChannelId : std::uint32_t { kSampleChannel = 1, kEventChannel = 2 };
inline constexpr const char* kSampleTopic = "/hstsim/samples";
inline constexpr const char* kEventTopic = "/hstsim/events";
/// A comparison's runs have a channel each, numbered from here, per connection (never reused on
/// a connection, so that a subscribe sent before an unadvertise arrived cannot reach another run).
inline constexpr std::uint32_t kFirstRunChannel = 3;

/// The channel of one run of a comparison: `/hstsim/runs/NAME/samples`.
struct RunChannel {
  std::uint32_t id = 0;
  std::string run;  // the run's name (letters, digits, _ and -: a valid topic segment)
};
std::string run_topic(const std::string& run);
/// The runs of `s` that have a channel: a comparison's, in order; none for a single run, whose
/// samples are /hstsim/samples.
std::vector<std::string> channel_runs(const runtime::Snapshot& s);

/// {"op": "serverInfo", ...}: the capabilities time, parameters and parametersSubscribe.
nlohmann::json server_info(const std::string& session_id, const std::string& scenario);
/// {"op": "advertise", "channels": [...]}: samples, events, then `runs`' channels; json encoding,
/// jsonschema schemas.
nlohmann::json advertise(const std::vector<RunChannel>& runs = {});
/// {"op": "advertise", "channels": [...]}: `runs`' channels only (runs that appeared).
nlohmann::json advertise_runs(const std::vector<RunChannel>& runs);
/// {"op": "unadvertise", "channelIds": [...]}.
nlohmann::json unadvertise(const std::vector<std::uint32_t>& channel_ids);
/// The JSON schemas themselves (a JSON Schema document each).
nlohmann::json sample_schema();
nlohmann::json run_sample_schema();
nlohmann::json event_schema();

/// One sample's message: t, e, e_v, x, x_m, v, v_m, F, nu0, z2, a_m, mode, healthy, V2 and
/// estimates {rho, rho_true, healthy, lambda, dbar, xi: [...]}, SI units; NaN becomes null.
std::string sample_payload(const LightSample& s, int xi);
/// One row of a compared run's messages: t, e, e_v, F (the names and units of sample_payload);
/// NaN (the run has ended) becomes null, `t` stays.
std::string run_sample_payload(const LightSample& s);
/// Simulated time in whole nanoseconds (the log time of a message); negative times give 0.
std::uint64_t time_ns(double t_s);
/// A binary messageData frame: opcode 0x01, the subscription id (uint32, little endian), the log
/// time (uint64 ns, little endian), the payload.
std::string message_data(std::uint32_t subscription, std::uint64_t log_time_ns, std::string_view payload);
/// A binary time frame: opcode 0x02, the server's clock (uint64 ns, little endian): the simulated
/// time, so that a viewer's clock follows the run and not the wall.
std::string time_message(std::uint64_t now_ns);

/// {"op": "status", "level": 0 info | 1 warning | 2 error, "message"}.
enum class Level { info = 0, warning = 1, error = 2 };
nlohmann::json status(Level level, const std::string& message);

/// {"op": "parameterValues", "parameters": [{name, value, type}], "id"} for the names asked
/// (every parameter when `names` is empty; unknown names are left out), from GET /api/gains's
/// object. `id` is omitted when empty.
nlohmann::json parameter_values(const nlohmann::json& gains, const std::vector<std::string>& names,
                                const std::string& id);
/// The parameters of a setParameters message as a POST /api/gains body; throws Refusal naming
/// "parameters[i]" for an entry that is not {name: string, value: ...} or has no value (Foxglove's
/// way to delete a parameter: gains cannot be deleted).
nlohmann::json gains_body_from_parameters(const nlohmann::json& parameters);

}  // namespace hstsim::codec::foxglove
