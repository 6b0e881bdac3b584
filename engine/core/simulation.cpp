#include "engine/core/simulation.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>

#include "engine/core/crossing_search.hpp"
#include "engine/core/failure_projection.hpp"
#include "engine/core/gain_rules.hpp"

namespace hstsim {

namespace {

std::string fmt_time(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", t);
  return buf;
}

std::vector<double> varthetas(const std::vector<ModeSpec>& modes) {
  std::vector<double> v;
  for (const ModeSpec& m : modes) v.push_back(mode_vartheta(m));
  return v;
}

}  // namespace

Simulation::Simulation(Scenario scenario)
    : sc_(std::move(scenario)),
      reference_(sc_.reference),
      mode_vartheta_(varthetas(sc_.modes)),
      regions_(sc_.modes),
      controller_(effective_controller(sc_)),
      faults_(sc_.faults),
      bounds_(design_bounds(sc_, controller_)),
      loop_(sc_, controller_, bounds_) {
  assert(validate(sc_).empty());
  // Two instants closer than this are one: far below dt, far above the rounding of t.
  tol_ = std::max(1e-9 * sc_.dt, 16.0 * sc_.duration * std::numeric_limits<double>::epsilon());

  for (FaultSpec& f : faults_) {
    f.id = take_fault_id(f.id, next_fault_id_);
    f.unparam_bound = f.unparam_limit();  // the run's faults hold every value resolved
  }
  locked_value_.assign(faults_.size(), 0.0);
  locked_captured_.assign(faults_.size(), 0);
  fault_was_active_.assign(faults_.size(), 0);
  add_switching_instants();

  y_.setZero();
  y_[StateLayout::x1] = sc_.initial.x;
  y_[StateLayout::x2] = sc_.initial.v;

  // A first segment with lock-in-place faults not yet captured (so that a lock at t = 0 captures
  // the command of the healthy configuration), then the estimates from the truth at t = 0.
  rebuild_segment();
  init_estimates();
  pack();
  evaluate_k1();
  process_boundary(true);
}

void Simulation::add_switching_instants() {
  for (const ModeSpec& m : sc_.modes) {
    if (m.at_position) continue;  // reached where the run gets there: step() locates it
    add_breakpoint(m.from);
    for (double r : m.ramp)
      if (r > 0) add_breakpoint(m.from + r);
  }
  for (const DisturbanceSpec& d : sc_.disturbance) {
    add_breakpoint(d.from);
    add_breakpoint(d.to);
  }
  for (const FaultSpec& f : faults_) {
    add_breakpoint(f.from);
    add_breakpoint(f.to);
  }
  for (double t : reference_.breakpoints()) add_breakpoint(t);
  for (const ScheduledCommand& s : sc_.schedule) add_breakpoint(s.at);
  add_breakpoint(sc_.duration);
}

void Simulation::add_breakpoint(double t) {
  if (!std::isfinite(t) || t <= t_ + tol_ || t > sc_.duration + tol_) return;
  auto it = std::lower_bound(breakpoints_.begin() + bp_cursor_, breakpoints_.end(), t);
  if (it != breakpoints_.end() && *it == t) return;
  breakpoints_.insert(it, t);
}

SimEvent& Simulation::emit(SimEvent::Kind kind, int id, std::string text) {
  SimEvent& e = events_.emplace_back();
  e.kind = kind;
  e.t = t_;
  e.id = id;
  e.text = std::move(text);
  return e;
}

void Simulation::emit_fault(SimEvent::Kind kind, const FaultSpec& f, std::string text) {
  SimEvent& e = emit(kind, f.id, std::move(text));
  e.motor = f.motor;
  e.fault_kind = f.kind;
  e.from = f.from;
  e.to = f.to;
}

std::vector<SimEvent> Simulation::take_events() {
  std::vector<SimEvent> out;
  out.swap(events_);
  return out;
}

void Simulation::init_estimates() {
  const double ratio = sc_.initial.estimate_ratio;
  const ControllerSpec& c = controller_;
  // The command's effective gain at t = 0 (k_nu, or k_nu / n for the total-force law).
  const double g_u = seg_.command_gain(c, sc_.train.motors);
  est_.mode.clear();
  for (std::size_t i = 0; i < sc_.modes.size(); ++i) {
    const ModeSpec& m = sc_.modes[i];
    ModeEstimates e;
    e.a = ratio * m.a;
    e.b = ratio * m.b;
    e.c = ratio * m.c;
    e.vartheta = ratio * mode_vartheta_[i];
    e.D = ratio * m.D;
    e.rho = ratio * mode_mass(m, sc_.train) / std::max(g_u, 1e-12);
    est_.mode.push_back(e);
  }
  est_.lambda.clear();
  for (const DisturbanceSpec& d : sc_.disturbance)
    est_.lambda.push_back(ratio * d.signal.bound() / mode_mass_at(sc_, d.from));  // the mode the piece starts in
  // A fraction of the failed force of t = 0 on the basis (zero when there is none).
  const int n_xi = xi_size(c);
  est_.xi.assign(n_xi, 0.0);
  if (const FailedForceFit fit = fit_failed_force(c, seg_, t_); fit.representable)
    for (int k = 0; k < n_xi; ++k) est_.xi[k] = ratio * fit.xi[k];
  est_.rho_knu = c.failure_compensation ? ratio / std::max(seg_.k_cmd, 1e-12) : 0.0;
  est_.pid_integral = 0.0;
  est_.plugin = loop_.plugin_initial_state();
  est0_ = est_;
}

// The configuration for the interval that starts at t_: mode, disturbance pieces, actuators.
void Simulation::rebuild_segment() {
  const double te = t_ + tol_;
  const bool first = prev_mode_ < 0;
  // A lock-in-place fault freezes what its motor delivered just before: the previous segment's
  // output at t_ (the healthy command for the very first segment).
  const double nu0_before = !first && lock_captures_at(te) ? loop_.command(t_, y_) : 0.0;
  const bool segment_exists = seg_.motor_fault.size() == static_cast<std::size_t>(sc_.train.motors);
  if (segment_exists) prev_seg_ = seg_;
  seg_.t_begin = t_;
  ++segment_serial_;
  resolve_mode(te);
  resolve_disturbance(te);
  resolve_actuators(te, first, segment_exists ? &prev_seg_ : nullptr, nu0_before);
  if (first) {
    prev_mode_ = seg_.mode;
    return;
  }
  emit_switch_events();
}

bool Simulation::lock_captures_at(double te) const {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (f.kind == FaultSpec::Kind::lock_in_place && !locked_captured_[i] && f.from <= te && te < f.to) return true;
  }
  return false;
}

