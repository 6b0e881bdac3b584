#include "server/study/tune_directory.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "hstsim_version.hpp"
#include "server/codec/text_file.hpp"
#include "server/study/results_file.hpp"
#include "server/study/results_table.hpp"
#include "server/study/tune_evaluation.hpp"
#include "server/study/tune_plots.hpp"

namespace hstsim::study {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kSpecFile = "tune.json";
constexpr const char* kTableFile = "tune.csv";
constexpr const char* kScenarioFile = "tuned.scenario.json";

std::string in_dir(const std::string& dir, const char* file) { return (fs::path(dir) / file).string(); }

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json stats_json(const TunePlan& plan, const Evaluation& e) {
  json bounded = json::object();
  for (std::size_t k = 0; k < plan.constraints().size() && k < e.constraints.size(); ++k)
    bounded[plan.constraints()[k].metric] = number_or_null(e.constraints[k]);
  return {{"objective", number_or_null(e.objective)},
          {"constraints", bounded},
          {"worst", number_or_null(e.stats.worst)},
          {"p95", number_or_null(e.stats.p95)},
          {"p50", number_or_null(e.stats.p50)},
          {"mean", number_or_null(e.stats.mean)},
          {"samples", e.stats.count},
          {"finished", e.stats.finished},
          {"diverged", e.stats.diverged},
          {"invalid", e.stats.invalid},
          {"feasible", e.feasible},
          {"reason", e.reason}};
}

json values_json(const TunePlan& plan, const std::vector<double>& x) {
  json j = json::object();
  for (std::size_t i = 0; i < x.size(); ++i) j[plan.params()[i].path] = x[i];
  return j;
}

std::string bool_text(bool b) { return b ? "true" : "false"; }

double read_cell(const std::string& s, const std::string& what) {
  if (s.empty() || s == "nan") return std::numeric_limits<double>::quiet_NaN();
  std::size_t end = 0;
  const double v = std::stod(s, &end);
  if (end != s.size()) throw std::runtime_error(what + ": \"" + s + "\" is not a number");
  return v;
}

std::uint64_t read_count(const std::string& s, const std::string& what) {
  std::size_t end = 0;
  const unsigned long long v = std::stoull(s, &end);
  if (end != s.size()) throw std::runtime_error(what + ": \"" + s + "\" is not a count");
  return v;
}

void claim_directory(const std::string& dir) {
  if (fs::exists(in_dir(dir, kSpecFile)) || fs::exists(in_dir(dir, kTableFile)))
    throw Refusal("--out", dir + " holds a tune already: go on with --resume " + dir + ", or choose another directory");
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Refusal("--out", "cannot create " + dir + ": " + ec.message());
}

json record_json(const TunePlan& plan) {
  TuneSpec spec = plan.spec();
  spec.hstsim_version = kVersion;
  return {{"hstsim_version", kVersion}, {"spec", tune_spec_to_json(spec)}};
}

/// The tune from `prior` evaluations on: optimizer, table, report.
TuneResult run_tune(const TunePlan& plan, const std::string& dir, std::vector<Evaluation> prior, ResultsWriter& table,
                    const TuneOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  TuneResult result;
  TuneProgress& p = result.progress;
  p.budget = plan.spec().budget;
  p.on_slurm = o.slurm.has_value();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  EvaluationOptions eo;
  eo.jobs = o.jobs;
  eo.stop = o.stop;
  eo.plugins = o.plugins;
  eo.on_sample = [&](std::uint64_t done, std::uint64_t total) {
    p.samples_done = done;
    p.samples = total;
    p.elapsed_s = elapsed();
    if (o.on_progress) o.on_progress(p);
  };
  if (o.slurm) eo.slurm = &*o.slurm;
  auto on = [&](const std::string& label) -> const EvaluationOptions& {
    eo.slurm_dir = (fs::path(dir) / "slurm" / label).string();
    // A job array reports no samples: the progress says, as the array is submitted, what runs.
    if (o.slurm && o.on_progress) o.on_progress(p);
    return eo;
  };
  OptimizeRequest req;
  req.plan = &plan;
  req.replay = std::move(prior);
  req.evaluate = [&](const std::vector<double>& x) {
    return evaluate_on_campaign(plan, plan.spec().campaign, x, on("evaluation-" + std::to_string(p.evaluations)));
  };
  req.stopped = [&] { return o.stop && o.stop->load(); };
  req.on_evaluation = [&](std::size_t k, const Evaluation& e, bool replayed) {
    if (!replayed) {
      table.write(tune_csv_row(k, e));
      ++p.ran;
    }
    p.evaluations = k + 1;
    if (e.feasible && (!std::isfinite(p.best) || e.objective < p.best)) p.best = e.objective;
    p.elapsed_s = elapsed();
    if (o.on_progress) o.on_progress(p);
  };
  const OptimizeOutcome out = optimize(req);
  table.close();
  const double tuning_wall_s = elapsed();
  result.ended = out.ended;
  if (out.interrupted) return result;

  // The report: the start and the best side by side.
  const std::vector<double> start = plan.start();
  json report = json::object();
  json record = record_json(plan);
  record["optimizer"] = plan.optimizer().name;
  record["seed"] = plan.spec().seed;
  record["evaluations"] = out.evaluations.size();
  record["ended"] = out.ended;
  record["start"] = values_json(plan, start);
  p.phase = "validating";
  auto tuning_of = [&](const std::vector<double>& x, bool tuned) {
    for (const Evaluation& e : out.evaluations)
      if (e.x == x) return e;
    return evaluate_on_campaign(plan, plan.spec().campaign, x, on(tuned ? "tuning-best" : "tuning-start"));
  };
  Evaluation start_validation, best_validation;
  auto side = [&](const std::vector<double>& x, bool tuned) {
    json s = json::object();
    s["values"] = values_json(plan, x);
    s["tuning"] = stats_json(plan, tuning_of(x, tuned));
    (tuned ? best_validation : start_validation) =
        evaluate_on_campaign(plan, plan.validation(), x, on(tuned ? "validation-best" : "validation-start"));
    s["validation"] = stats_json(plan, tuned ? best_validation : start_validation);
    NominalRun nominal = run_nominal(plan, x, tuned);
    s["nominal"] = nominal.metrics;
    if (tuned) codec::write_text_file(in_dir(dir, kScenarioFile), nominal.scenario.dump(2) + "\n");
    return s;
  };
  try {
    report["start"] = side(start, false);
    if (out.best >= 0) {
      const Evaluation& best = out.evaluations[static_cast<std::size_t>(out.best)];
      record["best"] = {{"evaluation", out.best}, {"values", values_json(plan, best.x)}, {"objective", best.objective}};
      report["best"] = side(best.x, true);
    } else {
      record["best"] = nullptr;
    }
  } catch (const TuneInterrupted&) {
    return result;  // tune.csv is whole; the report is written by --resume
  }
  record["validation"] = {{"seed", plan.validation().seed}, {"samples", plan.validation().samples}};
  record["report"] = report;
  // Wall times only here (never in tune.csv, which must not depend on the machine): the
  // optimizer's evaluations alone, and everything this call did.
  record["tuning_wall_s"] = tuning_wall_s;
  record["wall_s"] = elapsed();
  codec::write_text_file(in_dir(dir, kSpecFile), record.dump(2) + "\n");
  render::Renderer* renderer = o.renderer ? o.renderer() : nullptr;
  if (!renderer) {
    result.warnings.push_back("no plots: no off-screen renderer");
  } else if (out.best >= 0) {
    try {
      write_tune_plots(plan, out.evaluations, start_validation, best_validation, dir, *renderer);
    } catch (const std::exception& e) {
      result.warnings.push_back(std::string("no plots: ") + e.what());
    }
  }
  result.complete = true;
  result.feasible = out.best >= 0;
  return result;
}

}  // namespace

