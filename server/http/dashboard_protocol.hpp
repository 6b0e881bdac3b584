#pragma once
// The dashboard's protocol on /ws (server/INTERFACES.md, "WebSocket /ws"): a hello with the state
// and the recent history, then the sample batches and events; commands answered with ack or error.

#include "engine/runtime/sim_runner.hpp"
#include "server/http/snapshot_memo.hpp"
#include "server/http/ws_protocol.hpp"

namespace hstsim::http {

class DashboardProtocol : public WsProtocol {
 public:
  /// `histories`: the history message per snapshot, shared by every session of the server, so
  /// that clients connecting together (a class opening the page) cost one serialization of the
  /// history between two publications, not one each.
  DashboardProtocol(runtime::SimRunner& runner, const SnapshotMemo& histories) : runner_(runner), histories_(histories) {}

  void open(std::weak_ptr<WsPeer> peer, WsOutput& out) override;
  void message(std::string_view data, bool binary, WsOutput& out) override;
  void broadcast(const Broadcast& b, WsOutput& out) override;

 private:
  runtime::SimRunner& runner_;
  const SnapshotMemo& histories_;
  std::weak_ptr<WsPeer> peer_;
};

}  // namespace hstsim::http
