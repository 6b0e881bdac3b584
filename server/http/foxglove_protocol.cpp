#include "server/http/foxglove_protocol.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <limits>

#include "server/codec/api_codec.hpp"
#include "server/codec/foxglove_codec.hpp"

namespace hstsim::http {

using nlohmann::json;
namespace fox = codec::foxglove;

namespace {

std::string describe(const Error& e) { return e.path.empty() ? e.message : e.path + ": " + e.message; }

WsFrame error_status(const std::string& message) { return WsFrame::text(fox::status(fox::Level::error, message).dump()); }

const json& field(const json& msg, const char* name, const std::string& where = "") {
  const std::string path = where.empty() ? name : where + "." + name;
  auto it = msg.find(name);
  if (it == msg.end()) throw Refusal(path, "is required");
  return *it;
}

std::uint32_t uint32_field(const json& msg, const char* name, const std::string& where) {
  const json& v = field(msg, name, where);
  if (!v.is_number_integer() || v.get<std::int64_t>() < 0 || v.get<std::int64_t>() > std::numeric_limits<std::uint32_t>::max())
    throw Refusal(where + "." + name, "must be an integer from 0 to 4294967295");
  return v.get<std::uint32_t>();
}

const json& array_field(const json& msg, const char* name) {
  const json& v = field(msg, name);
  if (!v.is_array()) throw Refusal(name, "must be an array");
  return v;
}

std::vector<std::string> names_field(const json& msg) {
  std::vector<std::string> names;
  const json& a = array_field(msg, "parameterNames");
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_string()) throw Refusal("parameterNames[" + std::to_string(i) + "]", "must be a string");
    names.push_back(a[i].get<std::string>());
  }
  return names;
}

std::string id_field(const json& msg) {
  auto it = msg.find("id");
  if (it == msg.end() || it->is_null()) return {};
  if (!it->is_string()) throw Refusal("id", "must be a string");
  return it->get<std::string>();
}

json current_gains(const runtime::SimRunner& runner) {
  auto snap = runner.latest();
  return codec::gains_to_json(snap->controller, snap->bounds);
}

}  // namespace

void FoxgloveProtocol::open(std::weak_ptr<WsPeer> peer, WsOutput& out) {
  peer_ = std::move(peer);
  const auto snap = runner_.latest();
  opened_version_ = snap->version;
  runs_ = fox::channel_runs(*snap);
  out.control.push_back(WsFrame::text(fox::server_info(session_id_, snap->scenario).dump()));
  out.control.push_back(WsFrame::text(fox::advertise(new_run_channels(runs_)).dump()));
}

std::vector<fox::RunChannel> FoxgloveProtocol::new_run_channels(const std::vector<std::string>& runs) {
  std::vector<fox::RunChannel> added;
  for (const std::string& name : runs) {
    if (run_channels_.count(name)) continue;
    added.push_back({next_channel_++, name});
    run_channels_.emplace(name, added.back().id);
  }
  return added;
}

void FoxgloveProtocol::follow_runs(const std::vector<std::string>& runs, WsOutput& out) {
  std::vector<std::uint32_t> gone;
  for (auto it = run_channels_.begin(); it != run_channels_.end();) {
    if (std::find(runs.begin(), runs.end(), it->first) != runs.end()) {
      ++it;
      continue;
    }
    gone.push_back(it->second);
    it = run_channels_.erase(it);
  }
  // A channel that vanished takes its subscriptions with it (a client forgets them on unadvertise).
  std::erase_if(subscriptions_, [&](const auto& sub) { return std::find(gone.begin(), gone.end(), sub.second) != gone.end(); });
  if (!gone.empty()) out.control.push_back(WsFrame::text(fox::unadvertise(gone).dump()));
  const std::vector<fox::RunChannel> added = new_run_channels(runs);
  if (!added.empty()) out.control.push_back(WsFrame::text(fox::advertise_runs(added).dump()));
  runs_ = runs;
}

void FoxgloveProtocol::message(std::string_view data, bool binary, WsOutput& out) {
  if (binary) {
    // Client publishing and service calls are binary; this server advertises neither.
    out.control.push_back(error_status("binary messages (client publishing, service calls) are not supported by this server"));
    return;
  }
  std::string op;
  try {
    const json msg = codec::parse_json(std::string(data));
    if (!msg.is_object()) throw Refusal("", "expected a JSON object with \"op\"");
    const json& o = field(msg, "op");
    if (!o.is_string()) throw Refusal("op", "must be a string");
    op = o.get<std::string>();
    if (op == "subscribe") subscribe(msg, out);
    else if (op == "unsubscribe") unsubscribe(msg, out);
    else if (op == "getParameters") get_parameters(msg, out);
    else if (op == "setParameters") set_parameters(msg, out);
    else if (op == "subscribeParameterUpdates") parameter_updates(msg, true, out);
    else if (op == "unsubscribeParameterUpdates") parameter_updates(msg, false, out);
    else
      throw Refusal("op", "\"" + op + "\" is not supported (subscribe, unsubscribe, getParameters, setParameters, "
                          "subscribeParameterUpdates, unsubscribeParameterUpdates)");
  } catch (const Refusal& e) {
    out.control.push_back(error_status((op.empty() ? "" : op + ": ") + describe(e.error())));
  }
}

bool FoxgloveProtocol::is_run_channel(std::uint32_t channel) const {
  for (const auto& [name, id] : run_channels_)
    if (id == channel) return true;
  return false;
}

