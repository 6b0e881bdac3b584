#pragma once
// SessionInfo: what one load of a live session is (its runs' names and scenarios, its modes, its
// line), fixed until the next load and shared by everything made from it: the snapshots, the
// stream batches, the histories, the exports. A reader takes one and does all its work against
// it, so that nothing it answers can mix two loads; the epoch tells loads apart on the wire.
//
// A session is runs[0..N), N >= 1: one run is a session of one run whose name is "" (a
// comparison names each of its runs); run 0 is the one single-run readers show.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/scenario.hpp"
#include "engine/runtime/runner_command.hpp"

namespace hstsim::runtime {

/// A mode of the loaded scenario, as outputs name it.
struct ModeView {
  double from = 0.0;  // s; NaN for a mode that starts by position
  std::optional<double> at_position;  // m, a mode by position (ModeSpec::at_position)
  std::string label;  // mode_label()
};

struct SessionInfo {
  /// Increases with every load, from 1 for the session's first: two artifacts of the same epoch
  /// are of the same load.
  std::uint64_t epoch = 0;
  Scenario scenario;                // as loaded (LoadScenario::scenario; reset returns here)
  std::vector<CompareRun> compare;  // as loaded: a comparison's runs (empty: `scenario` alone)
  std::vector<ModeView> modes;      // of run 0's scenario

  std::size_t size() const { return compare.empty() ? 1 : compare.size(); }
  bool compared() const { return !compare.empty(); }
  /// Run k's name: "" for the one run of a session without a comparison.
  const std::string& name(std::size_t k) const;
  /// Run k's scenario as loaded (with its own controller in a comparison).
  const Scenario& run_scenario(std::size_t k) const;
  /// The run named `name`; nullopt when this session has no run of that name.
  std::optional<std::size_t> find(std::string_view name) const;
  /// A comparison's run names in order; empty without a comparison.
  std::vector<std::string> names() const;
};

/// The description of a load: the scenarios as given, their modes, the epoch.
std::shared_ptr<const SessionInfo> describe_session(LoadScenario load, std::uint64_t epoch);

/// A session as a scenario to replay: its scenario (and a comparison's runs), each with the
/// commands applied live in its schedule at the simulated time they took effect.
struct RecordedSession {
  Scenario scenario;
  double t = 0.0;                   // s: the furthest any run's history reaches
  std::vector<CompareRun> compare;  // a comparison's runs, each with the session's schedule
  std::shared_ptr<const SessionInfo> session;  // the load this is of
};

/// `info`'s scenarios with `log` (the commands applied since the load or reset) merged into
/// their schedules: the file's own entries first at equal times, as the live run applied them.
RecordedSession record_session(const std::shared_ptr<const SessionInfo>& info, const std::vector<ScheduledCommand>& log,
                               double t);

}  // namespace hstsim::runtime
