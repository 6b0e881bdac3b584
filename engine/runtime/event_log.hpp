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

namespace hstsim::runtime {

/// Something that happened, for event logs: the engine's events plus the runner's own.
/// Besides its sentence, each carries the fields of its kind (server/INTERFACES.md, "Events");
/// the others keep their defaults.
struct RunnerEvent {
  std::uint64_t seq = 0;
  double t = 0.0;      // s simulated
  std::string kind;    // mode, fault_start, fault_end, fault_injected, fault_repaired, gains,
                       // command_error, diverged, finished, control, speed, scenario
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