namespace {

/// Appends ",text" (GCC 12 warns wrongly of overlap on "," + string).
void cell(std::string& row, const std::string& text) {
  row += ',';
  row += text;
}

}  // namespace

std::string tune_csv_header(const TunePlan& plan) {
  std::string h = "evaluation";
  for (const TuneParam& p : plan.params()) cell(h, csv_field(p.path));
  cell(h, "objective");
  for (const TuneConstraint& c : plan.constraints()) cell(h, csv_field(c.metric + "<=" + format_number(c.limit)));
  cell(h, "worst,p95,p50,mean,samples,finished,diverged,invalid,feasible,reason");
  return h;
}

std::string tune_csv_row(std::size_t index, const Evaluation& e) {
  std::string r = std::to_string(index);
  for (double v : e.x) cell(r, format_number(v));
  cell(r, format_number(e.objective));
  for (double v : e.constraints) cell(r, format_number(v));
  for (double v : {e.stats.worst, e.stats.p95, e.stats.p50, e.stats.mean}) cell(r, format_number(v));
  for (std::uint64_t v : {e.stats.count, e.stats.finished, e.stats.diverged, e.stats.invalid}) cell(r, std::to_string(v));
  cell(r, bool_text(e.feasible));
  cell(r, csv_field(e.reason));
  r += '\n';
  return r;
}

