// hstsim tune's parts: the NLopt wiring on formulas with a known minimum (the campaign replaced
// by the Evaluator seam), the refusals, the tune file, and real tunes of a small campaign:
// infeasible candidates, tune.csv byte-identical whatever the jobs, an interrupted tune resumed
// to the same bytes, the report whose nominal metrics the tuned scenario reproduces.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>

#include "engine/runtime/headless_run.hpp"
#include "server/codec/run_report.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server/study/tune_directory.hpp"
#include "server/study/tune_evaluation.hpp"
#include "server/study/tune_plots.hpp"
#include "png_image.hpp"
#include "study_fixture.hpp"

namespace hstsim::study {
namespace {

using nlohmann::json;
using test::slurp;

/// A tune of the small campaign (120 s a sample) on r1 and r2.
TuneSpec small_tune(std::uint64_t samples = 4) {
  TuneSpec t;
  t.campaign = test::small_spec(samples);
  // Motors 1..16 only: no invalid samples in the tuning set.
  t.campaign.vary[1].dist = "int(1,16)";
  t.params = {"controller.r1=log(0.1,10)", "controller.r2=log(0.1,20)"};
  t.budget = 8;
  t.validate_samples = 3;
  return t;
}

/// (ln(r1/2))^2 + (ln(r2/5))^2 + 1: minimum 1 at r1 = 2, r2 = 5.
Evaluation bowl(const std::vector<double>& x) {
  Evaluation e;
  e.x = x;
  e.objective = std::pow(std::log(x[0] / 2.0), 2) + std::pow(std::log(x[1] / 5.0), 2) + 1.0;
  e.feasible = true;
  e.stats.count = e.stats.finished = 1;
  return e;
}

OptimizeOutcome minimise(TuneSpec spec, const Evaluator& f) {
  const TunePlan plan(spec);
  OptimizeRequest req;
  req.plan = &plan;
  req.evaluate = f;
  return optimize(req);
}

TEST(TuneOptimizer, EveryOptimizerFindsTheMinimumOfAKnownBowl) {
  for (const auto& [name, budget, tol] : std::vector<std::tuple<std::string, std::uint64_t, double>>{
           {"bobyqa", 80, 1e-3}, {"cobyla", 120, 1e-2}, {"sbplx", 200, 1e-2}, {"crs2", 600, 5e-2}, {"isres", 2000, 5e-2}}) {
    TuneSpec spec = small_tune();
    spec.optimizer = name;
    spec.budget = budget;
    const OptimizeOutcome out = minimise(spec, bowl);
    ASSERT_GE(out.best, 0) << name;
    const Evaluation& best = out.evaluations[static_cast<std::size_t>(out.best)];
    EXPECT_NEAR(std::log(best.x[0] / 2.0), 0.0, tol) << name;
    EXPECT_NEAR(std::log(best.x[1] / 5.0), 0.0, tol) << name;
    EXPECT_LE(out.evaluations.size(), budget) << name;
    // The first candidate of the local methods is the scenario's own values.
    if (name == "bobyqa" || name == "cobyla" || name == "sbplx") {
      EXPECT_EQ(out.evaluations.front().x, (std::vector<double>{1.0, 2.0})) << name;
    }
  }
}

TEST(TuneOptimizer, TheFirstCandidateIsTheScenarioExactlyOnALogRange) {
  // exp(log(8e6)) is not 8e6 to the last bit: the start must still be the scenario's own value.
  TuneSpec spec = small_tune();
  spec.params = {"controller.gains.xi=log(8e5,8e7)", "controller.r2=log(0.1,20)"};
  const TunePlan plan(spec);
  ASSERT_EQ(plan.start().front(), 8e6);
  const OptimizeOutcome out = minimise(spec, bowl);
  EXPECT_EQ(out.evaluations.front().x, plan.start());
}

TEST(TuneOptimizer, CobylaKeepsItsConstraint) {
  // min r1 + r2 subject to r1 r2 >= 4, written as the metric 4 - r1 r2 <= 0: r1 = r2 = 2.
  TuneSpec spec = small_tune();
  spec.optimizer = "cobyla";
  spec.budget = 200;
  spec.constraints = {"max_abs_F<=0"};
  const OptimizeOutcome out = minimise(spec, [](const std::vector<double>& x) {
    Evaluation e;
    e.objective = x[0] + x[1];
    e.constraints = {4.0 - x[0] * x[1]};
    e.feasible = e.constraints[0] <= 0.0;
    e.stats.count = e.stats.finished = 1;
    return e;
  });
  ASSERT_GE(out.best, 0);
  const Evaluation& best = out.evaluations[static_cast<std::size_t>(out.best)];
  EXPECT_NEAR(best.x[0], 2.0, 2e-2);
  EXPECT_NEAR(best.x[1], 2.0, 2e-2);
  EXPECT_GE(best.x[0] * best.x[1], 4.0);
}

TEST(TuneOptimizer, InfeasibleCandidatesAreNeverTheBest) {
  // The bowl's minimum (2, 5) lies where the candidates are infeasible (r2 > 3): the best is a
  // feasible one, near the edge.
  TuneSpec spec = small_tune();
  spec.budget = 80;
  const OptimizeOutcome out = minimise(spec, [](const std::vector<double>& x) {
    Evaluation e = bowl(x);
    if (x[1] > 3.0) {
      e.feasible = false;
      e.stats.diverged = 1;
      e.stats.finished = 0;
      e.reason = "sample 0 diverged";
    }
    return e;
  });
  ASSERT_GE(out.best, 0);
  const Evaluation& best = out.evaluations[static_cast<std::size_t>(out.best)];
  EXPECT_TRUE(best.feasible);
  EXPECT_LE(best.x[1], 3.0);
  EXPECT_GT(best.x[1], 2.0);  // it moved towards the edge from the start (r2 = 2)
  std::size_t infeasible = 0;
  for (const Evaluation& e : out.evaluations) infeasible += e.feasible ? 0 : 1;
  EXPECT_GT(infeasible, 0u);
}

TEST(TuneOptimizer, AReplayThatIsNotTheOptimizersSequenceIsRefused) {
  const TunePlan plan(small_tune());
  OptimizeRequest req;
  req.plan = &plan;
  req.evaluate = bowl;
  Evaluation wrong = bowl({3.0, 3.0});
  req.replay = {wrong};
  EXPECT_THROW(optimize(req), std::runtime_error);
}

TEST(TunePlan, EveryMistakeIsRefusedAtOnceNamingItsArgument) {
  TuneSpec t = small_tune();
  t.params = {"controller.r9=log(0.1,10)", "controller.r1=log(10,1)", "controller.k1=log(0,1)", "train.motors=lin(1,20)",
              "controller.kind=lin(0,1)", "faults[0].from=lin(1,2)", "controller.r2=lin(3,4)", "controller.sigma"};
  t.objective = "max_abs_q";
  t.over = "p99";
  t.constraints = {"max_abs_F<=1e6", "foo<=1", "max_abs_F<1"};
  t.budget = 3;
  try {
    const TunePlan plan(t);
    FAIL() << "accepted";
  } catch (const Refusal& e) {
    std::string all;
    for (const Error& err : e.errors()) all += to_string(err) + "\n";
    for (const char* want : {"--param controller.r9=log(0.1,10): controller.r9: no such field in controller",
                             "--param controller.r1=log(10,1): the bounds are the wrong way",
                             "--param controller.k1=log(0,1): log(lo,hi) needs 0 < lo",
                             "--param train.motors=lin(1,20): train.motors is an integer field",
                             "--param controller.kind=lin(0,1): controller.kind is a string, not a number field",
                             "--param faults[0].from=lin(1,2): faults[0].from is drawn by the campaign",
                             "--param controller.r2=lin(3,4): controller.r2 starts at 2, outside [3, 4]",
                             "--param controller.sigma: expected PATH=lin(lo,hi)",
                             "--objective: \"max_abs_q\" is not a metric", "--over: \"p99\": must be max, p95 or mean",
                             "--constraint foo<=1: \"foo\" is not a metric", "--constraint max_abs_F<1: expected METRIC<=VALUE",
                             "--constraint: bobyqa takes no constraints", "--budget: 3 is below what bobyqa needs"})
      EXPECT_NE(all.find(want), std::string::npos) << "missing: " << want << "\nin:\n" << all;
  }
}

TEST(TunePlan, TheCampaignsOwnMistakesComeWithTheOthers) {
  TuneSpec t = small_tune();
  t.campaign.vary[0].dist = "uniform(5,1)";
  t.objective = "nope";
  try {
    const TunePlan plan(t);
    FAIL() << "accepted";
  } catch (const Refusal& e) {
    ASSERT_EQ(e.errors().size(), 2u);
    EXPECT_EQ(e.errors()[0].path, "--objective");
    EXPECT_EQ(e.errors()[1].path.rfind("campaign.", 0), 0u) << e.errors()[1].path;
  }
}

TEST(TunePlan, ParamsMapToTheirRangeBothWays) {
  const TuneParam lin = parse_tune_param("controller.r1=lin(1,3)", "x");
  const TuneParam log = parse_tune_param("controller.r1=log(0.1,10)", "x");
  EXPECT_EQ(lin.value_at(0.0), 1.0);
  EXPECT_EQ(lin.value_at(1.0), 3.0);
  EXPECT_EQ(lin.value_at(0.5), 2.0);
  EXPECT_EQ(log.value_at(0.0), 0.1);
  EXPECT_EQ(log.value_at(1.0), 10.0);
  EXPECT_NEAR(log.value_at(0.5), 1.0, 1e-15);
  EXPECT_NEAR(log.unit_of(1.0), 0.5, 1e-15);
}

TEST(TuneSpecFile, TheFileAndTheFlagsGiveTheSameSpecAndItRoundTrips) {
  const TuneSpec flags = small_tune();
  json file = tune_spec_to_json(flags);
  const TuneSpec read = tune_spec_from_json(file, "");
  EXPECT_EQ(read, flags);
  file["budgett"] = 3;
  EXPECT_THROW(tune_spec_from_json(file, ""), Refusal);
}

TEST(TuneSpecFile, ACountWrittenWithAnExponentIsAWholeNumberAsInACampaign) {
  json file = tune_spec_to_json(small_tune());
  file["budget"] = json::parse("1e3");
  file["validate_samples"] = json::parse("20.0");
  const TuneSpec read = tune_spec_from_json(file, "");
  EXPECT_EQ(read.budget, 1000u);
  EXPECT_EQ(read.validate_samples, std::optional<std::uint64_t>(20));
  for (const char* bad : {"1.5", "-1", "1e30", "\"ten\""}) {
    file["budget"] = json::parse(bad);
    try {
      tune_spec_from_json(file, "");
      ADD_FAILURE() << bad << " was taken as a count";
    } catch (const Refusal& e) {
      EXPECT_EQ(e.errors()[0].path, "budget") << bad;
      EXPECT_EQ(e.errors()[0].message, "expected a whole number >= 0") << bad;
    }
  }
}

class TuneRun : public test::TempDirTest {};

TEST_F(TuneRun, DivergedAndInvalidCandidatesAreInfeasibleAndSayWhy) {
  TuneSpec t = small_tune(3);
  t.params = {"limits.max_abs_e=log(1e-9,1e6)", "controller.r1=lin(-1,2)"};
  const TunePlan plan(t);
  const Evaluation diverged = evaluate_on_campaign(plan, plan.spec().campaign, {1e-9, 1.0}, {});
  EXPECT_FALSE(diverged.feasible);
  EXPECT_EQ(diverged.stats.diverged, 3u);
  EXPECT_EQ(diverged.reason.rfind("sample 0 diverged: diverged at t = ", 0), 0u) << diverged.reason;
  const Evaluation invalid = evaluate_on_campaign(plan, plan.spec().campaign, {1e4, -1.0}, {});
  EXPECT_FALSE(invalid.feasible);
  EXPECT_NE(invalid.reason.find("controller.r1"), std::string::npos) << invalid.reason;
  const Evaluation fine = evaluate_on_campaign(plan, plan.spec().campaign, {1e4, 1.0}, {});
  EXPECT_TRUE(fine.feasible) << fine.reason;
  EXPECT_EQ(fine.stats.finished, 3u);
  // In tune.csv, the row says which.
  const std::string row = tune_csv_row(0, diverged);
  EXPECT_NE(row.find(",false,sample 0 diverged: diverged at t = "), std::string::npos) << row;
  EXPECT_EQ(tune_csv_row(0, tune_csv_parse(plan, row.substr(0, row.size() - 1))), row);
}

TEST_F(TuneRun, TuneCsvIsByteIdenticalWhateverTheJobs) {
  TuneOptions one, two;
  one.jobs = 1;
  two.jobs = 2;
  const TuneResult a = start_tune(small_tune(), dir("a"), one);
  const TuneResult b = start_tune(small_tune(), dir("b"), two);
  ASSERT_TRUE(a.complete);
  ASSERT_TRUE(b.complete);
  const std::string csv = slurp(dir("a") + "/tune.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);  // the header and 8 evaluations
  EXPECT_EQ(csv, slurp(dir("b") + "/tune.csv"));
  EXPECT_EQ(slurp(dir("a") + "/tuned.scenario.json"), slurp(dir("b") + "/tuned.scenario.json"));
  EXPECT_THROW(start_tune(small_tune(), dir("a"), one), Refusal);  // it holds a tune
}

TEST_F(TuneRun, AStoppedTuneResumesToTheSameBytes) {
  TuneOptions plain;
  ASSERT_TRUE(start_tune(small_tune(), dir("whole"), plain).complete);
  std::atomic<bool> stop{false};
  TuneOptions stopping;
  stopping.stop = &stop;
  stopping.on_progress = [&](const TuneProgress& p) {
    if (p.evaluations >= 3) stop = true;
  };
  const TuneResult part = start_tune(small_tune(), dir("part"), stopping);
  EXPECT_FALSE(part.complete);
  EXPECT_FALSE(std::filesystem::exists(dir("part") + "/tuned.scenario.json"));
  const std::string kept = slurp(dir("part") + "/tune.csv");
  EXPECT_EQ(std::count(kept.begin(), kept.end(), '\n'), 4);
  // A row cut in half by a kill is dropped and evaluated again.
  { std::ofstream(dir("part") + "/tune.csv", std::ios::app) << "3,1.5,2"; }
  std::size_t ran = 0;
  TuneOptions counting;
  counting.on_progress = [&](const TuneProgress& p) { ran = p.ran; };
  const TuneResult rest = resume_tune(dir("part"), counting);
  ASSERT_TRUE(rest.complete);
  EXPECT_EQ(ran, 5u);  // 3 replayed, 5 evaluated
  EXPECT_EQ(slurp(dir("part") + "/tune.csv"), slurp(dir("whole") + "/tune.csv"));
  EXPECT_EQ(slurp(dir("part") + "/tuned.scenario.json"), slurp(dir("whole") + "/tuned.scenario.json"));
  EXPECT_THROW(resume_tune(dir("nothing"), plain), Refusal);
}

TEST_F(TuneRun, TheReportSetsStartAgainstBestAndTheTunedScenarioReproducesItsNominalMetrics) {
  TuneSpec t = small_tune();
  t.validate_seed = 99;
  ASSERT_TRUE(start_tune(t, dir("t"), {}).complete);
  const json j = json::parse(slurp(dir("t") + "/tune.json"));
  EXPECT_EQ(j["validation"]["seed"], 99);
  EXPECT_EQ(j["validation"]["samples"], 3);
  EXPECT_EQ(j["spec"]["budget"], 8);
  const json& start = j["report"]["start"];
  const json& best = j["report"]["best"];
  for (const json* side : {&start, &best}) {
    EXPECT_EQ((*side)["tuning"]["samples"], 4);
    EXPECT_EQ((*side)["validation"]["samples"], 3);
    for (const char* k : {"worst", "p95", "p50", "diverged"}) {
      EXPECT_TRUE((*side)["tuning"].contains(k)) << k;
      EXPECT_TRUE((*side)["validation"].contains(k)) << k;
    }
    EXPECT_TRUE((*side)["nominal"].contains("max_abs_e_after_100s"));
  }
  EXPECT_EQ(start["values"]["controller.r1"], 1.0);
  EXPECT_LE(best["tuning"]["objective"].get<double>(), start["tuning"]["objective"].get<double>());
  EXPECT_EQ(best["tuning"]["objective"], j["best"]["objective"]);
  // The validation set is another draw: its numbers are not the tuning set's.
  EXPECT_NE(start["validation"]["p50"], start["tuning"]["p50"]);
  // The tuned scenario, run as `hstsim run` runs it, gives the reported nominal metrics.
  const Scenario sc = codec::scenario_from_json(json::parse(slurp(dir("t") + "/tuned.scenario.json")));
  EXPECT_EQ(sc.controller.r1, best["values"]["controller.r1"].get<double>());
  json metrics = codec::run_report_to_json(sc, runtime::run_headless(sc, [](const Simulation&) {}), 0.0);
  metrics.erase("wall_s");
  metrics.erase("steps_per_second");
  EXPECT_EQ(metrics.dump(), best["nominal"].dump());
}

TEST_F(TuneRun, ThePlotsShowTheConvergenceAndTheValidationBeforeAndAfter) {
  static const std::unique_ptr<render::Renderer> renderer = render::make_renderer("osmesa");
  TuneOptions o;
  o.renderer = [] { return renderer.get(); };
  const TuneResult r = start_tune(small_tune(), dir("t"), o);
  ASSERT_TRUE(r.complete);
  EXPECT_TRUE(r.warnings.empty());
  for (const char* f : {"plots/convergence.png", "plots/ecdf-validation.png"}) {
    const render::test::Image img = render::test::read_png(dir("t") + "/" + f);
    EXPECT_EQ(img.width, 1280) << f;
    EXPECT_EQ(img.height, 720) << f;
  }
  // The best so far never rises, and starts at the first feasible evaluation.
  const TunePlan plan(small_tune());
  std::vector<Evaluation> evals;
  for (double obj : {3.0, 5.0, 2.0, 4.0}) {
    Evaluation e;
    e.objective = obj;
    e.feasible = obj != 5.0;
    evals.push_back(e);
  }
  const render::Figure f = convergence_figure(plan, evals);
  const render::Series& best = f.panels[0].series[0];
  EXPECT_EQ(best.v, (std::vector<double>{3e3, 3e3, 2e3, 2e3}));  // mm
  EXPECT_EQ(f.panels[0].series[1].t, (std::vector<double>{0, 2, 3}));  // the feasible ones
}

}  // namespace
}  // namespace hstsim::study
