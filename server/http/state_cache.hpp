#pragma once
// The body of GET /api/state, serialized once per published snapshot and shared, immutable, by
// every request until the next publication (the runner publishes at 50 Hz and after every
// command): many viewers polling the state cost one serialization, not one each. Beside the body
// it keeps the answer framed whole (FramedAnswer), which the connections write as one buffer.

#include <memory>
#include <string>

#include "engine/runtime/sim_runner.hpp"
#include "server/http/http_types.hpp"
#include "server/http/snapshot_memo.hpp"

namespace hstsim::http {

class StateCache {
 public:
  /// The body and, beside it, the answer framed whole once a connection has written it.
  struct Text {
    std::string body;
    std::shared_ptr<FramedAnswer> framed = std::make_shared<FramedAnswer>();
  };

  /// The answer to GET /api/state for `snap`: its shared body and framed answer. Any thread.
  HttpResponse answer(const std::shared_ptr<const runtime::Snapshot>& snap) const;

  /// codec::state_to_json(*snap, line) as the server sends it (json_response's dump), the line
  /// being that of the load `snap` is of (its SessionInfo), made once per snapshot (SnapshotMemo).
  /// Any thread.
  std::shared_ptr<const std::string> body(const std::shared_ptr<const runtime::Snapshot>& snap) const;

  /// The serialization the cache holds, made afresh (what a cached answer must equal).
  static std::string serialize(const runtime::Snapshot& snap, const LineSpec* line = nullptr);

 private:
  std::shared_ptr<const Text> text(const std::shared_ptr<const runtime::Snapshot>& snap) const;

  SnapshotMemo<Text> memo_;
};

}  // namespace hstsim::http
