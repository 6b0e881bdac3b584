#pragma once
// The closed loop's right-hand side: plant (7)-(8)/(59), actuator bank (13)/(17) and the
// controller family of Theorems 1-5 with its adaptive laws, as one f(t, y) for RK4.
//
// Time model (engine/MODEL.md, "Time model"). The adaptive estimates are part of the RK4 state
// and the control law is evaluated in every stage, as in the paper's continuous-time theorems
// (SamplingKind::continuous, the default). sgn(z2) is evaluated per stage
// as well, with sgn(0) = 0; within a step it may flip, which is RK4's reading of the Filippov
// solution the paper refers to. With SamplingKind::zoh the control nu0 is computed once at the
// start of the step and held over the stages, as an onboard computer with period dt would do;
// the estimator ODEs still see every stage. In both cases everything discrete (mode, indicator
// configuration, active faults, active disturbance pieces) is held fixed within a step because
// steps land on every known switching instant (Simulation).

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "engine/core/effort_curve.hpp"
#include "engine/core/plugin_law.hpp"
#include "engine/core/rk4.hpp"
#include "engine/core/scenario.hpp"
#include "engine/core/segment.hpp"
#include "engine/core/sine_bank.hpp"
#include "engine/core/train_dynamics.hpp"

namespace hstsim {

/// Positions of the quantities inside the integrator's state vector. Only what can change within
/// a segment is integrated: x1, x2, the active mode's estimates, the failure estimates and the
/// bound estimates of the active disturbance pieces (inactive estimates have zero derivative).
struct StateLayout {
  static constexpr int x1 = 0, x2 = 1;
  // adaptive / fixed gain: a, b, c, vartheta, D, rho of the active mode
  static constexpr int est = 2;
  static constexpr int kModeEstimates = 6;
  static constexpr int rho_knu = est + kModeEstimates;
  static constexpr int xi = rho_knu + 1;
  // pid
  static constexpr int pid_integral = 2;
  // plugin, continuous form: its states
  static constexpr int plugin = 2;
  /// The largest layout: every xi coefficient and a bound estimate per active disturbance piece.
  static constexpr int kMaxSize = xi + kMaxXi + kMaxActiveDisturbances;
  int n_xi = 0;      // size of varpi (0 without failure compensation)
  int lambda = 0;    // first active lambda estimate
  int n_lambda = 0;  // number of active lambda estimates
  int size = 2;
};

/// The integrator's state: a fixed-size vector on the stack, so that RK4's vector operations
/// unroll and nothing allocates while stepping. Entries past StateLayout::size stay zero. Its
/// size follows from the limits validate() enforces (kMaxXi, kMaxActiveDisturbances), so a valid
/// scenario always fits.
inline constexpr int kStateCapacity = StateLayout::kMaxSize;
static_assert(kStateCapacity == 24, "x1, x2, 6 mode estimates, rho_knu, 7 xi, 8 lambda");
using StateVector = Eigen::Matrix<double, kStateCapacity, 1>;

/// Every time signal of a segment flattened into one table for the right-hand side: constants
/// folded per output quantity, sines as indices into the segment's SineBank, exp_rise terms with
/// their origin. One pass over the table fills all quantities of an instant.
class SignalTable {
 public:
  // Output quantities: varpi = [1, f_1(t), ...] from kVarpi on, its 1 a constant of the table.
  static constexpr int kDbar = 0, kFaultForce = 1, kDeltaB = 2, kDeltaC = 3, kVarpi = 4, kBasis = kVarpi + 1;
  static constexpr int kQuantities = kBasis + kMaxBasisSignals;

  void clear() {
    constant_.fill(0.0);
    constant_[kVarpi] = 1.0;
    sines_.clear();
    rises_.clear();
  }
  /// Adds scale * s(t, from) to quantity q.
  void add(int q, const Signal& s, double from, double scale, SineBank& bank);
  /// Fills out[0 .. kQuantities) at time t from the bank's sin values at t.
  void eval(double t, const double* sin_values, double* out) const {
    for (int q = 0; q < kQuantities; ++q) out[q] = constant_[q];
    for (const Sine& s : sines_) out[s.q] += s.amp * sin_values[s.index];
    for (const Rise& r : rises_) out[r.q] += r.amp * (1.0 - exp_decay(r.rate * (t - r.from)));
  }

