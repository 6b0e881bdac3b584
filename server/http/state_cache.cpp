#include "server/http/state_cache.hpp"

#include "server/codec/api_codec.hpp"
#include "server/http/api_context.hpp"

namespace hstsim::http {

std::string StateCache::serialize(const runtime::Snapshot& snap, const LineSpec* line) {
  return json_response(200, codec::state_to_json(snap, line)).body;
}

std::shared_ptr<const std::optional<LineSpec>> StateCache::line_of(const runtime::Snapshot& snap) const {
  {
    std::lock_guard lk(mu_);
    if (line_ && line_key_ == snap.modes) return line_;
  }
  const Scenario sc = runner_->export_session();
  auto line = std::make_shared<const std::optional<LineSpec>>(sc.line);
  // The runner may have loaded another scenario since `snap`: keep the line only when the
  // scenario read has the snapshot's modes, else ask again with the next snapshot.
  bool same = snap.modes && snap.modes->size() == sc.modes.size();
  for (std::size_t i = 0; same && i < sc.modes.size(); ++i) same = (*snap.modes)[i].at_position == sc.modes[i].at_position;
  if (same) {
    std::lock_guard lk(mu_);
    line_key_ = snap.modes;
    line_ = line;
  }
  return line;
}

std::shared_ptr<const std::string> StateCache::body(const std::shared_ptr<const runtime::Snapshot>& snap) const {
  return memo_.get(snap, [this](const runtime::Snapshot& s) {
    if (!runner_) return serialize(s);
    const std::shared_ptr<const std::optional<LineSpec>> line = line_of(s);
    return serialize(s, *line ? &**line : nullptr);
  });
}

}  // namespace hstsim::http
