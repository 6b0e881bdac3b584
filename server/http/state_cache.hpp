#pragma once
// The body of GET /api/state, serialized once per published snapshot and shared, immutable, by
// every request until the next publication (the runner publishes at 50 Hz and after every
// command): many viewers polling the state cost one serialization, not one each.

#include <memory>
#include <string>

#include "engine/runtime/sim_runner.hpp"
#include "server/http/snapshot_memo.hpp"

namespace hstsim::http {

class StateCache {
 public:
  /// codec::state_to_json(*snap, line) as the server sends it (json_response's dump), the line
  /// being that of the load `snap` is of (its SessionInfo), made once per snapshot (SnapshotMemo).
  /// Any thread.
  std::shared_ptr<const std::string> body(const std::shared_ptr<const runtime::Snapshot>& snap) const;

  /// The serialization the cache holds, made afresh (what a cached answer must equal).
  static std::string serialize(const runtime::Snapshot& snap, const LineSpec* line = nullptr);

 private:
  SnapshotMemo<> memo_;
};

}  // namespace hstsim::http
