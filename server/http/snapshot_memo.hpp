#pragma once
// Something (text, or a history's binary frames) derived from a published snapshot, made once per snapshot and shared, immutable, by every
// reader until the next publication (the runner publishes at 50 Hz and after every command): many
// viewers asking at once cost one serialization, not one each. GET /api/state's body and the
// history a WebSocket client gets on connecting (in either encoding) are made this way.

#include <array>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/runtime/sim_runner.hpp"

namespace hstsim::http {

/// `Kept`: how many of the newest snapshots' it keeps. More than one where a reader may take a
/// snapshot just before the next is published and made where it is published (the state's
/// body); the histories keep one, as they are large and made only for a connecting client.
template <class T = std::string, std::size_t Kept = 1>
class SnapshotMemo {
  static_assert(Kept >= 1);

 public:
  using Make = std::function<T(const runtime::Snapshot&)>;

  /// make(*snap), or what it gave for this very snapshot before. A snapshot is immutable and a
  /// new one is made for every publication, so the memo is keyed by the snapshot itself (held, so
  /// that its address cannot be reused). Made outside the lock, so that readers of the current
  /// text never wait on a new one; two threads missing at once both make it, and the newer
  /// snapshots' are kept. Any thread.
  std::shared_ptr<const T> get(const std::shared_ptr<const runtime::Snapshot>& snap, const Make& make) const {
    {
      std::lock_guard lk(mu_);
      for (const Entry& e : entries_)
        if (e.snap == snap) return e.text;
    }
    auto fresh = std::make_shared<const T>(make(*snap));
    std::lock_guard lk(mu_);
    for (std::size_t i = 0; i < Kept; ++i) {
      Entry& e = entries_[i];
      if (e.snap == snap) return e.text;  // another thread made it meanwhile
      if (!e.snap || snap->version >= e.snap->version) {
        for (std::size_t j = Kept - 1; j > i; --j) entries_[j] = std::move(entries_[j - 1]);
        e = {snap, fresh};
        break;
      }
    }
    return fresh;
  }

 private:
  struct Entry {
    std::shared_ptr<const runtime::Snapshot> snap;
    std::shared_ptr<const T> text;  // of snap
  };
  mutable std::mutex mu_;
  mutable std::array<Entry, Kept> entries_;  // guarded by mu_: the newest first
};

/// A history in the compact encoding: its frames, in order.
using FrameList = std::vector<std::shared_ptr<const std::string>>;

}  // namespace hstsim::http