void Simulation::resolve_mode(double te) {
  Segment& s = seg_;
  // The position as it stands: after a crossing, step() has landed on the side crossed to.
  const double x = y_[StateLayout::x1];
  const std::size_t mi = static_cast<std::size_t>(regions_.active(te, x));
  const ModeSpec& mode = sc_.modes[mi];
  s.mode = static_cast<int>(mi);
  s.m = 1.0 / mode_mass(mode, sc_.train);
  s.a = mode.a;
  s.b = mode.b;
  s.c = mode.c;
  s.vartheta = mode_vartheta_[mi];
  s.D = mode.D;
  s.mode_from = mode.from;
  s.ramp_by_position = mode.at_position.has_value();
  s.mode_at = mode.at_position.value_or(0.0);
  for (int k = 0; k < kRampedParams; ++k) {
    const double r = mode.ramp[k];
    const bool entering = s.ramp_by_position ? regions_.ramping(static_cast<int>(mi), k, x) : te < mode.from + r;
    s.ramp[k] = (r > 0 && entering) ? r : 0.0;
  }
  const ModeRegions::Window w = regions_.window(te, x);
  s.x_lo = w.lo;
  s.x_hi = w.hi;
  s.reference = reference_.piece_at(te);
}

void Simulation::resolve_disturbance(double te) {
  Segment& s = seg_;
  s.disturbance.clear();
  s.lambda_index.clear();
  s.lambda_known = 0.0;
  for (std::size_t j = 0; j < sc_.disturbance.size(); ++j) {
    const DisturbanceSpec& d = sc_.disturbance[j];
    if (!(d.from <= te && te < d.to)) continue;
    s.disturbance.push_back({&d.signal, d.from});
    s.lambda_index.push_back(static_cast<int>(j));
    if (d.bound) s.lambda_known += *d.bound * s.m;
  }
}

