#pragma once
// The body of GET /api/state, serialized once per published snapshot and shared, immutable, by
// every request until the next publication (the runner publishes at 50 Hz and after every
// command): many viewers polling the state cost one serialization, not one each. Beside the body
// it keeps the answer framed whole (FramedAnswer), which the connections write as one buffer.
// While someone polls, the body is made where the snapshot is published (published(), the
// runner's hook), so that the first poll after a publication finds it made instead of making it
// on the I/O thread, where every connection waits behind it.

#include <atomic>
#include <cstdint>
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

  /// A snapshot is being published (the runner's hook, on its worker): its body is made now if the
  /// one before was asked for since it was published, so that a session nobody polls pays
  /// nothing. Any thread.
  void published(const std::shared_ptr<const runtime::Snapshot>& snap) const;

  /// How many bodies it has made, eagerly or for a reader.
  std::uint64_t serializations() const { return made_.load(); }

  /// The serialization the cache holds, made afresh (what a cached answer must equal).
  static std::string serialize(const runtime::Snapshot& snap, const LineSpec* line = nullptr);

 private:
  /// A reader's: marks the body asked for.
  std::shared_ptr<const Text> text(const std::shared_ptr<const runtime::Snapshot>& snap) const;
  std::shared_ptr<const Text> made(const std::shared_ptr<const runtime::Snapshot>& snap) const;

  /// Two: a request that took the snapshot just before the next was published (and made here)
  /// finds its body still made.
  SnapshotMemo<Text, 2> memo_;
  mutable std::atomic<bool> asked_{false};  // since the last publication
  mutable std::atomic<std::uint64_t> made_{0};
};

}  // namespace hstsim::http
