#pragma once
// One simulation run, MuJoCo-style: the model (the Scenario, immutable once the run starts) and
// the run's data (time, state, estimates, every fault with its id, the controller settings as
// commands left them). It steps by fixed-step RK4 on a global grid t_k = k dt that also lands
// exactly on every known switching instant (mode starts, ramp ends, disturbance pieces, fault
// starts and ends, reference transitions, scheduled commands), on every output time, and on the
// instants, located inside the step, where the position reaches a position mode's start or ramp end.
// Deterministic: the same scenario and the same commands at the same step boundaries give a
// bit-identical trajectory. engine/DESIGN.md walks through the step loop.
//
// What only an observer needs (the Lyapunov function V2, the true xi) is not computed here: see
// LyapunovMonitor (lyapunov_monitor.hpp), which reads a Simulation.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "engine/core/closed_loop.hpp"
#include "engine/core/enum_table.hpp"
#include "engine/core/mode_regions.hpp"
#include "engine/core/reference_profile.hpp"
#include "engine/core/scenario.hpp"
#include "engine/core/segment.hpp"

namespace hstsim {

/// The outputs at one step point, available after every step.
struct StepPoint {
  double t = 0.0;    // s
  double x = 0.0;    // m, x1
  double v = 0.0;    // m/s, x2
  double xm = 0.0;   // m
  double vm = 0.0;   // m/s
  double e = 0.0;    // m, x1 - xm
  double ev = 0.0;   // m/s, x2 - xm'
  double z2 = 0.0;   // m/s
  double F = 0.0;    // N
  double nu0 = 0.0;  // N
  /// The motors that follow the command are at an effort curve: +1 traction, -1 braking, 0 not
  /// (always 0 without limits). A double like the rest, so that the struct has no padding.
  double saturated = 0.0;
};

/// Estimates of one mode (27)-(31), (37).
struct ModeEstimates {
  double a = 0, b = 0, c = 0, vartheta = 0, D = 0;  // same units as ModeSpec (vartheta = sin theta)
  double rho = 0;                                  // kg, estimate of 1/(m_i k_nu) (or of M, Theorem 1)
};

/// Every adaptive estimate of the run.
struct Estimates {
  std::vector<ModeEstimates> mode;  // per mode
  std::vector<double> lambda;       // m/s^2, per disturbance piece (Theorem 4)
  std::vector<double> xi;           // N, coefficients on [1, f_1, ...] (41)
  double rho_knu = 0.0;             // -, estimate of 1/k_nu (44)
  double pid_integral = 0.0;        // m s, PID baseline
  std::vector<double> plugin;       // a continuous plugin law's states
};

/// A rich sample: what the trace, the dashboard and the REST state show. `v2` and `xi_true` are an
/// observer's: Simulation::sample() leaves them NaN and empty, LyapunovMonitor::annotate() fills
/// them.
struct Sample {
  StepPoint p;
  double am = 0.0;                // m/s^2, xm''
  int mode = 0;                   // active mode index (0-based)
  double healthy_true = 0.0;      // -, k_nu: motors following the command (effectiveness-weighted)
  double healthy_est = 0.0;       // -, 1 / rho_knu estimate (NaN without failure compensation)
  ModeEstimates est;              // estimates of the active mode
  double rho_true = 0.0;          // kg, the true value the active rho estimate tracks
  double lambda = 0.0;            // m/s^2, the disturbance bound the law uses now
  std::vector<double> xi;         // N
  std::vector<double> xi_true;    // N (empty when the failure is outside the basis span)
  double v2 = kNaN;               // Lyapunov function (40)/(53) with true parameters; NaN if undefined
  double dbar = 0.0;              // m/s^2, true disturbance per unit mass
  std::vector<double> motor_force;  // N, per motor
};

/// The per-sample channels of a trace: what `hstsim run` writes to trace.csv and what a live
/// history keeps. Fixed size, filled without allocating. The xi channels come last, so that a run
/// with n = xi_size(controller) coefficients fills exactly the channels [0, xi0 + n).
struct LightSample {
  static constexpr int kMaxXi = hstsim::kMaxXi;
  static constexpr int kMaxDiagnostics = HSTSIM_CONTROLLER_MAX_DIAGNOSTICS;
  enum Channel {
    t, x, v, xm, vm, e, ev, F, nu0, z2, am, mode, healthy, healthy_est, rho_h, rho_true, lambda, v2, dbar,
    xi0, diag0 = xi0 + kMaxXi, kChannels = diag0 + kMaxDiagnostics
  };
  std::array<double, kChannels> c{};  // SI units as in Sample; mode 1-based; NaN where undefined
                                      // (V2: NaN until LyapunovMonitor::annotate() fills it)
  /// "t", "x", ..., "V2", "dbar", "xi0", "xi1", ..., "diag0", ... (a trace names the diagnostic
  /// channels after the law's declaration: TraceShape).
  static const char* name(int channel);
  /// How many channels a run with `xi` coefficients fills (the first ones), besides the plugin
  /// law's diagnostic channels diag0.. (TraceShape).
  static constexpr int channels(int xi) { return xi0 + xi; }
};

enum class RunState { running, finished, diverged };

struct SimStatus {
  RunState state = RunState::running;
  double t = 0.0;      // s, when it finished or diverged
  std::string reason;  // why it diverged
};

/// Something that happened at a step boundary, for event logs: a sentence, and the fields of its
/// kind for programs (the others keep their defaults).
struct SimEvent {
  enum class Kind { mode, fault_start, fault_end, gains, fault_injected, fault_repaired, command_error, diverged, finished };
  Kind kind = Kind::mode;
  double t = 0.0;    // s
  int id = 0;        // fault id or mode index
  std::string text;  // human-readable
  int motor = 0;                                         // fault events: the motor, 1..n
  FaultSpec::Kind fault_kind = FaultSpec::Kind::force;   // fault events
  double from = 0.0, to = kInf;                          // fault events: the fault's interval [s]
  GainUpdate gains;                                      // gains: the update applied
  std::optional<Error> error;                            // command_error: why, under schedule[i]
};

/// The kinds' names in event logs (the runner adds its own: runner_event_kinds()).
inline constexpr EnumNames<SimEvent::Kind, 9> kSimEventKinds{
    "event kind",
    {"mode", "fault_injected", "fault_start", "fault_end", "fault_repaired", "gains", "command_error", "diverged", "finished"},
    {SimEvent::Kind::mode, SimEvent::Kind::fault_injected, SimEvent::Kind::fault_start, SimEvent::Kind::fault_end,
     SimEvent::Kind::fault_repaired, SimEvent::Kind::gains, SimEvent::Kind::command_error, SimEvent::Kind::diverged,
     SimEvent::Kind::finished}};

/// The plugin parameters a run's law took through Simulation::offer_plugin_params(): the update
/// they came with, and the run's settings when offered, whose values a withdrawal gives back.
struct PluginParamsOffer {
  GainUpdate update;
  ControllerSpec before;
};

class Simulation {
 public:
  /// Precondition: validate(scenario) is empty (checked with assert in debug builds).
  explicit Simulation(Scenario scenario);
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// One step to the next grid point or switching instant. No-op once done().
  void step();
  /// Steps until done() or `max_steps` were taken; returns the number taken.
  std::uint64_t advance(std::uint64_t max_steps);

