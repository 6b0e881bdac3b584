#pragma once
// The dashboard's protocol on /ws (server/INTERFACES.md, "WebSocket /ws"): a hello with the state
// and the recent history, then the sample batches and events; commands answered with ack or error.
// Two encodings of the stream: JSON text (the default), or compact binary columns for a client
// that offers the subprotocol hstsim.binary.v1 (columns_frame.hpp), whose history comes in parts
// behind the live batches instead of ahead of them.

#include "engine/runtime/sim_runner.hpp"
#include "server/codec/line_codec.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/http/snapshot_memo.hpp"
#include "server/http/ws_protocol.hpp"

namespace hstsim::http {

enum class StreamEncoding { json, binary };

class DashboardProtocol : public WsProtocol {
 public:
  /// Rows per history part in the compact encoding: about 25 KB, a few ms on a slow link, so a
  /// live batch waits at most that long behind the history.
  static constexpr std::size_t kHistoryPartPoints = 256;

  /// `histories`, `binary_histories`: the history per snapshot in each encoding, shared by every
  /// session of the server, so that clients connecting together (a class opening the page) cost
  /// one serialization of the history between two publications, not one each.
  /// `lines`: the scenario op's lines by name, the server's (Api::lines()), not copied: it must
  /// outlive the protocol's message() calls, as the Api outlives the I/O that runs them; null: no
  /// lines directory. `can_steer` false: a watch-only connection, whose commands are refused.
  /// `plugins`: the scenario op's plugin laws by name (Api::plugins()), as `lines`.
  DashboardProtocol(runtime::SimRunner& runner, const SnapshotMemo<FrameList>& histories, const SnapshotMemo<FrameList>& binary_histories,
                    StreamEncoding encoding = StreamEncoding::json, const codec::LineResolver* lines = nullptr,
                    bool can_steer = true, const codec::PluginLoader* plugins = nullptr)
      : runner_(runner),
        histories_(histories),
        binary_histories_(binary_histories),
        encoding_(encoding),
        lines_(lines),
        can_steer_(can_steer),
        plugins_(plugins) {}

  void open(std::weak_ptr<WsPeer> peer, WsOutput& out) override;
  void message(std::string_view data, bool binary, WsOutput& out) override;
  void broadcast(const Broadcast& b, WsOutput& out) override;

 private:
  runtime::SimRunner& runner_;
  const SnapshotMemo<FrameList>& histories_;
  const SnapshotMemo<FrameList>& binary_histories_;
  const StreamEncoding encoding_;
  const codec::LineResolver* const lines_;  // the scenario op's lines by name (the server's lines directory)
  const bool can_steer_;
  const codec::PluginLoader* const plugins_;  // the scenario op's plugin laws by name (--controllers), as lines_
  std::weak_ptr<WsPeer> peer_;
  /// The hello's last_event: the events up to it are the client's past (GET /api/events), not
  /// its stream. The broadcaster's next tick can still carry some of them, taken from the runner
  /// before this client registered and sent after: left out, so that the stream after the hello
  /// is exactly the events with seq > last_event (and a compact history's parts, which go only
  /// when no control frame waits, are not split by an event the hello already counted).
  std::uint64_t hello_last_event_ = 0;
};

}  // namespace hstsim::http