// `before`: the previous segment (null for the first), whose output at t_ a lock captures.
void Simulation::resolve_actuators(double te, bool first, const Segment* before, double nu0_before) {
  Segment& s = seg_;
  const int n = sc_.train.motors;
  s.motor_fault.assign(n, -1);
  s.fault_forces.clear();
  s.locked_force = 0.0;
  double k_cmd = 0.0;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    if (!(f.from <= te && te < f.to)) continue;
    if (f.kind == FaultSpec::Kind::lock_in_place && !locked_captured_[i]) {
      if (first) continue;  // healthy until the first real segment captures it
      locked_value_[i] = before ? motor_force(*before, f.motor - 1, t_, nu0_before) : 0.0;
      locked_captured_[i] = 1;
    }
    s.motor_fault[f.motor - 1] = static_cast<int>(i);
    const Signal* unparam = f.unparam.empty() ? nullptr : &f.unparam;
    switch (f.kind) {
      case FaultSpec::Kind::force: s.fault_forces.push_back({&f.force, unparam, f.from}); break;
      case FaultSpec::Kind::effectiveness:
        k_cmd += f.effectiveness;
        if (unparam) s.fault_forces.push_back({nullptr, unparam, f.from});
        break;
      case FaultSpec::Kind::lock_in_place:
        s.locked_force += locked_value_[i];
        if (unparam) s.fault_forces.push_back({nullptr, unparam, f.from});
        break;
    }
  }
  for (int j = 0; j < n; ++j)
    if (s.motor_fault[j] < 0) k_cmd += 1.0;
  s.k_cmd = k_cmd;
}

void Simulation::emit_switch_events() {
  const Segment& s = seg_;
  if (s.mode != prev_mode_) {
    const ModeSpec& m = sc_.modes[s.mode];
    // Started by its own time, or reached by position (its start crossed, or a later position
    // mode's start crossed back).
    const bool by_time = !m.at_position && std::abs(m.from - t_) <= tol_;
    emit(SimEvent::Kind::mode, s.mode,
         "mode " + std::to_string(s.mode + 1) +
             (by_time ? " from t = " + fmt_time(m.from) + " s" : " at x = " + fmt_time(y_[StateLayout::x1]) + " m"));
    prev_mode_ = s.mode;
  }
  fault_was_active_.resize(faults_.size(), 0);
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const FaultSpec& f = faults_[i];
    const bool active = s.motor_fault[f.motor - 1] == static_cast<int>(i);
    if (active && !fault_was_active_[i])
      emit_fault(SimEvent::Kind::fault_start, f,
                 "fault " + std::to_string(f.id) + " (" + fault_kind_name(f.kind) + ") on motor " + std::to_string(f.motor) + " starts");
    if (!active && fault_was_active_[i])
      emit_fault(SimEvent::Kind::fault_end, f, "fault " + std::to_string(f.id) + " on motor " + std::to_string(f.motor) + " ends");
    fault_was_active_[i] = active;
  }
}

// At the current state: the effort curves at the current speed.
double Simulation::motor_force(const Segment& seg, int motor0, double t, double nu0) const {
  const int i = seg.motor_fault[motor0];
  const double v = y_[StateLayout::x2];
  if (i < 0) return loop_.clamp_command(nu0, v);
  const FaultSpec& f = faults_[i];
  const double u = f.unparam.empty() ? 0.0 : f.unparam(t, f.from);
  switch (f.kind) {
    case FaultSpec::Kind::force: return f.force(t, f.from) + u;
    case FaultSpec::Kind::effectiveness: return f.effectiveness * loop_.clamp_command(nu0, v) + u;
    case FaultSpec::Kind::lock_in_place: return locked_value_[i] + u;
  }
  return 0.0;
}

bool Simulation::motor_commanded(int j) const {
  const int i = seg_.motor_fault[j];
  return i < 0 || (faults_[i].kind == FaultSpec::Kind::effectiveness && faults_[i].effectiveness > 0.0);
}