 private:
  struct Sine {
    int q;
    int index;
    double amp;
  };
  struct Rise {
    int q;
    double amp, rate, from;
  };
  std::array<double, kQuantities> constant_{};
  std::vector<Sine> sines_;
  std::vector<Rise> rises_;
};

/// Time signals at one instant, shared by every stage that runs at that instant.
struct Exogenous {
  double t = 0.0;
  ReferencePoint ref;
  std::array<double, kRampedParams> chi{};  // indicators of a, b, c, vartheta, D in the active mode
  /// The segment's signals as SignalTable::eval writes them: in place, because copying them out
  /// right after its stores stalled on store-to-load forwarding (wide loads of narrow stores).
  std::array<double, SignalTable::kQuantities> signals{};
  double dbar() const { return signals[SignalTable::kDbar]; }               // m/s^2, per unit mass
  double fault_force() const { return signals[SignalTable::kFaultForce]; }  // N, not following the command
  double delta_b() const { return signals[SignalTable::kDeltaB]; }          // 1/s
  double delta_c() const { return signals[SignalTable::kDeltaC]; }          // 1/m
  const double* varpi() const { return &signals[SignalTable::kVarpi]; }     // [1, f_1(t), ...]
  PlantCoefficients plant{};  // the true coefficients with indicators and Delta b, Delta c applied
  // The plant's terms that do not depend on the state, formed once per instant rather than in
  // each of the stages that share it (the same operations on the same operands: the same bits).
  double other = 0.0;    // N, locked_force + fault_force: the force not following the command
  double m_other = 0.0;  // m/s^2, m other
  double drag0 = 0.0;    // m/s^2, a + g vartheta + curve - dbar: the resistance at x2 = 0
  double z2_ref = 0.0;  // m/s, xm' + r1 xm
  double w_ref = 0.0;   // m/s^2, (1 + r1 r2) xm + (r1 + r2) xm' + xm''
};

/// What one evaluation reports besides the derivative.
struct StageOutputs {
  double z1 = 0.0;   // m, (18): x1 - xm
  double z2 = 0.0;   // m/s, (19)
  double nu0 = 0.0;  // N, per-motor command
  double F = 0.0;    // N, total traction force (12)
};

class ClosedLoop {
 public:
  /// `model` and `controller` (the settings in effect, every gain resolved: see
  /// effective_controller()) must outlive the loop; after `controller` changes, call
  /// settings_changed().
  ClosedLoop(const Scenario& model, const ControllerSpec& controller, const DesignBounds& bounds);

  /// Rebinds to a new segment starting at t; `initial` holds theta(0) in this segment's layout
  /// (sigma-modification).
  void set_segment(const Segment* segment, const StateLayout& layout, const StateVector& initial, double t);
  /// Evaluates the time signals at t + h/2 and t_end once, before the RK4 stages that use them;
  /// `resync`: t_end is a grid point where the sinusoids are recomputed exactly.
  void prepare_step(double t, double t_end, bool resync);
  /// The controller settings or the designer bounds changed (a gain command).
  void settings_changed(const DesignBounds& bounds) {
    bounds_ = bounds;
    compute_constants();
  }
  const StateLayout& layout() const { return layout_; }

  /// dy = f(t, y), dy already of y's size. With `held_nu0` set, the control uses it instead of
  /// evaluating the law (zoh).
  void eval(double t, const StateVector& y, StateVector& dy, StageOutputs& out,
            const double* held_nu0 = nullptr);

  /// One RK4 step from t to t_end over the segment: y advances, k1 (= f(t, y) on entry) becomes
  /// f(t_end, y(t_end)) with its outputs in `out`. In this file so that eval inlines into it.
  void step(double t, double t_end, bool resync, StateVector& y, StateVector& k1, StageOutputs& out,
            Rk4Scratch<StateVector>& scratch);

  /// The per-motor command the law asks for at (t, y), before the actuators.
  double command(double t, const StateVector& y);

  /// Keeps the state of the time signals at the start of a step, and returns to it, so that the
  /// step can be repeated with another end time (a position crossing located inside it).
  void mark_step_start() {
    bank_.save(bank_mark_);
    plugin_mark_ = plugin_;
  }
  void rewind_to_mark() {
    bank_.restore(bank_mark_);
    plugin_ = plugin_mark_;
    invalidate_cache();
  }

