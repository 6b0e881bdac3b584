#pragma once
// Something (text, or a history's binary frames) derived from a published snapshot, made once per snapshot and shared, immutable, by every
// reader until the next publication (the runner publishes at 50 Hz and after every command): many
// viewers asking at once cost one serialization, not one each. GET /api/state's body and the
// history a WebSocket client gets on connecting (in either encoding) are made this way.

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/runtime/sim_runner.hpp"

namespace hstsim::http {

template <class T = std::string>
class SnapshotMemo {
 public:
  using Make = std::function<T(const runtime::Snapshot&)>;

  /// make(*snap), or what it gave for this very snapshot before. A snapshot is immutable and a
  /// new one is made for every publication, so the memo is keyed by the snapshot itself (held, so
  /// that its address cannot be reused). Made outside the lock, so that readers of the current
  /// text never wait on a new one; two threads missing at once both make it, and the newer
  /// snapshot's is kept. Any thread.
  std::shared_ptr<const T> get(const std::shared_ptr<const runtime::Snapshot>& snap, const Make& make) const {
    {
      std::lock_guard lk(mu_);
      if (snap_ == snap) return text_;
    }
    auto fresh = std::make_shared<const T>(make(*snap));
    std::lock_guard lk(mu_);
    if (!snap_ || snap->version >= snap_->version) {
      snap_ = snap;
      text_ = fresh;
    }
    return fresh;
  }

 private:
  mutable std::mutex mu_;
  mutable std::shared_ptr<const runtime::Snapshot> snap_;  // guarded by mu_
  mutable std::shared_ptr<const T> text_;        // guarded by mu_: of snap_
};

/// A history in the compact encoding: its frames, in order.
using FrameList = std::vector<std::shared_ptr<const std::string>>;

}  // namespace hstsim::http