StateVector Simulation::initial_compact(const StateLayout& L) const {
  StateVector v = StateVector::Zero();
  if (!backstepping(controller_.kind)) return v;
  const ModeEstimates& m = est0_.mode[seg_.mode];
  v.segment(L.est, StateLayout::kModeEstimates) << m.a, m.b, m.c, m.vartheta, m.D, m.rho;
  v[StateLayout::rho_knu] = est0_.rho_knu;
  for (int k = 0; k < L.n_xi; ++k) v[L.xi + k] = est0_.xi[k];
  for (int j = 0; j < L.n_lambda; ++j) v[L.lambda + j] = est0_.lambda[seg_.lambda_index[j]];
  return v;
}

// The active estimates into the integrator's state, in the segment's layout. Its size is at most
// kStateCapacity by construction: validate() bounds the basis (kMaxXi) and the overlapping
// disturbance pieces (kMaxActiveDisturbances).
void Simulation::pack() {
  const double x1 = y_[StateLayout::x1];
  const double x2 = y_[StateLayout::x2];
  const ControllerSpec& c = controller_;
  StateLayout L;
  y_.setZero();
  if (c.kind == ControllerKind::pid) {
    L.size = 3;
    y_[StateLayout::pid_integral] = est_.pid_integral;
  } else if (c.kind == ControllerKind::plugin) {
    // A discrete law's state is the loop's: est_.plugin is empty then.
    L.size = StateLayout::plugin + static_cast<int>(est_.plugin.size());
    for (std::size_t i = 0; i < est_.plugin.size(); ++i) y_[StateLayout::plugin + i] = est_.plugin[i];
  } else {
    L.n_xi = xi_size(c);
    L.lambda = StateLayout::xi + L.n_xi;
    L.n_lambda = c.unknown_disturbance_bounds ? static_cast<int>(seg_.lambda_index.size()) : 0;
    L.size = L.lambda + L.n_lambda;
    const ModeEstimates& m = est_.mode[seg_.mode];
    y_.segment(L.est, StateLayout::kModeEstimates) << m.a, m.b, m.c, m.vartheta, m.D, m.rho;
    y_[StateLayout::rho_knu] = est_.rho_knu;
    for (int k = 0; k < L.n_xi; ++k) y_[L.xi + k] = est_.xi[k];
    for (int j = 0; j < L.n_lambda; ++j) y_[L.lambda + j] = est_.lambda[seg_.lambda_index[j]];
  }
  y_[StateLayout::x1] = x1;
  y_[StateLayout::x2] = x2;
  // Entries past the layout's size must stay zero in every vector RK4 combines.
  k1_.setZero();
  scratch_.k2.setZero();
  scratch_.k3.setZero();
  scratch_.k4.setZero();
  scratch_.tmp.setZero();
  // theta(0) in the new layout, for sigma-modification.
  loop_.set_segment(&seg_, L, initial_compact(L), t_);
}

bool Simulation::packed() const {
  return !backstepping(controller_.kind) || loop_.layout().size > 2;
}

void Simulation::unpack_into(Estimates& e) const {
  const StateLayout& L = loop_.layout();
  if (!packed()) return;
  if (controller_.kind == ControllerKind::pid) {
    e.pid_integral = y_[StateLayout::pid_integral];
    return;
  }
  if (controller_.kind == ControllerKind::plugin) {
    for (std::size_t i = 0; i < e.plugin.size(); ++i) e.plugin[i] = y_[StateLayout::plugin + i];
    return;
  }
  e.mode[seg_.mode] = mode_estimates(seg_.mode);
  e.rho_knu = y_[StateLayout::rho_knu];
  for (int k = 0; k < L.n_xi; ++k) e.xi[k] = y_[L.xi + k];
  for (int j = 0; j < L.n_lambda; ++j) e.lambda[seg_.lambda_index[j]] = y_[L.lambda + j];
}

Estimates Simulation::estimates() const {
  Estimates e = est_;
  unpack_into(e);
  return e;
}

ModeEstimates Simulation::mode_estimates(int i) const {
  if (i != seg_.mode || !backstepping(controller_.kind) || !packed()) return est_.mode[i];
  const double* y = y_.data() + StateLayout::est;
  return {y[0], y[1], y[2], y[3], y[4], y[5]};
}

double Simulation::xi_estimate(int k) const {
  const StateLayout& L = loop_.layout();
  return k < L.n_xi ? y_[L.xi + k] : est_.xi[k];
}