  bool done() const { return status_.state != RunState::running; }
  const SimStatus& status() const { return status_; }
  double time() const { return t_; }
  std::uint64_t steps() const { return steps_; }
  /// The step size of the step that led here (s).
  double last_step() const { return last_h_; }

  const StepPoint& point() const { return point_; }
  /// True right after a step (or construction) landed on the output grid j * output_every.
  bool at_output() const { return at_output_; }
  /// True right after a step (or construction) landed on the step grid k * dt (a switching
  /// instant between two grid points is not on it); grid_index() is that k.
  bool at_grid() const { return at_grid_; }
  std::int64_t grid_index() const { return k_; }
  Sample sample() const;
  /// The LightSample channels at the current point (no allocation).
  void light_sample(LightSample& out) const;

  /// Every estimate (a copy).
  Estimates estimates() const;
  /// The estimates of mode i (0-based) as they stand now, without copying the others.
  ModeEstimates mode_estimates(int i) const;
  /// xi estimate k (k < xi_size(controller())), rho_knu, and the bound estimate of disturbance
  /// piece j (Theorem 4), as they stand now.
  double xi_estimate(int k) const;
  double rho_knu_estimate() const;
  double lambda_estimate(int j) const;

  /// Applies a command at the current step boundary. A refused command changes nothing; its
  /// Error says why: invalid (a bad value), not_found (no fault with that id), conflict (the
  /// run's state forbids it: the run has ended, the fault already ended, the motor has a fault,
  /// the start is in the past). InjectFault with from == now takes effect at once.
  std::optional<Error> apply(const Command& command);
  /// A comparison's gain update in two phases, so that a plugin law's refusal in one run leaves
  /// every run as it was: each run first hands the update's plugin parameters to its law
  /// (offer_plugin_params(), which calls set_param and changes nothing else); when one refuses,
  /// those that took them get their values back (withdraw_plugin_params()); else each applies the
  /// update (apply(offer)), whose parameters its law then already has. The offer is the caller's
  /// to hold between the phases: the run keeps no note of it.
  std::variant<PluginParamsOffer, Error> offer_plugin_params(const GainUpdate& update);
  void withdraw_plugin_params(const PluginParamsOffer& offer);
  /// apply(offer.update), without handing its plugin parameters to the law again.
  std::optional<Error> apply(const PluginParamsOffer& offer);
  /// The id the next injected fault will get.
  int next_fault_id() const { return next_fault_id_; }

