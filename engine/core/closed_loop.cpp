#include "engine/core/closed_loop.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "engine/core/signal.hpp"

#include "engine/core/train_dynamics.hpp"

namespace hstsim {

namespace {

/// sgn with sgn(0) = 0, kept in floating point: the integer round trip of (v > 0) - (v < 0)
/// costs ~10 cycles on the chain every stage; v == 0 is rare and predicted.
inline double sgn(double v) {
  const double s = std::copysign(1.0, v);
  return v == 0.0 ? 0.0 : s;
}

/// The switching function of the robust terms: sgn(z2) as printed, or sat(z2 / eps) with the
/// boundary layer eps (ControllerSpec::switching).
inline double switching(bool sat, double z2, double inv_eps) {
  return sat ? std::clamp(z2 * inv_eps, -1.0, 1.0) : sgn(z2);
}

/// Indicator k of the instant, or the constant 1 where every indicator is 1 (no ramp in the
/// segment): x * 1.0 is x exactly, so the products by it fold away without changing a bit.
template <bool UnitChi>
[[gnu::always_inline]] inline double chi(const Exogenous& ex, int k) {
  if constexpr (UnitChi) return 1.0;
  return ex.chi[k];
}

}  // namespace

ClosedLoop::ClosedLoop(const Scenario& model, const ControllerSpec& controller, const DesignBounds& bounds)
    : sc_(model),
      ctl_(controller),
      bounds_(bounds),
      plugin_instance_(controller.kind == ControllerKind::plugin ? PluginInstance(controller, model.train.motors, model.dt)
                                                                  : PluginInstance()) {
  envelope_ = MotorEnvelope(model.train.traction, model.train.braking, model.train.max_motor_force);
  if (plugin_instance_) {
    const hstsim_controller& law = *plugin_instance_.law();
    plugin_derivatives_ = law.derivatives;
    if (law.n_states > 0) law.initial_state(plugin_instance_.self(), plugin_.state.data());
  }
  invalidate_cache();
}

std::vector<double> ClosedLoop::plugin_initial_state() const {
  if (!plugin_instance_) return {};
  const int n = plugin_instance_.law()->n_states;
  return std::vector<double>(plugin_.state.begin(), plugin_.state.begin() + n);
}

void SignalTable::add(int q, const Signal& s, double from, double scale, SineBank& bank) {
  for (const SignalTerm& term : s.terms) {
    switch (term.kind) {
      case SignalTerm::Kind::constant: constant_[q] += scale * term.amp; break;
      case SignalTerm::Kind::sine: sines_.push_back({q, bank.add(term.omega, term.phase), scale * term.amp}); break;
      case SignalTerm::Kind::exp_rise: rises_.push_back({q, scale * term.amp, term.rate, from}); break;
    }
  }
}

void ClosedLoop::set_segment(const Segment* segment, const StateLayout& layout, const StateVector& initial, double t) {
  seg_ = segment;
  layout_ = layout;
  theta0_ = initial;
  compile_signals(t);
  compute_constants();
  invalidate_cache();
  // The active mode's switching instants, as a plugin law is told them.
  const std::vector<ModeSpec>& modes = sc_.modes;
  const std::size_t i = static_cast<std::size_t>(segment->mode);
  plugin_in_.dt = sc_.dt;
  plugin_in_.motors = sc_.train.motors;
  plugin_in_.mode = segment->mode;
  plugin_in_.mode_from = i < modes.size() && !modes[i].at_position ? modes[i].from : kNaN;
  plugin_in_.next_mode_from = i + 1 < modes.size() && !modes[i + 1].at_position ? modes[i + 1].from : kInf;
}

void ClosedLoop::compile_signals(double t) {
  const Segment& s = *seg_;
  any_ramp_ = false;
  for (double r : s.ramp) any_ramp_ |= r > 0.0;
  position_ramp_ = any_ramp_ && s.ramp_by_position;
  bank_.begin(t);
  bank_.set_nominal_step(sc_.dt);
  signals_.clear();
  for (const ActiveDisturbance& piece : s.disturbance) signals_.add(SignalTable::kDbar, *piece.signal, piece.from, s.m, bank_);
  for (const ActiveFaultForce& ff : s.fault_forces) {
    if (ff.force) signals_.add(SignalTable::kFaultForce, *ff.force, ff.from, 1.0, bank_);
    if (ff.unparam) signals_.add(SignalTable::kFaultForce, *ff.unparam, ff.from, 1.0, bank_);
  }
  for (int k = 1; k < layout_.n_xi; ++k)
    signals_.add(SignalTable::kBasis + k - 1, ctl_.basis[k - 1], 0.0, 1.0, bank_);
  signals_.add(SignalTable::kDeltaB, sc_.uncertainty.delta_b, 0.0, 1.0, bank_);
  signals_.add(SignalTable::kDeltaC, sc_.uncertainty.delta_c, 0.0, 1.0, bank_);
  reference_sine_ = -1;
  if (s.reference.duration > 0.0) {
    // sin(2 pi (t - t0) / T) as sin(omega t + phase).
    const double omega = 2.0 * M_PI / s.reference.duration;
    reference_sine_ = bank_.add(omega, -omega * s.reference.t_start);
  }
  const std::size_t n = bank_.size();
  for (auto* v : {&scratch_s_, &scratch_c_, &half_s_, &half_c_, &end_s_, &end_c_}) v->assign(n, 0.0);
}

// Inlined into compute_exogenous() (twice per step) and the stages of a position ramp.
[[gnu::always_inline]] inline void ClosedLoop::set_indicators(Exogenous& ex, double t, double x) const {
  const Segment& s = *seg_;
  // Indicators (6): 1 in the active mode, or the known ramp Psi while the parameter enters.
  if (any_ramp_ && !std::isnan(x)) {
    // The ramp's own formula also at stage states a rounding beyond its ends: smooth for RK4.
    for (int k = 0; k < kRampedParams; ++k) ex.chi[k] = s.indicator(k, t, x);
  } else {
    ex.chi.fill(1.0);
  }
  ex.plant = {s.m, s.a * ex.chi[0], s.b * ex.chi[1] + ex.delta_b(), s.c * ex.chi[2] + ex.delta_c(),
              kGravity * s.vartheta * ex.chi[3], kCurvature * s.D * ex.chi[4]};
  const PlantCoefficients& p = ex.plant;
  ex.other = s.locked_force + ex.fault_force();
  ex.m_other = p.m * ex.other;
  ex.drag0 = (p.a + p.g_vartheta + p.curve) - ex.dbar();
}

// Inlined into prepare_step(), twice: the two instants of a step then share their loads and
// loop overheads.
[[gnu::always_inline]] inline void ClosedLoop::compute_exogenous(double t, const double* sn, const double* cs,
                                                                  Exogenous& ex) const {
  const Segment& s = *seg_;
  ex.t = t;
  if (reference_sine_ >= 0) {
    ex.ref = ReferenceProfile::eval_transition(s.reference, t, sn[reference_sine_], cs[reference_sine_]);
  } else {
    ex.ref = ReferenceProfile::eval(s.reference, t);
  }
  signals_.eval(t, sn, ex.signals.data());
  ex.z2_ref = ex.ref.v + k_.r1 * ex.ref.x;
  ex.w_ref = k_.c1 * ex.ref.x + k_.c2 * ex.ref.v + ex.ref.a;
  // A ramp by position is a function of x: eval_impl sets it per stage (the cache holds the
  // entered value there, which no stage uses).
  set_indicators(ex, t, s.ramp_by_position ? kNaN : 0.0);
}

void ClosedLoop::prepare_step(double t, double t_end, bool resync) {
  assert(bank_.base_time() == t);
  bank_.advance(t_end, resync, half_s_.data(), half_c_.data(), end_s_.data(), end_c_.data());
  const double t_half = t + 0.5 * (t_end - t);  // exactly what rk4_step computes
  compute_exogenous(t_half, half_s_.data(), half_c_.data(), cache_[0]);
  compute_exogenous(t_end, end_s_.data(), end_c_.data(), cache_[1]);
}

const Exogenous& ClosedLoop::exogenous(double t) {
  if (cache_[1].t == t) return cache_[1];
  if (cache_[0].t == t) return cache_[0];
  if (cache_[2].t == t) return cache_[2];
  if (t == bank_.base_time()) {
    // After a rebuild: the state the last step ended with, so that an extra rebuild (a live
    // command) changes nothing.
    compute_exogenous(t, bank_.base_sin(), bank_.base_cos(), cache_[2]);
  } else {
    bank_.exact_at(t, scratch_s_.data(), scratch_c_.data());
    compute_exogenous(t, scratch_s_.data(), scratch_c_.data(), cache_[2]);
  }
  return cache_[2];
}

double ClosedLoop::command(double t, const StateVector& y) {
  StateVector dy = StateVector::Zero();
  StageOutputs out;
  eval(t, y, dy, out);
  return out.nu0;
}

void ClosedLoop::compute_constants() {
  const ControllerSpec& c = ctl_;
  Constants& k = k_;
  k.pid = c.kind == ControllerKind::pid;
  k.adaptive = c.kind == ControllerKind::adaptive;
  k.sat = c.switching == SwitchingKind::sat;
  k.unknown_bounds = c.unknown_disturbance_bounds;
  k.failure_comp = c.failure_compensation;
  k.damping = c.nonlinear_damping;
  k.sigma = c.sigma > 0.0;
  k.projection = c.projection.has_value();
  k.r1 = c.r1;
  k.r2 = c.r2;
  k.c1 = 1.0 + c.r1 * c.r2;
  k.c2 = c.r1 + c.r2;
  k.inv_eps = 1.0 / c.eps;
  k.inv_rho0 = 1.0 / bounds_.rho0;
  k.nu_s = c.failure_compensation && bounds_.delta0 > 0.0 ? bounds_.delta0 / bounds_.rho0_knu : 0.0;
  k.k1 = c.k1;
  k.k2 = c.k2;
  k.inv_motors = 1.0 / sc_.train.motors;
  k.out_scale = c.failure_compensation && !k.pid ? 1.0 : k.inv_motors;  // total force -> per motor
  k.lit = c.paper_signs ? -1.0 : 1.0;
  k.sigma_gain = c.sigma;
  k.clamp = envelope_.limited();
  k.windup = k.clamp && k.adaptive && c.anti_windup == AntiWindupKind::freeze;
  k.kp = c.kp;
  k.ki = c.ki;
  k.kd = c.kd;
  k.plugin = c.kind == ControllerKind::plugin;
  if (k.plugin) {
    const hstsim_controller& law = *plugin_instance_.law();
    k.plugin_discrete = law.form == HSTSIM_FORM_DISCRETE;
    k.plugin_period = plugin_period(c, sc_.dt);
    // The total force divided among the motors as for the pid.
    k.out_scale = law.command == HSTSIM_COMMAND_TOTAL_FORCE ? k.inv_motors : 1.0;
  }
  // seg_->m is the plant's m (set_indicators).
  k.g_u = seg_ ? seg_->m * seg_->k_cmd * k.out_scale : 0.0;
  const AdaptationGains& g = c.gains;
  assert(g.rho && g.xi && g.rho_knu);  // an effective_controller()
  k.G = {g.a, g.b, g.c, g.theta, g.D, g.rho.value_or(0.0), g.xi.value_or(0.0), g.rho_knu.value_or(0.0), g.lambda};
  fast_ = k.adaptive && !k.sat && !k.sigma && !k.projection && !k.clamp && !c.paper_signs &&
          c.sampling == SamplingKind::continuous && !position_ramp_;
}

void ClosedLoop::eval(double t, const StateVector& y, StateVector& dy, StageOutputs& out, const double* held_nu0) {
  if (k_.plugin) {
    plugin_.stage = 0;
    sample_plugin(t, y);
  }
  // The same code path as step()'s, so that a k1 recomputed after a rebuild equals the step's.
  if (fast_ && !held_nu0) return eval_impl<true>(t, y, dy, out, nullptr);
  eval_impl<false>(t, y, dy, out, held_nu0);
}

template <bool Fast>
[[gnu::always_inline]] inline ClosedLoop::Switches ClosedLoop::switches() const {
  if constexpr (Fast) return {false, true, false, false, false, false, false, false, 1.0};
  const Constants& K = k_;
  return {K.pid, K.adaptive, K.sat, K.sigma, K.projection, K.clamp, K.windup, K.plugin, K.lit};
}

// Inlined into step(). Fast = the paper's configurations (the adaptive law with sgn, the printed
// signs off, no sigma-modification, projection, actuator limit or zoh): those branches fold away.
template <bool Fast, int NXi, int NLambda>
[[gnu::always_inline]] inline void ClosedLoop::eval_impl(double t, const StateVector& y, StateVector& dy,
                                                          StageOutputs& out, const double* held_nu0) {
  if constexpr (!Fast) {
    if (position_ramp_) {
      // A position mode's ramp is a function of x, a state: the indicators at this stage's x,
      // for the plant and for the law (the controller measures x).
      Exogenous ex = exogenous(t);
      set_indicators(ex, t, y[StateLayout::x1]);
      return eval_at<Fast>(ex, y, dy, out, held_nu0);
    }
  }
  eval_at<Fast, NXi, NLambda>(exogenous(t), y, dy, out, held_nu0);
}

template <bool Fast, int NXi, int NLambda, bool UnitChi>
[[gnu::always_inline]] inline void ClosedLoop::eval_at(const Exogenous& ex, const StateVector& y, StateVector& dy,
                                                        StageOutputs& out, const double* held_nu0) {
  const Constants& K = k_;
  const Switches on = switches<Fast>();
  if constexpr (Fast) held_nu0 = nullptr;
  const StateLayout& L = layout_;
  const double* Y = y.data();
  double* d = dy.data();

  // Expressions are grouped so that the chain from (x1, x2) to x2' is short: RK4's stages are
  // sequential, so the step costs the latency of four such chains more than their flops.
  const double x1 = Y[L.x1];
  const double x2 = Y[L.x2];
  // Backstepping errors (18), (19), (21), (32), with the reference's part folded per instant:
  //   z2 = x2 + r1 x1 - (xm' + r1 xm),   eta + r2 z2 = c1 x1 + c2 x2 - (c1 xm + c2 xm' + xm''),
  // c1 = 1 + r1 r2, c2 = r1 + r2.
  const double z1 = x1 - ex.ref.x;
  const double z2 = (x2 + K.r1 * x1) - ex.z2_ref;
  const LawTerms law = on.pid      ? pid_law(Y, z1, x2 - ex.ref.v, d)
                       : on.plugin ? plugin_law(ex, Y, x1, x2, d)
                                   : backstepping_law<Fast, NXi, NLambda, UnitChi>(on, ex, Y, x1, x2, z2, d);
  const double nu0 = held_nu0 ? *held_nu0 : law.u * K.out_scale;
  out.F = plant(on, ex, x2, nu0, law, held_nu0 != nullptr, d);
  // Out of the fast path's code altogether: GCC then keeps eval_impl<true> inlined into step().
  if constexpr (!Fast) {
    if (on.windup) freeze_windup(on, ex, Y, x2, z2, nu0, law, d);
  }
  d[L.x1] = x2;
  out.z1 = z1;
  out.z2 = z2;
  out.nu0 = nu0;
}

// Baseline: PID on e = xm - x, total force spread over the n motors.
[[gnu::always_inline]] inline ClosedLoop::LawTerms ClosedLoop::pid_law(const double* Y, double z1, double ev,
                                                                         double* d) const {
  const Constants& K = k_;
  const double u = -(K.kp * z1 + K.kd * ev) + K.ki * Y[layout_.pid_integral];
  d[layout_.pid_integral] = -z1;
  return {u, 0.0, -u, 0.0};
}

namespace {

/// The instant's fields of a plugin law's input: what set_segment() has not set.
[[gnu::always_inline]] inline void set_instant(hstsim_controller_input& in, double t, const ReferencePoint& ref, double x1,
                                                double x2) {
  in.t = t;
  in.x = x1;
  in.v = x2;
  in.xm = ref.x;
  in.vm = ref.v;
  in.am = ref.a;
}

}  // namespace

const hstsim_controller_input& ClosedLoop::plugin_input(const Exogenous& ex, double x1, double x2) const {
  set_instant(plugin_in_, ex.t, ex.ref, x1, x2);
  plugin_in_.stage = plugin_.stage;
  return plugin_in_;
}

int ClosedLoop::plugin_diagnostics(const ReferencePoint& ref, double t, const StateVector& y, double* out) const {
  if (!plugin_instance_) return 0;
  const hstsim_controller& law = *plugin_instance_.law();
  if (law.n_diagnostics <= 0) return 0;
  // A copy: the law's input of the step in progress stays as it is.
  hstsim_controller_input in = plugin_in_;
  set_instant(in, t, ref, y[StateLayout::x1], y[StateLayout::x2]);
  in.stage = 0;
  const double* state = k_.plugin_discrete ? plugin_.state.data() : y.data() + StateLayout::plugin;
  law.diagnostics(plugin_instance_.self(), &in, state, out);
  return law.n_diagnostics;
}

// A user's law: its command in its own form (out_scale makes it per motor), as the pid's
// terms, so that the plant forms x2' with the same operations as for the pid.
ClosedLoop::LawTerms ClosedLoop::plugin_law(const Exogenous& ex, const double* Y, double x1, double x2, double* d) const {
  double u = plugin_.held;
  if (!k_.plugin_discrete) {
    u = plugin_derivatives_(plugin_instance_.self(), &plugin_input(ex, x1, x2), Y + StateLayout::plugin, d + StateLayout::plugin);
  }
  return {u, 0.0, -u, 0.0};
}

void ClosedLoop::sample_plugin(double t, const StateVector& y) {
  if (!k_.plugin_discrete) return;
  const double period = k_.plugin_period;
  // Step points land on every grid point, so on every multiple of the period; within this of
  // one is at it (Simulation's tolerance for two instants).
  const double tol = 1e-9 * sc_.dt;
  if (t < static_cast<double>(plugin_.next_call) * period - tol) return;
  plugin_.stage = 0;
  const hstsim_controller_input& in = plugin_input(exogenous(t), y[StateLayout::x1], y[StateLayout::x2]);
  plugin_instance_.law()->step(plugin_instance_.self(), &in, plugin_.state.data(), &plugin_.held);
  plugin_.next_call = static_cast<std::int64_t>(std::floor((t + tol) / period)) + 1;
}

// eval_at's operations for a continuous plugin law (its terms, plant(), the outputs), without
// its branches on the other laws: the call into the library already clobbers every vector
// register, so nothing more may sit on the chain from one stage to the next.
[[gnu::always_inline]] inline void ClosedLoop::plugin_stage(const Exogenous& ex, const StateVector& y, StateVector& dy,
                                                             StageOutputs& out, const PluginCall& call) const {
  const Constants& K = k_;
  const double* Y = y.data();
  double* d = dy.data();
  const double x1 = Y[StateLayout::x1];
  const double x2 = Y[StateLayout::x2];
  const double z1 = x1 - ex.ref.x;
  const double z2 = (x2 + K.r1 * x1) - ex.z2_ref;
  set_instant(*call.in, ex.t, ex.ref, x1, x2);
  const double u = call.derivatives(call.self, call.in, Y + StateLayout::plugin, d + StateLayout::plugin);
  const LawTerms law{u, 0.0, -u, 0.0};  // plugin_law's
  const double nu0 = law.u * K.out_scale;
  Switches on{};
  on.plugin = true;
  on.clamp = K.clamp;
  on.lit = K.lit;
  out.F = plant(on, ex, x2, nu0, law, false, d);
  d[StateLayout::x1] = x2;
  out.z1 = z1;
  out.z2 = z2;
  out.nu0 = nu0;
}

void ClosedLoop::plugin_step(double t, double t_end, StateVector& y, StateVector& k1, StageOutputs& out,
                             Rk4Scratch<StateVector>& scratch) {
  StageOutputs stage;
  int n = 0;
  if (!k_.plugin_discrete && !position_ramp_) {
    // The step's two instants looked up once (as fast_step does), the law's entry, instance
    // and input held in locals across the stages rather than reloaded through the members.
    const Exogenous& ex_half = exogenous(t + 0.5 * (t_end - t));  // exactly what rk4_step computes
    const Exogenous& ex_end = exogenous(t_end);
    const PluginCall call{plugin_derivatives_, plugin_instance_.self(), &plugin_in_};
    auto f = [&](double ts, const StateVector& ys, StateVector& dy) {
      plugin_in_.stage = ++n;
      plugin_stage(ts == t_end ? ex_end : ex_half, ys, dy, stage, call);
    };
    rk4_step(f, t, t_end, y, k1, scratch, layout_.size);
    plugin_.stage = plugin_in_.stage = 0;
    plugin_stage(ex_end, y, k1, out, call);
    return;
  }
  auto f = [&](double ts, const StateVector& ys, StateVector& dy) {
    plugin_.stage = ++n;
    eval_impl<false>(ts, ys, dy, stage, nullptr);
  };
  rk4_step(f, t, t_end, y, k1, scratch, layout_.size);
  plugin_.stage = 0;
  sample_plugin(t_end, y);
  eval_impl<false>(t_end, y, k1, out, nullptr);
}

// The law of Theorems 1-5 and, with `on.adaptive`, its adaptive laws.
template <bool Fast, int NXi, int NLambda, bool UnitChi>
[[gnu::always_inline]] inline ClosedLoop::LawTerms ClosedLoop::backstepping_law(const Switches& on, const Exogenous& ex,
                                                                                  const double* Y, double x1, double x2,
                                                                                  double z2, double* d) const {
  const Segment& s = *seg_;
  const Constants& K = k_;
  const StateLayout& L = layout_;
  const int n_xi = NXi >= 0 ? NXi : L.n_xi;
  const int n_lambda = NLambda >= 0 ? NLambda : L.n_lambda;
  const int lambda_at = NXi >= 0 ? StateLayout::xi + NXi : L.lambda;
  const double eta_r2z2 = (K.c1 * x1 + K.c2 * x2) - ex.w_ref;
  const double* est = Y + L.est;
  const double ah = est[0], bh = est[1], ch = est[2], vh = est[3], Dh = est[4], rho_h = est[5];
  const double x2sq = x2 * x2;
  // (33)
  const double zeta = (ah * chi<UnitChi>(ex, 0) + kGravity * vh * chi<UnitChi>(ex, 3) +
                       kCurvature * Dh * chi<UnitChi>(ex, 4) + bh * chi<UnitChi>(ex, 1) * x2) +
                      ch * chi<UnitChi>(ex, 2) * x2sq;
  const double sw = switching(on.sat, z2, K.inv_eps);
  // Bound on |dbar| of the active pieces: known (43)/(50), or estimated by (54)/(56).
  double lambda = s.lambda_known;
  if (K.unknown_bounds) {
    lambda = 0.0;
    for (int j = 0; j < n_lambda; ++j) lambda += Y[lambda_at + j];
  }
  // (62) nonlinear damping, Theorem 5.
  const double nu_delta = K.damping ? -(K.k1 * x2sq + K.k2 * x2sq * x2sq) * z2 : 0.0;
  const double w = (nu_delta + zeta) - eta_r2z2;
  double xi_varpi = 0.0;
  for (int k = 0; k < n_xi; ++k) xi_varpi += Y[L.xi + k] * ex.varpi()[k];
  // (35)/(43): the law; (42)/(48)/(55)/(60) add the failure terms: cancel the estimated failed
  // force and, (49), the bounded remainder.
  double robust = (lambda * K.inv_rho0 + K.nu_s) * sw;
  // xi_size(): n_xi > 0 exactly with failure compensation.
  if (NXi >= 0 ? NXi > 0 : K.failure_comp) robust += Y[StateLayout::rho_knu] * xi_varpi;
  if (on.adaptive) {
    adaptive_laws<Fast, NXi, NLambda, UnitChi>(on, ex, Y, z2, x2, x2sq, w, nu_delta, xi_varpi, sw, d);
  } else {
    for (int k = L.est; k < L.size; ++k) d[k] = 0.0;
  }
  // u = u_w w - u_rest, so that x2' can be formed as (g u_w) w - (g u_rest + drag), one multiply
  // shorter than g u - drag.
  return {rho_h * w - robust, rho_h, robust, w};
}

// Actuators (13)/(17): the motors that follow the command, the locked ones, the failed forces;
// then the plant (8)/(59) into d[x2], its resistance terms evaluated off the chain through nu0.
// Returns the total force F.
[[gnu::always_inline]] inline double ClosedLoop::plant(const Switches& on, const Exogenous& ex, double x2, double nu0,
                                                        const LawTerms& law, bool held, double* d) const {
  const Segment& s = *seg_;
  const Constants& K = k_;
  const PlantCoefficients& p = ex.plant;
  const double other = ex.other;
  const double drag = ex.drag0 + x2 * (p.b + p.c * x2);
  if (on.clamp || held) {
    // The effort curves at this stage's speed x2: the limit moves with the state within a step.
    const double F = s.k_cmd * (on.clamp ? limited_clamp(nu0, x2) : nu0) + other;
    d[layout_.x2] = p.m * F - drag;
    return F;
  }
  const double g = K.g_u;
  d[layout_.x2] = (g * law.u_w) * law.w - (g * law.u_rest + (drag - ex.m_other));
  return s.k_cmd * nu0 + other;
}

template <bool Fast, int NXi, int NLambda, bool UnitChi>
[[gnu::always_inline]] inline void ClosedLoop::adaptive_laws(const Switches& on, const Exogenous& ex, const double* Y,
                                                              double z2, double x2, double x2sq, double w,
                                                              double nu_delta, double xi_varpi, double sw,
                                                              double* d) const {
  const StateLayout& L = layout_;
  const Constants::Gains& G = k_.G;
  const int n_xi = NXi >= 0 ? NXi : L.n_xi;
  const int n_lambda = NLambda >= 0 ? NLambda : L.n_lambda;
  const int lambda_at = NXi >= 0 ? StateLayout::xi + NXi : L.lambda;
  // (27)-(31)
  d[L.est + 0] = -G.a * z2 * chi<UnitChi>(ex, 0);
  d[L.est + 1] = -G.b * z2 * chi<UnitChi>(ex, 1) * x2;
  d[L.est + 2] = -G.c * z2 * chi<UnitChi>(ex, 2) * x2sq;
  d[L.est + 3] = -G.theta * z2 * chi<UnitChi>(ex, 3) * kGravity;
  d[L.est + 4] = -kCurvature * G.D * z2 * chi<UnitChi>(ex, 4);
  // (37)/(61); the printed (61) has -nu_Delta in the bracket.
  d[L.est + 5] = -G.rho * z2 * (on.lit > 0 ? w : w - 2.0 * nu_delta);
  // (41), and (44), printed with a minus.
  d[StateLayout::rho_knu] = on.lit * G.rho_knu * z2 * xi_varpi;
  for (int k = 0; k < n_xi; ++k) d[L.xi + k] = G.xi * z2 * ex.varpi()[k];
  // (54), printed as -Gamma z2 sgn(z2), which drives the estimate negative.
  for (int j = 0; j < n_lambda; ++j) d[lambda_at + j] = on.lit * G.lambda * z2 * sw;
  if (on.sigma)
    for (int k = L.est; k < L.size; ++k) d[k] -= k_.sigma_gain * (Y[k] - theta0_[k]);
  if (on.projection) {
    // Keep rho estimates in their intervals: stop the update that would leave them.
    const ProjectionSpec& p = *ctl_.projection;
    const double r = Y[L.est + 5];
    if ((r <= p.rho_min && d[L.est + 5] < 0) || (r >= p.rho_max && d[L.est + 5] > 0)) d[L.est + 5] = 0.0;
    const double rk = Y[StateLayout::rho_knu];
    if ((rk <= p.rho_knu_min && d[StateLayout::rho_knu] < 0) || (rk >= p.rho_knu_max && d[StateLayout::rho_knu] > 0))
      d[StateLayout::rho_knu] = 0.0;
  }
}

int ClosedLoop::limited_saturation(double nu0, double v) const { return envelope_.saturation(nu0, v); }
double ClosedLoop::limited_clamp(double nu0, double v) const { return envelope_.clamp(nu0, v); }

// While nu0 is beyond a curve (s = +1 above traction, -1 below braking), an estimate theta_k whose
// update moves nu0 further out (s dnu0/dtheta_k theta_k' > 0) stands still; the others adapt as
// the law says. nu0 = u out_scale with out_scale > 0, so the sign of dnu0/dtheta is du/dtheta's:
// u = rho_h w - (lambda / rho0 + nu_s) sw - rho_knu_h xi_h^T varpi, w = nu_Delta + zeta - eta - r2 z2.
void ClosedLoop::freeze_windup(const Switches& on, const Exogenous& ex, const double* Y, double x2, double z2,
                               double nu0, const LawTerms& law, double* d) const {
  const int s = envelope_.saturation(nu0, x2);
  if (s == 0) return;
  const StateLayout& L = layout_;
  const Constants& K = k_;
  const double rho_h = Y[L.est + 5];
  std::array<double, kStateCapacity> du{};
  du[L.est + 0] = rho_h * ex.chi[0];                          // zeta through ah
  du[L.est + 1] = rho_h * ex.chi[1] * x2;                     // bh
  du[L.est + 2] = rho_h * ex.chi[2] * x2 * x2;                // ch
  du[L.est + 3] = rho_h * kGravity * ex.chi[3];               // vh
  du[L.est + 4] = rho_h * kCurvature * ex.chi[4];             // Dh
  du[L.est + 5] = law.w;                                      // rho_h
  double xi_varpi = 0.0;
  for (int k = 0; k < L.n_xi; ++k) {
    xi_varpi += Y[L.xi + k] * ex.varpi()[k];
    du[L.xi + k] = -Y[StateLayout::rho_knu] * ex.varpi()[k];
  }
  du[StateLayout::rho_knu] = K.failure_comp ? -xi_varpi : 0.0;
  const double sw = switching(on.sat, z2, K.inv_eps);
  for (int j = 0; j < L.n_lambda; ++j) du[L.lambda + j] = -sw * K.inv_rho0;
  for (int k = L.est; k < L.size; ++k)
    if (s * du[k] * d[k] > 0.0) d[k] = 0.0;
}

void ClosedLoop::step(double t, double t_end, bool resync, StateVector& y, StateVector& k1, StageOutputs& out,
                      Rk4Scratch<StateVector>& scratch) {
  prepare_step(t, t_end, resync);
  if (fast_) {
    // The paper's shapes: Theorem 1 (no xi), one basis signal, and that with one bound estimate.
    // Each also without a ramp, where every indicator is 1.
    const StateLayout& L = layout_;
    const bool unit = !any_ramp_;
    if (L.n_xi == 0 && L.n_lambda == 0)
      return unit ? fast_step<0, 0, true>(t, t_end, y, k1, out, scratch) : fast_step<0, 0>(t, t_end, y, k1, out, scratch);
    if (L.n_xi == 2 && L.n_lambda == 0)
      return unit ? fast_step<2, 0, true>(t, t_end, y, k1, out, scratch) : fast_step<2, 0>(t, t_end, y, k1, out, scratch);
    if (L.n_xi == 2 && L.n_lambda == 1)
      return unit ? fast_step<2, 1, true>(t, t_end, y, k1, out, scratch) : fast_step<2, 1>(t, t_end, y, k1, out, scratch);
    return fast_step<-1, -1>(t, t_end, y, k1, out, scratch);
  }
  if (k_.plugin) return plugin_step(t, t_end, y, k1, out, scratch);
  StageOutputs stage;
  const bool zoh = ctl_.sampling == SamplingKind::zoh;
  const double held = out.nu0;  // zoh: the command computed at the start of the step
  auto f = [&](double ts, const StateVector& ys, StateVector& dy) { eval_impl<false>(ts, ys, dy, stage, zoh ? &held : nullptr); };
  rk4_step(f, t, t_end, y, k1, scratch, layout_.size);
  eval_impl<false>(t_end, y, k1, out, nullptr);
}

template <int NXi, int NLambda, bool UnitChi>
void ClosedLoop::fast_step(double t, double t_end, StateVector& y, StateVector& k1, StageOutputs& out,
                           Rk4Scratch<StateVector>& scratch) {
  StageOutputs stage;
  if constexpr (NXi >= 0 && NLambda >= 0) {
    // The step's two instants looked up once, as eval_impl would at every stage (the fast path
    // has no ramp by position): no stage then calls out of line, and the loop's constants can
    // stay in registers across stages.
    const Exogenous& ex_half = exogenous(t + 0.5 * (t_end - t));  // exactly what rk4_step computes
    const Exogenous& ex_end = exogenous(t_end);
    auto f = [&](double ts, const StateVector& ys, StateVector& dy) __attribute__((always_inline)) {
      eval_at<true, NXi, NLambda, UnitChi>(ts == t_end ? ex_end : ex_half, ys, dy, stage, nullptr);
    };
    // The stages on local copies: the compiler then knows they alias nothing (the member state,
    // the caller's vectors), and keeps the chain from one stage to the next out of memory.
    // Only the layout's N entries are read or written: the rest stays untouched.
    constexpr int N = StateLayout::xi + NXi + NLambda;
    StateVector yl, k1l;
    Rk4Scratch<StateVector> sl;
    for (int i = 0; i < N; ++i) {
      yl[i] = y[i];
      k1l[i] = k1[i];
    }
    rk4_step<N>(f, t, t_end, yl, k1l, sl, N);
    eval_at<true, NXi, NLambda, UnitChi>(ex_end, yl, k1l, out, nullptr);
    for (int i = 0; i < N; ++i) {
      y[i] = yl[i];
      k1[i] = k1l[i];
    }
  } else {
    auto f = [&](double ts, const StateVector& ys, StateVector& dy) __attribute__((always_inline)) {
      eval_impl<true>(ts, ys, dy, stage, nullptr);
    };
    rk4_step(f, t, t_end, y, k1, scratch, layout_.size);
    eval_impl<true, NXi, NLambda>(t_end, y, k1, out, nullptr);
  }
}

}  // namespace hstsim