void FoxgloveProtocol::subscribe(const json& msg, WsOutput& out) {
  const json& subs = array_field(msg, "subscriptions");
  // Checked whole first: a refused message subscribes nothing.
  std::map<std::uint32_t, std::uint32_t> added;
  for (std::size_t i = 0; i < subs.size(); ++i) {
    const std::string where = "subscriptions[" + std::to_string(i) + "]";
    if (!subs[i].is_object()) throw Refusal(where, "must be {id, channelId}");
    const std::uint32_t id = uint32_field(subs[i], "id", where);
    const std::uint32_t channel = uint32_field(subs[i], "channelId", where);
    if (channel != fox::kSampleChannel && channel != fox::kEventChannel && !is_run_channel(channel))
      throw Refusal(where + ".channelId", "no channel " + std::to_string(channel) + " is advertised");
    if (subscriptions_.count(id) || !added.emplace(id, channel).second)
      throw Refusal(where + ".id", "subscription " + std::to_string(id) + " exists already");
  }
  subscriptions_.merge(added);
  (void)out;
}

void FoxgloveProtocol::unsubscribe(const json& msg, WsOutput& out) {
  const json& ids = array_field(msg, "subscriptionIds");
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const json& v = ids[i];
    if (!v.is_number_integer() || v.get<std::int64_t>() < 0 || v.get<std::int64_t>() > std::numeric_limits<std::uint32_t>::max()) {
      out.control.push_back(error_status("unsubscribe: subscriptionIds[" + std::to_string(i) + "]: must be an integer from 0 to 4294967295"));
      continue;
    }
    if (subscriptions_.erase(v.get<std::uint32_t>()) == 0)
      out.control.push_back(WsFrame::text(
          fox::status(fox::Level::warning, "unsubscribe: no subscription " + std::to_string(v.get<std::uint32_t>())).dump()));
  }
}

void FoxgloveProtocol::get_parameters(const json& msg, WsOutput& out) {
  const std::vector<std::string> names = names_field(msg);
  const std::string id = id_field(msg);
  out.control.push_back(WsFrame::text(fox::parameter_values(current_gains(runner_), names, id).dump()));
}

void FoxgloveProtocol::set_parameters(const json& msg, WsOutput& out) {
  const std::string id = id_field(msg);
  const json body = fox::gains_body_from_parameters(field(msg, "parameters"));
  std::vector<std::string> names;
  for (const auto& [name, value] : body.items()) names.push_back(name);
  try {
    if (!can_steer_) throw Refusal("token", kWatchOnly);
    // The checks of POST /api/gains, against the settings as they are now; the simulation
    // checks again when it applies the update.
    runtime::RunnerCommand cmd = codec::gains_from_body(body, runner_.latest()->controller);
    runtime::SimRunner* runner = &runner_;
    const bool queued = runner_.submit(std::move(cmd), [peer = peer_, runner, names, id](const runtime::CommandResult& r) {
      auto self = peer.lock();
      if (!self) return;
      if (!r.ok) self->send_control(error_status("setParameters: " + describe(r.error)));
      // With an id the client asked for the values as they are now: the new ones, or the
      // unchanged ones after a refusal.
      if (!id.empty()) self->send_control(WsFrame::text(fox::parameter_values(current_gains(*runner), names, id).dump()));
    });
    if (!queued) throw Refusal("", "the command queue is full; retry shortly");
  } catch (const Refusal& e) {
    out.control.push_back(error_status("setParameters: " + describe(e.error())));
    if (!id.empty()) out.control.push_back(WsFrame::text(fox::parameter_values(current_gains(runner_), names, id).dump()));
  }
}

void FoxgloveProtocol::parameter_updates(const json& msg, bool subscribe, WsOutput& out) {
  for (const std::string& name : names_field(msg)) {
    if (subscribe) parameter_subscriptions_.insert(name);
    else parameter_subscriptions_.erase(name);
  }
  (void)out;
}

void FoxgloveProtocol::broadcast(const Broadcast& b, WsOutput& out) {
  // Before this tick's messages, so that a client knows every channel it gets messages on.
  if (b.version >= opened_version_ && b.runs != runs_) follow_runs(b.runs, out);
  // The rows of each run advertised, by channel.
  std::map<std::uint32_t, const std::vector<StampedPayload>*> run_rows;
  for (std::size_t k = 0; k < b.run_samples.size() && k < b.runs.size(); ++k)
    if (auto it = run_channels_.find(b.runs[k]); it != run_channels_.end()) run_rows[it->second] = &b.run_samples[k];
  for (const auto& [sub, channel] : subscriptions_) {
    if (channel == fox::kSampleChannel) {
      for (const StampedPayload& p : b.samples) out.stream.push_back(WsFrame::bytes(fox::message_data(sub, p.log_time_ns, p.json)));
    } else if (channel == fox::kEventChannel) {
      for (const BroadcastEvent& e : b.events) out.control.push_back(WsFrame::bytes(fox::message_data(sub, e.log_time_ns, *e.json)));
    } else if (auto it = run_rows.find(channel); it != run_rows.end()) {
      for (const StampedPayload& p : *it->second) out.stream.push_back(WsFrame::bytes(fox::message_data(sub, p.log_time_ns, p.json)));
    }
  }
  // The clock after the tick's messages: whether or not anything is subscribed.
  if (!b.samples.empty()) out.stream.push_back(WsFrame::bytes(fox::time_message(b.samples.back().log_time_ns)));
  if (b.gains_changed && !parameter_subscriptions_.empty()) {
    const std::vector<std::string> names(parameter_subscriptions_.begin(), parameter_subscriptions_.end());
    const json values = fox::parameter_values(codec::gains_to_json(b.gains_changed->controller, b.gains_changed->bounds), names, "");
    if (!values["parameters"].empty()) out.control.push_back(WsFrame::text(values.dump()));
  }
}

}  // namespace hstsim::http
