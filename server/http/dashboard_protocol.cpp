#include "server/http/dashboard_protocol.hpp"

#include <nlohmann/json.hpp>

#include "hstsim_version.hpp"
#include "server/codec/api_codec.hpp"
#include "server/codec/columns_frame.hpp"

namespace hstsim::http {

using nlohmann::json;

namespace {
const codec::LineResolver kNoLines;  // a protocol without a lines directory
const codec::PluginLoader kNoPlugins;  // nor plugin laws
}  // namespace

void DashboardProtocol::open(std::weak_ptr<WsPeer> peer, WsOutput& out) {
  peer_ = std::move(peer);
  // A late joiner gets the state and the recent history first, then the live batches.
  if (auto snap = runner_.latest()) {
    hello_last_event_ = runner_.last_event_seq();
    json hello = {{"type", "hello"},  {"version", kVersion},           {"epoch", codec::epoch_of(*snap)},
                  {"state", codec::state_to_json(*snap)}, {"last_event", hello_last_event_}};
    out.control.push_back(WsFrame::text(hello.dump()));
    // Every run's history in one read, so that all are of one load even when a scenario is
    // loaded meanwhile (its epoch then says which).
    auto recent = [this](const runtime::Snapshot& s) { return runner_.histories(s.t - 600.0, s.t, 6000); };
    if (encoding_ == StreamEncoding::json) {
      const auto messages = histories_.get(snap, [&](const runtime::Snapshot& s) {
        return FrameList{std::make_shared<const std::string>(codec::history_message(recent(s)))};
      });
      for (const auto& m : *messages) out.control.push_back({m, false});
    } else {
      // In parts, behind the live batches (WsOutput::bulk): 500 viewers opening the page at once
      // then see the run move at once, and the past fills in within a second or two.
      const auto parts = binary_histories_.get(snap, [&](const runtime::Snapshot& s) {
        return codec::history_parts(recent(s), kHistoryPartPoints);
      });
      for (const auto& p : *parts) out.bulk.push_back({p, true});
    }
  }
}

void DashboardProtocol::message(std::string_view data, bool binary, WsOutput& out) {
  json id = nullptr;
  auto answer_error = [&](json body) { out.control.push_back(WsFrame::text(codec::ws_error_message(id, "", std::move(body)).dump())); };
  if (binary) return answer_error(codec::error_json("", "send JSON text frames"));
  try {
    const json msg = codec::parse_json(std::string(data));
    auto snap = runner_.latest();
    codec::WsCommand cmd = codec::ws_command_from_json(msg, id, snap->controller, lines_ ? *lines_ : kNoLines,
                                                      plugins_ ? *plugins_ : kNoPlugins);
    if (!can_steer_)
      return out.control.push_back(WsFrame::text(
          codec::ws_error_message(cmd.id, cmd.op, codec::error_json("token", kWatchOnly)).dump()));
    runtime::SimRunner* runner = &runner_;
    const std::string op = cmd.op;
    const json cid = cmd.id;
    const bool queued = runner_.submit(std::move(cmd.command), [peer = peer_, runner, op, cid](const runtime::CommandResult& r) {
      auto self = peer.lock();
      if (!self) return;
      json a;
      if (r.ok) {
        a = {{"type", "ack"}, {"id", cid}, {"op", op}, {"t", r.t}, {"seq", r.seq}};
        if (r.fault_id) a["fault_id"] = r.fault_id;
        if (op == "gains")
          if (auto s = runner->latest()) a["gains"] = codec::gains_to_json(s->controller, s->bounds);
      } else {
        a = codec::ws_error_message(cid, op, codec::error_json(r.error));
      }
      self->send_control(WsFrame::text(a.dump()));
    });
    if (!queued) answer_error(codec::error_json("", "the command queue is full; retry shortly"));
  } catch (const Refusal& e) {
    answer_error(codec::error_json(e.errors()));
  }
}

void DashboardProtocol::broadcast(const Broadcast& b, WsOutput& out) {
  if (encoding_ == StreamEncoding::binary) {
    if (b.batch_binary) out.stream.push_back({b.batch_binary, true});
  } else if (b.batch) {
    out.stream.push_back({b.batch, false});
  }
  for (const BroadcastEvent& e : b.events)
    if (e.seq > hello_last_event_) out.control.push_back({e.json, false});
}

}  // namespace hstsim::http