  /// A plugin law's initial continuous states (size n_states), for the run's estimates.
  std::vector<double> plugin_initial_state() const;
  /// A plugin law's diagnostic channels at the step point (t, y) with the reference `ref` there,
  /// into out[0 .. n); returns n (0 for a law without them).
  int plugin_diagnostics(const ReferencePoint& ref, double t, const StateVector& y, double* out) const;
  /// Hands changed declared parameters to the plugin law's instance (PluginInstance::set_params);
  /// nothing for a built-in law.
  std::optional<Error> set_plugin_params(const ControllerSpec& before, const std::map<std::string, double>& changes) {
    if (!plugin_instance_ || changes.empty()) return std::nullopt;
    return plugin_instance_.set_params(before, changes);
  }
  /// Gives those parameters back their values in `c` (PluginInstance::restore_params).
  void restore_plugin_params(const ControllerSpec& c, const std::map<std::string, double>& changes) {
    if (plugin_instance_ && !changes.empty()) plugin_instance_.restore_params(c, changes);
  }
  /// The plugin law's name for messages ("" for a built-in law).
  const char* plugin_name() const { return k_.plugin && plugin_instance_.law()->name ? plugin_instance_.law()->name : ""; }

  /// The time signals at t, cached for the instants of the current step.
  const Exogenous& exogenous(double t);
  void invalidate_cache() { cache_[0].t = cache_[1].t = cache_[2].t = kNaNTime; }

  /// One motor's command nu0 (N) as it delivers it at speed v (m/s): clipped to the train's
  /// effort curves and max_motor_force (beyond the paper; identity by default).
  double clamp_command(double nu0, double v) const { return k_.clamp ? envelope_.clamp(nu0, v) : nu0; }
  /// +1 when nu0 is beyond the traction curve at speed v, -1 beyond the braking curve, else 0.
  /// Inline only the test of the paper's case (no limit): it runs after every step.
  int saturation(double nu0, double v) const {
    if (!k_.clamp) [[likely]]
      return 0;
    return limited_saturation(nu0, v);
  }
  const MotorEnvelope& envelope() const { return envelope_; }

 private:
  static constexpr double kNaNTime = -1.0e300;
  void compile_signals(double t);
  void compute_constants();
  /// The configuration flags eval_impl branches on; Fast = the paper's configuration, where
  /// they are constants and their branches fold away.
  struct Switches {
    bool pid, adaptive, sat, sigma, projection, clamp, windup, plugin;
    double lit;  // +1, or -1 with the printed signs
  };
  template <bool Fast>
  Switches switches() const;
  /// NXi, NLambda >= 0: the layout's n_xi and n_lambda as constants (fast path only), so that
  /// the loops over them unroll; -1: read from layout_.
  template <bool Fast, int NXi = -1, int NLambda = -1>
  void eval_impl(double t, const StateVector& y, StateVector& dy, StageOutputs& out, const double* held_nu0);
  /// UnitChi: every indicator is 1 (a segment without ramp), a constant the products fold.
  template <bool Fast, int NXi = -1, int NLambda = -1, bool UnitChi = false>
  void eval_at(const Exogenous& ex, const StateVector& y, StateVector& dy, StageOutputs& out, const double* held_nu0);
  /// step() on the fast path for one shape of the layout.
  template <int NXi, int NLambda, bool UnitChi = false>
  void fast_step(double t, double t_end, StateVector& y, StateVector& k1, StageOutputs& out,
                 Rk4Scratch<StateVector>& scratch);
  /// The indicators (6) at (t, x) and the true coefficients they scale, into ex.
  void set_indicators(Exogenous& ex, double t, double x) const;
  /// The law's output u (total force for Theorem 1 and PID, else per-motor command) as
  /// u = u_w w - u_rest (w: the bracket of (42)/(60); zero for PID).
  struct LawTerms {
    double u, u_w, u_rest, w;
  };
  LawTerms pid_law(const double* Y, double z1, double ev, double* d) const;
  /// A plugin law's output (its own form: per motor or total force) and, continuous, its states'
  /// derivatives into d; discrete, the command it holds.
  LawTerms plugin_law(const Exogenous& ex, const double* Y, double x1, double x2, double* d) const;
  /// The discrete law's call at step point t when one is due (t on its period's grid, not
  /// called there yet): its command held from t on and its next state.
  void sample_plugin(double t, const StateVector& y);
  /// The measurement and the reference at (ex, x1, x2) as the C ABI gives them.
  const hstsim_controller_input& plugin_input(const Exogenous& ex, double x1, double x2) const;
  /// What one call of a continuous plugin law needs, loaded once per step.
  struct PluginCall {
    decltype(hstsim_controller::derivatives) derivatives;
    void* self;
    hstsim_controller_input* in;  // the segment's fields set
  };
  void plugin_stage(const Exogenous& ex, const StateVector& y, StateVector& dy, StageOutputs& out,
                    const PluginCall& call) const;
  /// step() for a plugin law: the stages numbered for it, its discrete call at the step's end.
  void plugin_step(double t, double t_end, StateVector& y, StateVector& k1, StageOutputs& out,
                   Rk4Scratch<StateVector>& scratch);
  template <bool Fast, int NXi, int NLambda, bool UnitChi>
  LawTerms backstepping_law(const Switches& on, const Exogenous& ex, const double* Y, double x1, double x2, double z2,
                            double* d) const;
  double plant(const Switches& on, const Exogenous& ex, double x2, double nu0, const LawTerms& law, bool held,
               double* d) const;
  /// dtheta/dt of the adaptive laws (27)-(31), (37)/(61), (41), (44), (54) into d.
  template <bool Fast, int NXi, int NLambda, bool UnitChi>
  void adaptive_laws(const Switches& on, const Exogenous& ex, const double* Y, double z2, double x2, double x2sq,
                     double w, double nu_delta, double xi_varpi, double sw, double* d) const;
  /// Conditional integration against windup: zeroes in d the updates that push nu0 further
  /// beyond the effort curve at x2.
  // The curves out of line, so that the right-hand side's code stays small enough for GCC to
  // keep inlining it into step() (a table lookup inlined there cost the paper's case 5-9 %).
  [[gnu::noinline]] int limited_saturation(double nu0, double v) const;
  [[gnu::noinline]] double limited_clamp(double nu0, double v) const;
  [[gnu::noinline]] void freeze_windup(const Switches& on, const Exogenous& ex, const double* Y, double x2, double z2, double nu0,
                     const LawTerms& law, double* d) const;
  void compute_exogenous(double t, const double* sin_values, const double* cos_values, Exogenous& ex) const;