double Simulation::rho_knu_estimate() const {
  return !backstepping(controller_.kind) || !packed() ? est_.rho_knu : y_[StateLayout::rho_knu];
}

double Simulation::lambda_estimate(int j) const {
  const StateLayout& L = loop_.layout();
  for (int slot = 0; slot < L.n_lambda; ++slot)
    if (seg_.lambda_index[slot] == j) return y_[L.lambda + slot];
  return est_.lambda[j];
}

void Simulation::evaluate_k1() {
  loop_.eval(t_, y_, k1_, out_);
  update_point();
}

void Simulation::update_point() {
  const Exogenous& ex = loop_.exogenous(t_);
  point_.t = t_;
  point_.x = y_[StateLayout::x1];
  point_.v = y_[StateLayout::x2];
  point_.xm = ex.ref.x;
  point_.vm = ex.ref.v;
  point_.e = out_.z1;
  point_.ev = point_.v - ex.ref.v;
  point_.z2 = out_.z2;
  point_.F = out_.F;
  point_.nu0 = out_.nu0;
  point_.saturated = loop_.saturation(out_.nu0, point_.v);
  am_ = ex.ref.a;
  dbar_ = ex.dbar();
}

void Simulation::process_boundary(bool switching) {
  at_output_ = false;
  const double t_out = static_cast<double>(out_j_) * sc_.output_every;
  if (std::abs(t_ - t_out) <= tol_) {
    at_output_ = true;
    ++out_j_;
  }
  if (switching) {
    while (bp_cursor_ < breakpoints_.size() && breakpoints_[bp_cursor_] <= t_ + tol_) ++bp_cursor_;
    unpack_into(est_);
    rebuild_segment();
    pack();
    evaluate_k1();
    apply_schedule();
  } else {
    update_point();  // k1 and its outputs came with the step
  }
  check_divergence();
  if (status_.state == RunState::running && t_ >= sc_.duration - tol_) {
    status_ = {RunState::finished, t_, ""};
    emit(SimEvent::Kind::finished, 0, "finished at t = " + fmt_time(t_) + " s");
  }
}

// The scenario's commands due now; one that the run's state refuses is an event, and the run
// goes on.
void Simulation::apply_schedule() {
  while (sched_cursor_ < sc_.schedule.size() && sc_.schedule[sched_cursor_].at <= t_ + tol_) {
    if (auto err = apply_now(sc_.schedule[sched_cursor_].command)) {
      Error e = under(index_path("schedule", sched_cursor_), std::move(*err));
      emit(SimEvent::Kind::command_error, 0, to_string(e)).error = std::move(e);
    }
    ++sched_cursor_;
  }
}

void Simulation::check_divergence() {
  if (status_.state != RunState::running) return;
  // Every state entry feeds x2' and F within one evaluation, so a NaN or inf anywhere shows here.
  const bool finite = std::isfinite(out_.F + y_[StateLayout::x1] + y_[StateLayout::x2] + k1_[StateLayout::x2]) &&
                      std::isfinite(out_.nu0);
  // The test of every step, before any string is made.
  if (finite && !(std::abs(point_.e) > sc_.limits.max_abs_e) && !(std::abs(point_.v) > sc_.limits.max_abs_v))
    [[likely]] return;
  std::string reason;
  if (!finite) {
    reason = controller_.kind == ControllerKind::plugin
                 ? std::string("non-finite command or state of the plugin law \"") + loop_.plugin_name() + "\""
                 : "non-finite state or control";
  } else if (std::abs(point_.e) > sc_.limits.max_abs_e) {
    reason = "|e| = " + fmt_time(std::abs(point_.e)) + " m exceeds limits.max_abs_e";
  } else if (std::abs(point_.v) > sc_.limits.max_abs_v) {
    reason = "|v| = " + fmt_time(std::abs(point_.v)) + " m/s exceeds limits.max_abs_v";
  }
  if (reason.empty()) return;
  status_ = {RunState::diverged, t_, reason};
  emit(SimEvent::Kind::diverged, 0, "diverged at t = " + fmt_time(t_) + " s: " + reason);
}

