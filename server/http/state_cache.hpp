#pragma once
// The body of GET /api/state, serialized once per published snapshot and shared, immutable, by
// every request until the next publication (the runner publishes at 50 Hz and after every
// command): many viewers polling the state cost one serialization, not one each.

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "engine/runtime/sim_runner.hpp"
#include "server/http/snapshot_memo.hpp"

namespace hstsim::http {

class StateCache {
 public:
  StateCache() = default;
  /// With the runner, the state carries the loaded scenario's line profile (read from the runner
  /// once per load).
  explicit StateCache(const runtime::SimRunner* runner) : runner_(runner) {}

  /// codec::state_to_json(*snap, line) as the server sends it (json_response's dump), for `snap`,
  /// made once per snapshot (SnapshotMemo). Any thread.
  std::shared_ptr<const std::string> body(const std::shared_ptr<const runtime::Snapshot>& snap) const;

  /// The serialization the cache holds, made afresh (what a cached answer must equal).
  static std::string serialize(const runtime::Snapshot& snap, const LineSpec* line = nullptr);

 private:
  /// The line of the scenario `snap` belongs to. A snapshot carries the modes of its load (one
  /// shared vector per load), not the scenario: the line is read from the runner when they
  /// change and kept for as long as they stay.
  std::shared_ptr<const std::optional<LineSpec>> line_of(const runtime::Snapshot& snap) const;

  const runtime::SimRunner* runner_ = nullptr;
  SnapshotMemo<> memo_;
  mutable std::mutex mu_;
  mutable std::shared_ptr<const std::vector<runtime::ModeView>> line_key_;  // guarded by mu_
  mutable std::shared_ptr<const std::optional<LineSpec>> line_;             // guarded by mu_: of line_key_
};

}  // namespace hstsim::http
