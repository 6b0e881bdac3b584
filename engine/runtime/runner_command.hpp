#pragma once
// What a live session can be asked to do: the engine's commands plus control of the run itself.
// Parsed from REST and WebSocket bodies by server/codec, applied by SimRunner at a step boundary.

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "engine/core/command.hpp"
#include "engine/core/enum_table.hpp"
#include "engine/core/scenario.hpp"

namespace hstsim::runtime {

/// How many integrator steps one step command may ask for.
inline constexpr int kMinStepsPerCommand = 1;
inline constexpr int kMaxStepsPerCommand = 10'000'000;

struct Control {
  enum class Action { start, pause, step, reset };
  static constexpr EnumNames<Action, 4> kActions{
      "action", {"start", "pause", "step", "reset"}, {Action::start, Action::pause, Action::step, Action::reset}};
  Action action = Action::start;
  std::uint64_t steps = 1;  // for step: how many integrator steps
};

/// The speed factors a session can be set to (simulated seconds per wall second).
inline constexpr int kMinSpeedFactor = 1;
inline constexpr int kMaxSpeedFactor = 1000;

/// Simulated seconds per wall second (kMinSpeedFactor..kMaxSpeedFactor), or as fast as possible.
struct Speed {
  double factor = 1.0;
  bool max = false;
};

/// One controller of a comparison: the scenario with that controller, run on its own copy of
/// the plant (server/INTERFACES.md, "Comparing controllers").
struct CompareRun {
  std::string name;   // [A-Za-z0-9_-]+, unique in its comparison
  Scenario scenario;  // the loaded scenario with only its controller changed
  bool operator==(const CompareRun&) const = default;
};

/// Replace the session's scenario (and reset it, paused). With `compare`, the session steps one
/// run per entry in lockstep, the first being the primary run every single-run reader sees;
/// `scenario` is then the scenario they share (its controller is the file's own, before the
/// entries changed it), kept for the session export.
struct LoadScenario {
  Scenario scenario;
  std::vector<CompareRun> compare;
};

using RunnerCommand = std::variant<Control, Speed, LoadScenario, Command>;

/// The answer to one command, given on the simulation thread.
struct CommandResult {
  bool ok = true;
  Error error;           // when !ok
  double t = 0.0;        // s, the simulated time the command was applied at
  int fault_id = 0;      // for InjectFault: the id it got
  std::uint64_t seq = 0; // the command's number in this runner's life
};

/// Called on the simulation thread once the command was applied or refused: must not block.
using Completion = std::function<void(const CommandResult&)>;

/// A fault whose `from` is this value starts when the simulation thread applies the command
/// (the handler's idea of "now" is already stale by then).
inline constexpr double kNow = std::numeric_limits<double>::quiet_NaN();

}  // namespace hstsim::runtime