  const Scenario& sc_;
  const ControllerSpec& ctl_;
  DesignBounds bounds_;
  const Segment* seg_ = nullptr;
  StateLayout layout_;
  StateVector theta0_;
  /// The law's constants for this segment, resolved once (no division or lookup per stage).
  struct Constants {
    bool pid = false, adaptive = false, sat = false, unknown_bounds = false, failure_comp = false;
    bool damping = false, sigma = false, projection = false, clamp = false, windup = false;
    double r1 = 0, r2 = 0, c1 = 0, c2 = 0, inv_eps = 0, inv_rho0 = 0, nu_s = 0, k1 = 0, k2 = 0, out_scale = 1;
    double lit = 1, sigma_gain = 0;
    double g_u = 0;  // m k_cmd out_scale: x2' per unit of the law's output u (this segment)
    double kp = 0, ki = 0, kd = 0, inv_motors = 1;
    bool plugin = false, plugin_discrete = false;
    double plugin_period = 0;
    /// The adaptation gains Gamma, resolved.
    struct Gains {
      double a = 0, b = 0, c = 0, theta = 0, D = 0, rho = 0, xi = 0, rho_knu = 0, lambda = 0;
    } G;
  } k_;
  // The segment's signals, compiled.
  SineBank bank_;
  SignalTable signals_;
  int reference_sine_ = -1;  // bank index of sin(2 pi tau) in a transition
  bool any_ramp_ = false;
  bool position_ramp_ = false;  // a position mode still entering: chi is a function of the stage's x
  SineBank::Mark bank_mark_;
  bool fast_ = false;  // the configuration step() has a specialised right-hand side for
  // Slots 0, 1: t + h/2 and t_end of the current step; slot 2: any other time.
  std::array<Exogenous, 3> cache_;
  std::vector<double> scratch_s_, scratch_c_, half_s_, half_c_, end_s_, end_c_;
  MotorEnvelope envelope_;  // the train's effort curves and max_motor_force (last: off the hot members)
  // A plugin law: this run's instance, and what the C ABI gives it besides the measurement.
  PluginInstance plugin_instance_;
  struct PluginRun {
    int stage = 0;  // the RK4 stage being evaluated (0: a step point)
    // Discrete form: the command held, the law's state, the index of its next call.
    double held = 0.0;
    std::array<double, HSTSIM_CONTROLLER_MAX_STATES> state{};
    std::int64_t next_call = 0;
  } plugin_, plugin_mark_;
  // The law's input, its segment's fields set by set_segment(), and its derivatives function.
  mutable hstsim_controller_input plugin_in_{};
  decltype(hstsim_controller::derivatives) plugin_derivatives_ = nullptr;
};

}  // namespace hstsim
