#include "server/study/tune_optimizer.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "server/study/results_table.hpp"

namespace hstsim::study {

namespace {

nlopt::algorithm algorithm_of(const std::string& name) {
  if (name == "bobyqa") return nlopt::LN_BOBYQA;
  if (name == "cobyla") return nlopt::LN_COBYLA;
  if (name == "sbplx") return nlopt::LN_SBPLX;
  if (name == "crs2") return nlopt::GN_CRS2_LM;
  if (name == "isres") return nlopt::GN_ISRES;
  throw std::invalid_argument("no NLopt algorithm for " + name);
}

struct Run {
  const OptimizeRequest& r;
  const TunePlan& plan;
  OptimizeOutcome out;

  std::vector<double> u0;  // the start in [0, 1]^n

  /// The values at u; the start's own where u is the start's (a log range's exp(log(x)) may
  /// miss x by an ulp, and the first candidate must be the scenario as it is).
  std::vector<double> values_of(const double* u) const {
    std::vector<double> x;
    for (std::size_t i = 0; i < plan.params().size(); ++i)
      x.push_back(u[i] == u0[i] ? plan.params()[i].start : plan.params()[i].value_at(u[i]));
    return x;
  }

  /// The evaluation of x: the latest one when NLopt asks again for the same point (its
  /// constraints after its objective), else a new one.
  const Evaluation& at(const std::vector<double>& x) {
    if (!out.evaluations.empty() && out.evaluations.back().x == x) return out.evaluations.back();
    if (out.evaluations.size() >= plan.spec().budget) throw nlopt::forced_stop();
    const std::size_t k = out.evaluations.size();
    Evaluation e;
    bool replayed = false;
    if (k < r.replay.size()) {
      if (r.replay[k].x != x) throw std::runtime_error(mismatch(k, x));
      e = r.replay[k];
      replayed = true;
    } else {
      if (r.stopped && r.stopped()) {
        out.interrupted = true;
        throw nlopt::forced_stop();
      }
      try {
        e = r.evaluate(x);
      } catch (const TuneInterrupted&) {
        out.interrupted = true;
        throw nlopt::forced_stop();
      } catch (const std::runtime_error& failed) {
        // NLopt turns an exception out of a callback into "nlopt failure": keep what it said.
        error_ = failed.what();
        throw nlopt::forced_stop();
      }
      e.x = x;
    }
    out.evaluations.push_back(std::move(e));
    if (r.on_evaluation) r.on_evaluation(k, out.evaluations.back(), replayed);
    return out.evaluations.back();
  }

  std::string mismatch(std::size_t k, const std::vector<double>& x) {
    std::string want;
    for (double v : x) want += (want.empty() ? "" : ", ") + format_number(v);
    error_ = "evaluation " + std::to_string(k) + " of tune.csv is not the candidate the optimizer asks for (" + want +
                "): tune.csv belongs to another tune or was edited";
    return error_;
  }

  double barrier() const {
    double worst = 0.0;
    bool any = false;
    for (const Evaluation& e : out.evaluations)
      if (e.feasible && std::isfinite(e.objective)) {
        worst = any ? std::max(worst, e.objective) : e.objective;
        any = true;
      }
    return any ? 10.0 * std::abs(worst) + 1.0 : 1e10;
  }

  /// What the optimizer minimises: the objective where it exists, else the barrier. With
  /// constraints of its own (COBYLA, ISRES), a candidate that ran everything keeps its
  /// objective and the constraints say whether it holds.
  double score(const Evaluation& e) {
    const bool ran = e.stats.count > 0 && e.stats.finished == e.stats.count && std::isfinite(e.objective);
    if (e.feasible || (ran && plan.optimizer().constraints)) return e.objective;
    return barrier();
  }

  double constraint(std::size_t i, const Evaluation& e) const {
    const TuneConstraint& c = plan.constraints()[i];
    if (i >= e.constraints.size() || !std::isfinite(e.constraints[i])) return 1.0;
    const double scale = c.limit != 0.0 ? std::abs(c.limit) : 1.0;
    return (e.constraints[i] - c.limit) / scale;
  }

  std::string error_;
};

struct ConstraintData {
  Run* run;
  std::size_t index;
};

double objective_callback(unsigned n, const double* u, double*, void* data) {
  Run& run = *static_cast<Run*>(data);
  (void)n;
  const std::vector<double> x = run.values_of(u);
  return run.score(run.at(x));
}

double constraint_callback(unsigned, const double* u, double*, void* data) {
  const ConstraintData& c = *static_cast<ConstraintData*>(data);
  const std::vector<double> x = c.run->values_of(u);
  return c.run->constraint(c.index, c.run->at(x));
}

}  // namespace

std::ptrdiff_t best_of(const std::vector<Evaluation>& evaluations) {
  std::ptrdiff_t best = -1;
  for (std::size_t k = 0; k < evaluations.size(); ++k) {
    const Evaluation& e = evaluations[k];
    if (!e.feasible || !std::isfinite(e.objective)) continue;
    if (best < 0 || e.objective < evaluations[static_cast<std::size_t>(best)].objective) best = static_cast<std::ptrdiff_t>(k);
  }
  return best;
}

OptimizeOutcome optimize(const OptimizeRequest& request) {
  if (!request.plan || !request.evaluate) throw std::invalid_argument("optimize: no plan or no evaluator");
  const TunePlan& plan = *request.plan;
  Run run{request, plan, {}, {}, {}};
  const unsigned n = static_cast<unsigned>(plan.params().size());
  nlopt::opt opt(algorithm_of(plan.optimizer().name), n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_min_objective(objective_callback, &run);
  std::vector<ConstraintData> cdata;
  cdata.reserve(plan.constraints().size());
  for (std::size_t i = 0; i < plan.constraints().size(); ++i) cdata.push_back({&run, i});
  for (ConstraintData& c : cdata) opt.add_inequality_constraint(constraint_callback, &c, 0.0);
  // One more than the budget: the budget is counted here (at()), where a repeated point is free.
  opt.set_maxeval(static_cast<int>(std::min<std::uint64_t>(plan.spec().budget + 1, 1u << 30)));
  // A quarter of each range as the first step of the local methods; stop when steps are below
  // 1e-6 of the range (the budget is the usual end).
  opt.set_initial_step(std::vector<double>(n, 0.25));
  opt.set_xtol_abs(std::vector<double>(n, 1e-6));
  // CRS2's and ISRES's draws: NLopt's own generator, seeded, so the sequence of candidates is
  // the seed's alone.
  nlopt::srand(plan.spec().seed);
  for (const TuneParam& p : plan.params()) run.u0.push_back(p.unit_of(p.start));
  std::vector<double> u = run.u0;
  double f = 0.0;
  try {
    const nlopt::result res = opt.optimize(u, f);
    run.out.ended = res == nlopt::MAXEVAL_REACHED ? "budget" : "converged";
  } catch (const nlopt::forced_stop&) {
    if (!run.error_.empty()) throw std::runtime_error(run.error_);
    run.out.ended = run.out.interrupted ? "stopped" : "budget";
  } catch (const nlopt::roundoff_limited&) {
    run.out.ended = "converged (roundoff limited)";
  } catch (const std::runtime_error&) {
    if (!run.error_.empty()) throw std::runtime_error(run.error_);
    throw;
  }
  run.out.best = best_of(run.out.evaluations);
  return std::move(run.out);
}

}  // namespace hstsim::study
