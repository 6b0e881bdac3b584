#pragma once
// The optimizer's side of a tune: NLopt's algorithms on the parameters mapped to [0, 1] each
// (linear or logarithmic, tune_plan.hpp), fed one evaluation at a time, in the order NLopt asks
// for them. The evaluation itself is a seam (Evaluator): a campaign in a real tune
// (tune_evaluation.hpp), a formula in the tests. Nothing here runs in parallel: the campaign
// does, inside an evaluation, so the sequence of candidates depends on the seed alone.
//
// Infeasible candidates (a sample diverged or was invalid, a bound broken) score a barrier: ten
// times the largest objective among the feasible ones evaluated before (1e10 before any), so
// the optimizer moves away from them without a jump to infinity in its model. COBYLA and ISRES
// take the constraints themselves, each scaled by its bound ((value - bound) / |bound| <= 0);
// the others refuse constraints (tune_plan.cpp).

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "server/study/tune_plan.hpp"

namespace hstsim::study {

/// The objective metric over a campaign's samples.
struct SampleStats {
  std::uint64_t count = 0, finished = 0, diverged = 0, invalid = 0;  // invalid: invalid or error rows
  double worst = std::numeric_limits<double>::quiet_NaN();  // over the finished samples
  double p95 = std::numeric_limits<double>::quiet_NaN();
  double p50 = std::numeric_limits<double>::quiet_NaN();
  double mean = std::numeric_limits<double>::quiet_NaN();
};

/// One candidate, evaluated.
struct Evaluation {
  std::vector<double> x;            // the parameters' values, in the plan's order
  double objective = std::numeric_limits<double>::quiet_NaN();  // over the samples (max, p95 or mean)
  std::vector<double> constraints;  // per constraint, its metric on the worst sample
  bool feasible = false;
  std::string reason;               // why not feasible
  SampleStats stats;
  /// The objective metric of each finished sample, sorted (for the plots; not in tune.csv, so
  /// empty for a replayed evaluation).
  std::vector<double> values;
};

/// Evaluates a candidate; throws TuneInterrupted when stopped in the middle (nothing of it is kept).
using Evaluator = std::function<Evaluation(const std::vector<double>& x)>;
struct TuneInterrupted {};

struct OptimizeRequest {
  const TunePlan* plan = nullptr;
  Evaluator evaluate;
  /// Evaluations of an earlier, interrupted run (tune.csv): handed to the optimizer instead of
  /// evaluating, as long as it asks for exactly those candidates again.
  std::vector<Evaluation> replay;
  /// After each evaluation (replayed ones too), in order; index from 0.
  std::function<void(std::size_t index, const Evaluation&, bool replayed)> on_evaluation;
  /// Polled before each evaluation: true stops the tune (what is done is kept).
  std::function<bool()> stopped;
};

struct OptimizeOutcome {
  std::vector<Evaluation> evaluations;  // in order
  std::ptrdiff_t best = -1;             // index of the best feasible one (lowest objective, first of ties); -1: none
  bool interrupted = false;             // stopped before the budget or convergence
  std::string ended;                    // "budget", "converged", "stopped", or NLopt's reason
};

/// Runs the plan's optimizer from its start. Throws std::runtime_error when the replay does not
/// match what the optimizer asks for (tune.csv of another tune, or edited).
OptimizeOutcome optimize(const OptimizeRequest& request);

/// The index of the best feasible evaluation, -1 when none is.
std::ptrdiff_t best_of(const std::vector<Evaluation>& evaluations);

}  // namespace hstsim::study