void Simulation::step() {
  if (done()) return;
  const double t_grid = static_cast<double>(k_ + 1) * sc_.dt;
  const double t_bp = bp_cursor_ < breakpoints_.size() ? breakpoints_[bp_cursor_] : kInf;
  const double t_out = static_cast<double>(out_j_) * sc_.output_every;
  const double t_min = std::min({t_grid, t_bp, t_out});
  // Instants within tol of each other are one; a switching instant keeps its exact value.
  const bool hit_bp = t_bp <= t_min + tol_;
  const bool hit_grid = t_grid <= t_min + tol_;
  double t_next = hit_bp ? t_bp : (hit_grid ? t_grid : t_out);
  if (hit_grid) ++k_;
  at_grid_ = hit_grid;

  const bool resync = hit_grid && k_ % SineBank::kResyncSteps == 0;
  bool crossed = false;
  if (seg_.watches_position()) {
    double t_end = t_next;
    crossed = step_watching_position(t_end, resync);
    if (t_end < t_next) {  // landed on a crossing before the grid point: the grid resumes after it
      if (hit_grid) --k_;
      at_grid_ = false;
      t_next = t_end;
    }
  } else {
    loop_.step(t_, t_next, resync, y_, k1_, out_, scratch_);
  }
  last_h_ = t_next - t_;
  t_ = t_next;
  ++steps_;

  if (const auto& p = controller_.projection; p && controller_.kind == ControllerKind::adaptive) {
    const StateLayout& L = loop_.layout();
    y_[L.est + 5] = std::clamp(y_[L.est + 5], p->rho_min, p->rho_max);
    y_[StateLayout::rho_knu] = std::clamp(y_[StateLayout::rho_knu], p->rho_knu_min, p->rho_knu_max);
  }
  process_boundary(hit_bp || crossed);
}

// One step to t_end, watching the segment's positions [x_lo, x_hi): if it ends outside them, the
// instant the position leaves is located by repeating the step from its start with shorter
// ends (crossing_search.hpp) and the step ends there instead, on the side crossed to, so that
// no step straddles the switch. Returns whether a boundary was crossed; t_end is where it ended.
bool Simulation::step_watching_position(double& t_end, bool resync) {
  const double t_next = t_end;
  y_mark_ = y_;
  k1_mark_ = k1_;
  out_mark_ = out_;
  loop_.mark_step_start();
  loop_.step(t_, t_next, resync, y_, k1_, out_, scratch_);
  const double x_start = y_mark_[StateLayout::x1], x_end = y_[StateLayout::x1];
  const bool up = x_end >= seg_.x_hi;
  if (!up && !(x_end < seg_.x_lo)) return false;
  // past(t) >= 0 once crossed: at or beyond x_hi going up, strictly below x_lo going down.
  const double b = up ? seg_.x_hi : std::nextafter(seg_.x_lo, -kInf);
  const auto past_at = [&](double x) { return up ? x - b : b - x; };
  const auto step_to = [&](double t) {
    y_ = y_mark_;
    k1_ = k1_mark_;
    out_ = out_mark_;
    loop_.rewind_to_mark();
    loop_.step(t_, t, t == t_next && resync, y_, k1_, out_, scratch_);
  };
  const auto past = [&](double t) {
    step_to(t);
    return past_at(y_[StateLayout::x1]);
  };
  double t_cross = locate_crossing(past, t_, t_next, past_at(x_start), past_at(x_end), tol_);
  if (t_cross >= t_next - tol_) t_cross = t_next;  // within tol of the step's end: the same instant
  step_to(t_cross);
  if (!(past_at(y_[StateLayout::x1]) >= 0.0)) {
    t_cross = t_next;  // the bracket did not hold (not monotone within the step): the full step
    step_to(t_next);
  }
  t_end = t_cross;
  return true;
}

std::uint64_t Simulation::advance(std::uint64_t max_steps) {
  std::uint64_t n = 0;
  while (n < max_steps && !done()) {
    step();
    ++n;
  }
  return n;
}

std::optional<Error> Simulation::apply(const Command& command) { return apply_checked(command, false); }

std::optional<Error> Simulation::apply(const PluginParamsOffer& offer) { return apply_checked(offer.update, true); }