  /// True when motor j (0-based) follows the command now (healthy, or a loss of effectiveness
  /// above 0), and so saturates with it at an effort curve.
  bool motor_commanded(int j) const;

  /// The model: the scenario exactly as given to the constructor, never changed by the run.
  const Scenario& scenario() const { return sc_; }
  /// Every fault of the run, in the order of definition and injection: the scenario's (with the
  /// ids the run gave them and their unparam bounds resolved), then the injected ones; a repair
  /// shortens `to` (a pending fault repaired has to == from).
  const std::vector<FaultSpec>& faults() const { return faults_; }
  /// The controller settings in effect now: the scenario's with every gain resolved
  /// (effective_controller()), then as gain commands changed them.
  const ControllerSpec& controller() const { return controller_; }
  const DesignBounds& bounds() const { return bounds_; }

  /// What holds between the last switching instant and the next one; it changes only at a
  /// rebuild, and segment_serial() then increases (observers cache what they derive from it).
  const Segment& segment() const { return seg_; }
  std::uint64_t segment_serial() const { return segment_serial_; }

  /// Events since the last call.
  std::vector<SimEvent> take_events();

 private:
  void add_switching_instants();
  void init_estimates();
  void rebuild_segment();
  bool lock_captures_at(double te) const;
  void resolve_mode(double te);
  void resolve_disturbance(double te);
  void resolve_actuators(double te, bool first, const Segment* before, double nu0_before);
  void emit_switch_events();
  void pack();
  void unpack_into(Estimates& e) const;
  bool packed() const;
  void process_boundary(bool switching);
  void apply_schedule();
  void evaluate_k1();
  void update_point();
  void check_divergence();
  bool step_watching_position(double& t_end, bool resync);
  void add_breakpoint(double t);
  double motor_force(const Segment& seg, int motor0, double t, double nu0) const;
  double rho_true() const;
  SimEvent& emit(SimEvent::Kind kind, int id, std::string text);
  void emit_fault(SimEvent::Kind kind, const FaultSpec& fault, std::string text);
  /// `params_taken`: a gain update's plugin parameters are the law's already (an offer's).
  std::optional<Error> apply_checked(const Command& command, bool params_taken);
  std::optional<Error> apply_now(const Command& command, bool params_taken = false);
  std::optional<Error> inject(FaultSpec f);
  std::optional<Error> repair(int id);
  std::optional<Error> change_gains(const GainUpdate& update, bool params_taken);
  StateVector initial_compact(const StateLayout& layout) const;

  // The model.
  const Scenario sc_;
  const ReferenceProfile reference_;
  std::vector<double> mode_vartheta_;  // sin(theta) per mode
  const ModeRegions regions_;          // which mode is active where (time and position starts)

  // The run's settings: what commands change.
  ControllerSpec controller_;
  std::vector<FaultSpec> faults_;
  DesignBounds bounds_;
  ClosedLoop loop_;  // reads sc_, controller_ and seg_

  // Time and the switching instants ahead.
  double t_ = 0.0;
  std::int64_t k_ = 0;  // index of the last grid point passed
  std::vector<double> breakpoints_;  // sorted, unique; all > t_ from cursor on
  std::size_t bp_cursor_ = 0;
  std::int64_t out_j_ = 0;  // next output index
  std::size_t sched_cursor_ = 0;
  bool at_output_ = false;
  bool at_grid_ = true;  // the start, t = 0, is grid point 0
  double tol_ = 0.0;  // s, two instants closer than this are one
  std::uint64_t steps_ = 0;
  double last_h_ = 0.0;

  // State.
  Estimates est_;          // everything; the active part lives in y_ between boundaries
  Estimates est0_;         // theta(0) for sigma-modification
  Segment seg_;
  Segment prev_seg_;
  std::uint64_t segment_serial_ = 0;
  StateVector y_, k1_;
  StageOutputs out_;
  // The start of a step that watches the position, to repeat it up to a crossing.
  StateVector y_mark_, k1_mark_;
  StageOutputs out_mark_;
  Rk4Scratch<StateVector> scratch_;
  StepPoint point_;
  double am_ = 0.0;    // m/s^2, xm'' at the point
  double dbar_ = 0.0;  // m/s^2, the true disturbance per unit mass at the point
  std::vector<double> locked_value_;    // per fault, the lock-in-place force captured
  std::vector<char> locked_captured_;   // per fault
  std::vector<char> fault_was_active_;  // per fault, in the previous segment
  int prev_mode_ = -1;
  int next_fault_id_ = 1;
  SimStatus status_;
  std::vector<SimEvent> events_;
};

}  // namespace hstsim
