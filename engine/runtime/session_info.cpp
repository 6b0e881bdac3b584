#include "engine/runtime/session_info.hpp"

#include <algorithm>

#include "engine/core/mode_label.hpp"

namespace hstsim::runtime {

namespace {

const std::string kLoneRun;

Scenario with_log(Scenario s, const std::vector<ScheduledCommand>& log) {
  // The file's own schedule comes first at equal times, as the live run applied it first.
  s.schedule.insert(s.schedule.end(), log.begin(), log.end());
  std::stable_sort(s.schedule.begin(), s.schedule.end(), [](const ScheduledCommand& a, const ScheduledCommand& b) { return a.at < b.at; });
  if (!log.empty()) s.description = (s.description.empty() ? "" : s.description + " ") + "(live session export)";
  return s;
}

}  // namespace

const std::string& SessionInfo::name(std::size_t k) const { return compare.empty() ? kLoneRun : compare[k].name; }

const Scenario& SessionInfo::run_scenario(std::size_t k) const { return compare.empty() ? scenario : compare[k].scenario; }

std::optional<std::size_t> SessionInfo::find(std::string_view wanted) const {
  for (std::size_t k = 0; k < compare.size(); ++k)
    if (compare[k].name == wanted) return k;
  return std::nullopt;
}

std::vector<std::string> SessionInfo::names() const {
  std::vector<std::string> out;
  out.reserve(compare.size());
  for (const CompareRun& r : compare) out.push_back(r.name);
  return out;
}

std::shared_ptr<const SessionInfo> describe_session(LoadScenario load, std::uint64_t epoch) {
  auto info = std::make_shared<SessionInfo>();
  info->epoch = epoch;
  info->scenario = std::move(load.scenario);
  info->compare = std::move(load.compare);
  const Scenario& first = info->run_scenario(0);
  for (std::size_t i = 0; i < first.modes.size(); ++i) {
    const ModeSpec& m = first.modes[i];
    info->modes.push_back({m.at_position ? kNaN : m.from, m.at_position, mode_label(first, i)});
  }
  return info;
}

RecordedSession record_session(const std::shared_ptr<const SessionInfo>& info, const std::vector<ScheduledCommand>& log,
                               double t) {
  RecordedSession r{with_log(info->scenario, log), t, {}, info};
  for (const CompareRun& c : info->compare) r.compare.push_back({c.name, with_log(c.scenario, log)});
  return r;
}

}  // namespace hstsim::runtime