std::optional<Error> Simulation::apply_checked(const Command& command, bool params_taken) {
  if (done())
    return Error{ErrorKind::conflict, "",
                 "the run has ended (" + std::string(status_.state == RunState::diverged ? "diverged" : "finished") +
                     "); reset it first"};
  auto err = apply_now(command, params_taken);
  if (!err) check_divergence();
  return err;
}

std::optional<Error> Simulation::apply_now(const Command& command, bool params_taken) {
  std::optional<Error> err;
  if (const auto* inj = std::get_if<InjectFault>(&command)) err = inject(inj->fault);
  else if (const auto* rep = std::get_if<RepairFault>(&command)) err = repair(rep->id);
  else if (const auto* g = std::get_if<GainUpdate>(&command)) err = change_gains(*g, params_taken);
  if (err) return err;
  rebuild_segment();
  pack();
  evaluate_k1();
  return std::nullopt;
}

// Each of the three checks its command, then changes the run's settings; apply_now() rebuilds.
std::optional<Error> Simulation::inject(FaultSpec f) {
  if (std::isfinite(f.from) && f.from < t_ && f.from >= t_ - tol_) f.from = t_;  // within tol of now: now
  // The fault by itself (the rule a scheduled one meets too), then against the run's state.
  if (std::vector<Error> errors = check_fault(f, sc_.train.motors, {"at", "until"}); !errors.empty())
    return errors.front();
  if (f.from < t_)
    return Error{ErrorKind::conflict, "at", "t = " + fmt_time(f.from) + " s is in the past (now " + fmt_time(t_) + " s)"};
  for (const FaultSpec& g : faults_)
    if (g.motor == f.motor && g.from < f.to && f.from < g.to)
      return Error{ErrorKind::conflict, "motor",
                   "motor " + std::to_string(f.motor) + " already has fault " + std::to_string(g.id) + " on [" +
                       fmt_time(g.from) + ", " + (std::isinf(g.to) ? "end" : fmt_time(g.to)) + "); repair it first"};
  for (const FaultSpec& g : faults_)
    if (f.id > 0 && g.id == f.id)
      return Error{ErrorKind::conflict, "id", "fault id " + std::to_string(f.id) + " is already in use"};
  f.id = take_fault_id(f.id, next_fault_id_);
  f.unparam_bound = f.unparam_limit();
  unpack_into(est_);
  faults_.push_back(f);
  locked_value_.push_back(0.0);
  locked_captured_.push_back(0);
  fault_was_active_.push_back(0);
  add_breakpoint(f.from);
  add_breakpoint(f.to);
  emit_fault(SimEvent::Kind::fault_injected, f,
             "fault " + std::to_string(f.id) + " (" + fault_kind_name(f.kind) + ") on motor " + std::to_string(f.motor) +
                 " injected for t >= " + fmt_time(f.from) + " s");
  return std::nullopt;
}

std::optional<Error> Simulation::repair(int id) {
  auto it = std::find_if(faults_.begin(), faults_.end(), [&](const FaultSpec& f) { return f.id == id; });
  if (it == faults_.end()) return Error{ErrorKind::not_found, "id", "no fault with id " + std::to_string(id)};
  if (it->to <= t_ + tol_ || it->to <= it->from)
    return Error{ErrorKind::conflict, "id", "fault " + std::to_string(id) + " already ended or was cancelled"};
  unpack_into(est_);
  // Active: it ends now; pending: it never starts.
  it->to = std::max(it->from, t_);
  if (it->from > t_) it->to = it->from;
  emit_fault(SimEvent::Kind::fault_repaired, *it, "fault " + std::to_string(it->id) + " repaired");
  return std::nullopt;
}

std::variant<PluginParamsOffer, Error> Simulation::offer_plugin_params(const GainUpdate& update) {
  if (done())
    return Error{ErrorKind::conflict, "", "the run has ended; reset it first"};
  ControllerSpec next = controller_;
  if (auto err = apply_gains(next, update)) return *err;
  if (auto err = loop_.set_plugin_params(controller_, update.plugin)) return *err;
  return PluginParamsOffer{update, controller_};
}

void Simulation::withdraw_plugin_params(const PluginParamsOffer& offer) {
  loop_.restore_plugin_params(offer.before, offer.update.plugin);
}