Evaluation tune_csv_parse(const TunePlan& plan, const std::string& row) {
  const std::vector<std::string> f = split_csv_line(row);
  const std::size_t n = plan.params().size(), m = plan.constraints().size();
  const std::string what = "tune.csv row \"" + row.substr(0, 40) + "\"";
  if (f.size() != 1 + n + 1 + m + 10) throw std::runtime_error(what + ": not a row of this tune");
  Evaluation e;
  std::size_t k = 1;
  for (std::size_t i = 0; i < n; ++i) e.x.push_back(read_cell(f[k++], what));
  e.objective = read_cell(f[k++], what);
  for (std::size_t i = 0; i < m; ++i) e.constraints.push_back(read_cell(f[k++], what));
  e.stats.worst = read_cell(f[k++], what);
  e.stats.p95 = read_cell(f[k++], what);
  e.stats.p50 = read_cell(f[k++], what);
  e.stats.mean = read_cell(f[k++], what);
  e.stats.count = read_count(f[k++], what);
  e.stats.finished = read_count(f[k++], what);
  e.stats.diverged = read_count(f[k++], what);
  e.stats.invalid = read_count(f[k++], what);
  if (f[k] != "true" && f[k] != "false") throw std::runtime_error(what + ": feasible must be true or false");
  e.feasible = f[k++] == "true";
  e.reason = f[k];
  return e;
}

TuneResult start_tune(const TuneSpec& spec, const std::string& dir, const TuneOptions& options) {
  TuneSpec s = spec;
  s.hstsim_version.clear();
  const TunePlan plan(s, options.plugins);
  claim_directory(dir);
  codec::write_text_file(in_dir(dir, kSpecFile), record_json(plan).dump(2) + "\n");
  ResultsWriter table(in_dir(dir, kTableFile), tune_csv_header(plan));
  return run_tune(plan, dir, {}, table, options);
}

TuneResult resume_tune(const std::string& dir, const TuneOptions& options) {
  const std::string file = in_dir(dir, kSpecFile);
  const json j = read_json_file(file, "--resume", dir + " holds no tune (no readable " + file + ")");
  if (!j.is_object() || !j.contains("spec")) throw Refusal("--resume", file + " has no spec");
  TuneSpec spec;
  try {
    spec = tune_spec_from_json(j.at("spec"), dir);
  } catch (const Refusal& e) {
    throw Refusal("--resume", file + ": " + to_string(e.error()));
  }
  spec.hstsim_version.clear();
  const TunePlan plan(spec, options.plugins);
  const std::string path = in_dir(dir, kTableFile), tmp = path + ".resume";
  std::vector<Evaluation> prior;
  std::string rows;
  {
    ResultsReader in(path);
    if (in.header() != tune_csv_header(plan)) throw std::runtime_error(path + ": its columns are not this tune's");
    std::string row;
    while (in.next(row)) {
      Evaluation e = tune_csv_parse(plan, row);
      if (read_count(split_csv_line(row).front(), path) != prior.size())
        throw std::runtime_error(path + ": the evaluations are not numbered 0, 1, 2, ... at row " + std::to_string(prior.size()));
      prior.push_back(std::move(e));
      rows += row + "\n";
    }
  }
  // The complete rows again (a row cut short by a kill is dropped), then the new ones after them.
  ResultsWriter table(tmp, tune_csv_header(plan));
  table.write(rows);
  fs::rename(tmp, path);
  return run_tune(plan, dir, std::move(prior), table, options);
}

}  // namespace hstsim::study
