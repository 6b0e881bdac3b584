#include "server/study/tune_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "engine/runtime/headless_run.hpp"
#include "server/codec/run_report.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server/study/campaign_table.hpp"
#include "server/study/results_table.hpp"
#include "server/study/sample_scheduler.hpp"

namespace hstsim::study {

using nlohmann::json;

namespace {

std::size_t column_of(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) throw std::logic_error("results.csv has no column " + name);
  return static_cast<std::size_t>(it - header.begin());
}

double cell_number(const std::string& s) {
  if (s.empty()) return std::numeric_limits<double>::quiet_NaN();
  return std::strtod(s.c_str(), nullptr);
}

double aggregate(const std::string& over, const std::vector<double>& sorted) {
  if (over == "p95") return percentile_of_sorted(sorted, 0.95);
  if (over == "mean") return std::accumulate(sorted.begin(), sorted.end(), 0.0) / static_cast<double>(sorted.size());
  return sorted.back();
}

std::string candidate_text(const TunePlan& plan, const std::vector<double>& values) {
  std::string s;
  for (std::size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + plan.params()[i].path + " = " + format_number(values[i]);
  return s;
}

}  // namespace

Evaluation evaluate_on_campaign(const TunePlan& plan, const CampaignSpec& campaign, const std::vector<double>& values,
                                const EvaluationOptions& o) {
  Evaluation e;
  e.x = values;
  // The base with the overrides already applied and the candidate written in: the campaign
  // then draws its samples on it exactly as on the untuned base.
  CampaignSpec spec = campaign;
  spec.scenario = plan.scenario_with(values);
  spec.dt.reset();
  spec.duration.reset();
  spec.controller.reset();
  std::optional<Campaign> c;
  try {
    c.emplace(spec, o.plugins);
  } catch (const Refusal& r) {
    e.reason = "the candidate's scenario is invalid: " + to_string(r.error());
    return e;
  }
  std::string rows;
  if (o.slurm) {
    try {
      rows = run_campaign_on_slurm(*o.slurm, *c, o.slurm_dir, o.stop, o.plugins);
    } catch (const SlurmInterrupted&) {
      throw TuneInterrupted{};
    }
  } else {
    ScheduleRequest req;
    req.campaign = &*c;
    req.jobs = o.jobs;
    req.stop = o.stop;
    if (o.on_sample) req.on_progress = [&](const Progress& p) { o.on_sample(p.done, p.total); };
    const ScheduleOutcome out = run_samples(req, [&](std::uint64_t, const std::string& r) { rows += r; });
    if (out.interrupted) {
      if (!out.error.empty()) throw std::runtime_error(out.error);
      throw TuneInterrupted{};
    }
  }
  const std::vector<std::string> header = split_csv_line(results_header(c->columns()));
  const std::size_t status = column_of(header, "status"), message = column_of(header, "message"),
                    objective = column_of(header, plan.spec().objective);
  std::vector<std::size_t> bounded;
  for (const TuneConstraint& k : plan.constraints()) bounded.push_back(column_of(header, k.metric));
  e.constraints.assign(bounded.size(), -std::numeric_limits<double>::infinity());
  std::vector<double> values_of_objective;
  std::istringstream in(rows);
  std::string line;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split_csv_line(line);
    ++e.stats.count;
    if (f[status] != "finished") {
      (f[status] == "diverged" ? e.stats.diverged : e.stats.invalid) += 1;
      if (e.reason.empty()) e.reason = "sample " + f[0] + " " + f[status] + (f[message].empty() ? "" : ": " + f[message]);
      continue;
    }
    ++e.stats.finished;
    values_of_objective.push_back(cell_number(f[objective]));
    for (std::size_t k = 0; k < bounded.size(); ++k) e.constraints[k] = std::max(e.constraints[k], cell_number(f[bounded[k]]));
  }
  if (!values_of_objective.empty()) {
    std::sort(values_of_objective.begin(), values_of_objective.end());
    e.stats.worst = values_of_objective.back();
    e.stats.p95 = percentile_of_sorted(values_of_objective, 0.95);
    e.stats.p50 = percentile_of_sorted(values_of_objective, 0.5);
    e.stats.mean = aggregate("mean", values_of_objective);
    e.objective = aggregate(plan.spec().over, values_of_objective);
    e.values = values_of_objective;
  }
  if (!e.reason.empty()) return e;
  if (!std::isfinite(e.objective)) {
    e.reason = plan.spec().objective + " is not a finite number";
    return e;
  }
  for (std::size_t k = 0; k < bounded.size(); ++k)
    if (!(e.constraints[k] <= plan.constraints()[k].limit)) {
      e.reason = plan.constraints()[k].metric + " = " + format_number(e.constraints[k]) + " breaks " + plan.constraints()[k].metric +
                 " <= " + format_number(plan.constraints()[k].limit);
      return e;
    }
  e.feasible = true;
  return e;
}

NominalRun run_nominal(const TunePlan& plan, const std::vector<double>& values, bool tuned) {
  Scenario sc = codec::scenario_from_json(plan.scenario_with(values));
  if (tuned) {
    sc.description = "tuned by hstsim tune (" + std::string(plan.optimizer().name) + ", " + plan.spec().objective + " over " +
                     plan.spec().over + "): " + candidate_text(plan, values);
    sc.name = sc.name + " tuned";
  }
  NominalRun out;
  out.scenario = codec::scenario_to_json(sc);
  const runtime::HeadlessRun run = runtime::run_headless(sc, [](const Simulation&) {});
  out.metrics = codec::run_report_to_json(sc, run, 0.0);
  out.metrics.erase("wall_s");
  out.metrics.erase("steps_per_second");
  return out;
}

}  // namespace hstsim::study