std::optional<Error> Simulation::change_gains(const GainUpdate& update, bool params_taken) {
  ControllerSpec next = controller_;
  if (auto err = apply_gains(next, update)) return err;
  if (!params_taken)
    if (auto err = loop_.set_plugin_params(controller_, update.plugin)) return err;
  unpack_into(est_);
  controller_ = next;
  bounds_ = design_bounds(sc_, controller_);
  loop_.settings_changed(bounds_);
  emit(SimEvent::Kind::gains, 0, "gains changed").gains = update;
  return std::nullopt;
}

double Simulation::rho_true() const { return 1.0 / (seg_.m * seg_.command_gain(controller_, sc_.train.motors)); }

Sample Simulation::sample() const {
  Sample s;
  s.p = point_;
  s.am = am_;
  s.mode = seg_.mode;
  s.healthy_true = seg_.k_cmd;
  const Estimates e = estimates();
  const ControllerSpec& c = controller_;
  s.healthy_est = c.failure_compensation && backstepping(c.kind) ? 1.0 / e.rho_knu : kNaN;
  if (backstepping(c.kind)) s.est = e.mode[seg_.mode];
  s.rho_true = rho_true();
  if (c.unknown_disturbance_bounds) {
    for (int j : seg_.lambda_index) s.lambda += e.lambda[j];
  } else {
    s.lambda = seg_.lambda_known;
  }
  s.xi = e.xi;
  s.dbar = dbar_;
  s.motor_force.resize(sc_.train.motors);
  for (int j = 0; j < sc_.train.motors; ++j) s.motor_force[j] = motor_force(seg_, j, t_, point_.nu0);
  return s;
}

void Simulation::light_sample(LightSample& out) const {
  using L = LightSample;
  auto& c = out.c;
  const ControllerSpec& ctl = controller_;
  c[L::t] = point_.t;
  c[L::x] = point_.x;
  c[L::v] = point_.v;
  c[L::xm] = point_.xm;
  c[L::vm] = point_.vm;
  c[L::e] = point_.e;
  c[L::ev] = point_.ev;
  c[L::F] = point_.F;
  c[L::nu0] = point_.nu0;
  c[L::z2] = point_.z2;
  c[L::am] = am_;
  c[L::mode] = seg_.mode + 1;
  c[L::healthy] = seg_.k_cmd;
  const bool law = backstepping(ctl.kind);
  c[L::healthy_est] = law && ctl.failure_compensation ? 1.0 / rho_knu_estimate() : kNaN;
  c[L::rho_h] = law ? mode_estimates(seg_.mode).rho : kNaN;
  c[L::rho_true] = rho_true();
  double lambda = seg_.lambda_known;
  if (ctl.unknown_disturbance_bounds) {
    lambda = 0.0;
    for (int j : seg_.lambda_index) lambda += lambda_estimate(j);
  }
  c[L::lambda] = lambda;
  c[L::v2] = kNaN;  // an observer's: LyapunovMonitor::annotate()
  c[L::dbar] = dbar_;
  const int n_xi = xi_size(ctl);
  for (int k = 0; k < L::kMaxXi; ++k) c[L::xi0 + k] = k < n_xi ? xi_estimate(k) : kNaN;
  // A plugin law's diagnostics, asked for only here: a row costs one call, a step none.
  const int n_diag = loop_.plugin_diagnostics(ReferencePoint{point_.xm, point_.vm, am_}, t_, y_, &c[L::diag0]);
  for (int k = n_diag; k < L::kMaxDiagnostics; ++k) c[L::diag0 + k] = kNaN;
}

const char* LightSample::name(int channel) {
  static const char* names[kChannels] = {"t",   "x",     "v",           "xm",    "vm",       "e",      "ev",
                                         "F",   "nu0",   "z2",          "am",    "mode",     "healthy", "healthy_est",
                                         "rho_h", "rho_true", "lambda", "V2", "dbar",     "xi0",    "xi1",
                                         "xi2", "xi3",   "xi4",         "xi5",   "xi6",      "diag0",  "diag1",
                                         "diag2", "diag3"};
  static_assert(kChannels == 30, "one name per channel");
  return channel >= 0 && channel < kChannels ? names[channel] : "?";
}

}  // namespace hstsim
