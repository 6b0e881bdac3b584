#pragma once
// The live session's event log: the engine's events of every run plus the runner's own, each
// numbered, the newest `capacity` kept. Thread-safe: the stepping thread adds, readers anywhere
// ask for what came after the last event they saw.

#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/command.hpp"
#include "engine/core/error.hpp"
#include "engine/core/fault_spec.hpp"
#include "engine/core/simulation.hpp"

namespace hstsim::runtime {

/// Something that happened, for event logs: the engine's events plus the runner's own.
/// Besides its sentence, each carries the fields of its kind (server/INTERFACES.md, "Events");
/// the others keep their defaults.
/// The kinds of event the runner logs of its own, besides a simulation's (kSimEventKinds).
inline constexpr const char* kControlEvent = "control";
inline constexpr const char* kSpeedEvent = "speed";
inline constexpr const char* kScenarioEvent = "scenario";

/// Every kind an event log holds: a simulation's, then the runner's.
inline std::vector<std::string> event_kind_names() {
  std::vector<std::string> out = kSimEventKinds.list();
  for (const char* k : {kControlEvent, kSpeedEvent, kScenarioEvent}) out.emplace_back(k);
  return out;
}

struct RunnerEvent {
  std::uint64_t seq = 0;
  double t = 0.0;      // s simulated
  std::string kind;    // one of event_kind_names()
  std::string text;    // a sentence for a log
  int id = 0;          // fault events: the fault id; mode: the mode's index from 0
  int mode = 0;                               // mode: the mode, from 1
  std::string label;                          // mode: its mode_label()
  int motor = 0;                              // fault events: 1..n
  std::optional<FaultSpec::Kind> fault_kind;  // fault events
  double from = 0.0, to = kInf;               // fault events: the fault's interval [s]
  std::optional<GainUpdate> gains;            // gains: the update applied
  std::optional<Error> error;                 // command_error: why
  std::string reason;                         // diverged: why
  std::string action;                         // control: start, pause, step, reset
  std::uint64_t steps = 0;                    // control step: the steps taken
  std::optional<double> speed;                // speed: the factor; unset: as fast as it goes
  std::string scenario;                       // scenario: the name of the one loaded
  /// In a comparison, the run an event of one run is about (diverged, finished, gains,
  /// command_error, and mode for a mode by position); empty for what all runs share.
  std::string run;
};

class EventLog {
 public:
  explicit EventLog(std::size_t capacity) : capacity_(capacity) {}

  /// Numbers the events in order (their seq) and keeps them.
  void add(std::vector<RunnerEvent>& events);
  void add(RunnerEvent event);
  std::vector<RunnerEvent> since(std::uint64_t seq) const;
  /// The seq of the newest event; 0 before the first.
  std::uint64_t last_seq() const;

 private:
  const std::size_t capacity_;
  mutable std::mutex mu_;
  std::deque<RunnerEvent> events_;
  std::uint64_t seq_ = 0;
};

}  // namespace hstsim::runtime
