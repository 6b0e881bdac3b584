#pragma once
// The body of GET /api/state, serialized once per published snapshot and shared, immutable, by
// every request until the next publication (the runner publishes at 50 Hz and after every
// command): many viewers polling the state cost one serialization, not one each.

#include <memory>
#include <mutex>
#include <string>

#include "engine/runtime/sim_runner.hpp"

namespace hstsim::http {

class StateCache {
 public:
  /// codec::state_to_json(*snap) as the server sends it (json_response's dump), for `snap`. A
  /// snapshot is immutable and a new one is made for every publication, so the cache is keyed
  /// by the snapshot itself (held, so that its address cannot be reused). Any thread.
  std::shared_ptr<const std::string> body(const std::shared_ptr<const runtime::Snapshot>& snap) const;

  /// The serialization the cache holds, made afresh (what a cached answer must equal).
  static std::string serialize(const runtime::Snapshot& snap);

 private:
  mutable std::mutex mu_;
  mutable std::shared_ptr<const runtime::Snapshot> snap_;  // guarded by mu_
  mutable std::shared_ptr<const std::string> body_;        // guarded by mu_: of snap_
};

}  // namespace hstsim::http
