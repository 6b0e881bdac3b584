#include "server/study/tune_plan.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>

#include "server/codec/json_reader.hpp"
#include "server/study/results_table.hpp"

namespace hstsim::study {

using nlohmann::json;

namespace {

// NLopt's initial designs: BOBYQA interpolates 2n+1 points, COBYLA and Sbplx start from a
// simplex of n+1, CRS2 from a population of 10(n+1) and ISRES of 20(n+1) (NLopt's defaults).
const std::vector<OptimizerInfo> kOptimizers = {
    {"bobyqa", false, false}, {"cobyla", true, false}, {"sbplx", false, false},
    {"crs2", false, true},    {"isres", true, true},
};

bool parse_double(const std::string& text, double& out) {
  const auto b = text.find_first_not_of(' '), e = text.find_last_not_of(' ');
  if (b == std::string::npos) return false;
  const char* first = text.data() + b;
  const char* last = text.data() + e + 1;
  const auto r = std::from_chars(first, last, out);
  return r.ec == std::errc() && r.ptr == last && std::isfinite(out);
}

/// Metrics a tune may minimise or bound: results.csv's, but the counters and times.
bool is_tunable_metric(const std::string& m) {
  const auto& all = result_metric_columns();
  return m != "refused_commands" && m != "diverged_at" && m != "steps" && m != "sim_time" &&
         std::find(all.begin(), all.end(), m) != all.end();
}

std::string metric_names() {
  std::string names;
  for (const std::string& m : result_metric_columns())
    if (is_tunable_metric(m)) names += (names.empty() ? "" : ", ") + m;
  return names;
}

void note(std::vector<Error>& errors, const Refusal& e) { errors.insert(errors.end(), e.errors().begin(), e.errors().end()); }

}  // namespace

std::uint64_t OptimizerInfo::min_budget(std::size_t n) const {
  const std::string k = name;
  if (k == "bobyqa") return 2 * n + 2;
  if (k == "crs2") return 10 * (n + 1) + 1;
  if (k == "isres") return 20 * (n + 1) + 1;
  return n + 2;
}

const std::vector<OptimizerInfo>& optimizer_table() { return kOptimizers; }

double TuneParam::value_at(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  // Both ends exact, so that a bound the optimizer reaches is the bound as written.
  if (u == 0.0) return lo;
  if (u == 1.0) return hi;
  if (scale == ParamScale::log) return std::clamp(std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * u), lo, hi);
  return std::clamp(lo + (hi - lo) * u, lo, hi);
}

double TuneParam::unit_of(double value) const {
  if (scale == ParamScale::log) return std::clamp((std::log(value) - std::log(lo)) / (std::log(hi) - std::log(lo)), 0.0, 1.0);
  return std::clamp((value - lo) / (hi - lo), 0.0, 1.0);
}

TuneParam parse_tune_param(const std::string& text, const std::string& origin) {
  TuneParam p;
  p.origin = origin;
  const auto eq = text.find('=');
  const auto open = text.find('(', eq == std::string::npos ? 0 : eq);
  const auto comma = text.find(',', open == std::string::npos ? 0 : open);
  const auto close = text.rfind(')');
  if (eq == std::string::npos || eq == 0 || open == std::string::npos || comma == std::string::npos ||
      close == std::string::npos || close < comma || close + 1 != text.size())
    throw Refusal(origin, "expected PATH=lin(lo,hi) or PATH=log(lo,hi), e.g. controller.r1=log(0.1,10)");
  p.path = text.substr(0, eq);
  const std::string scale = text.substr(eq + 1, open - eq - 1);
  std::vector<Error> errors;
  if (scale == "lin") p.scale = ParamScale::lin;
  else if (scale == "log") p.scale = ParamScale::log;
  else errors.push_back({ErrorKind::invalid, origin, "\"" + scale + "\" is not a scale: lin or log"});
  const bool lo_ok = parse_double(text.substr(open + 1, comma - open - 1), p.lo);
  const bool hi_ok = parse_double(text.substr(comma + 1, close - comma - 1), p.hi);
  if (!lo_ok || !hi_ok) errors.push_back({ErrorKind::invalid, origin, "the bounds must be finite numbers"});
  else if (!(p.lo < p.hi)) errors.push_back({ErrorKind::invalid, origin, "the bounds are the wrong way: lo must be less than hi"});
  else if (p.scale == ParamScale::log && !(p.lo > 0.0)) errors.push_back({ErrorKind::invalid, origin, "log(lo,hi) needs 0 < lo"});
  try {
    p.steps = parse_scenario_path(p.path, origin);
  } catch (const Refusal& e) {
    note(errors, e);
  }
  if (!errors.empty()) throw Refusal(std::move(errors));
  return p;
}

TuneConstraint parse_tune_constraint(const std::string& text, const std::string& origin) {
  TuneConstraint c;
  c.origin = origin;
  const auto le = text.find("<=");
  if (le == std::string::npos || le == 0) throw Refusal(origin, "expected METRIC<=VALUE, e.g. max_abs_F<=1.2e6");
  const std::string name = text.substr(0, le);
  const auto b = name.find_first_not_of(' '), e = name.find_last_not_of(' ');
  if (b != std::string::npos) c.metric = name.substr(b, e - b + 1);
  if (!parse_double(text.substr(le + 2), c.limit)) throw Refusal(origin, "the bound after <= must be a finite number");
  return c;
}

TunePlan::TunePlan(TuneSpec spec, codec::PluginLoader plugins) : spec_(std::move(spec)) {
  std::vector<Error> errors;
  // What needs no scenario first, so that a broken campaign does not hide the other mistakes.
  std::vector<TuneParam> parsed;
  std::set<std::string> seen;
  if (spec_.params.empty()) errors.push_back({ErrorKind::invalid, "--param", "is required: the fields to tune, PATH=lin(lo,hi)"});
  for (const std::string& text : spec_.params) {
    const std::string origin = "--param " + text;
    try {
      TuneParam p = parse_tune_param(text, origin);
      if (!seen.insert(p.path).second) throw Refusal(origin, p.path + " is tuned twice");
      parsed.push_back(std::move(p));
    } catch (const Refusal& e) {
      note(errors, e);
    }
  }
  if (!is_tunable_metric(spec_.objective))
    errors.push_back({ErrorKind::invalid, "--objective", "\"" + spec_.objective + "\" is not a metric (" + metric_names() + ")"});
  if (spec_.over != "max" && spec_.over != "p95" && spec_.over != "mean")
    errors.push_back({ErrorKind::invalid, "--over", "\"" + spec_.over + "\": must be max, p95 or mean"});
  for (const std::string& text : spec_.constraints) {
    const std::string origin = "--constraint " + text;
    try {
      TuneConstraint c = parse_tune_constraint(text, origin);
      if (!is_tunable_metric(c.metric)) throw Refusal(origin, "\"" + c.metric + "\" is not a metric (" + metric_names() + ")");
      constraints_.push_back(std::move(c));
    } catch (const Refusal& e) {
      note(errors, e);
    }
  }
  check_optimizer(errors);
  validation_ = spec_.campaign;
  validation_.seed = spec_.validate_seed.value_or(spec_.campaign.seed + 1);
  if (spec_.validate_samples) validation_.samples = *spec_.validate_samples;
  if (spec_.validate_samples && *spec_.validate_samples == 0)
    errors.push_back({ErrorKind::invalid, "--validate-samples", "must be at least 1"});
  if (validation_.seed == spec_.campaign.seed)
    errors.push_back({ErrorKind::invalid, "--validate-seed",
                      "is the campaign's own seed: the validation would rerun the faults the tune has seen"});
  if (!spec_.campaign.compare.empty())
    errors.push_back({ErrorKind::invalid, "campaign.compare", "a tune runs one controller: remove the compare list"});
  try {
    campaign_.emplace(spec_.campaign, plugins);
  } catch (const Refusal& e) {
    for (const Error& err : e.errors()) errors.push_back(under("campaign", err));
    throw Refusal(std::move(errors));
  }
  resolve_params(std::move(parsed), errors);
  if (!errors.empty()) throw Refusal(std::move(errors));
}

void TunePlan::check_optimizer(std::vector<Error>& errors) {
  for (const OptimizerInfo& o : kOptimizers)
    if (spec_.optimizer == o.name) optimizer_ = &o;
  if (!optimizer_) {
    std::string names;
    for (const OptimizerInfo& o : kOptimizers) names += (names.empty() ? "" : ", ") + std::string(o.name);
    errors.push_back({ErrorKind::invalid, "--optimizer", "\"" + spec_.optimizer + "\" is not an optimizer (" + names + ")"});
    return;
  }
  if (!spec_.constraints.empty() && !optimizer_->constraints)
    errors.push_back({ErrorKind::invalid, "--constraint",
                      std::string(optimizer_->name) + " takes no constraints: use cobyla or isres, or drop the constraints"});
  if (std::string(optimizer_->name) == "bobyqa" && spec_.params.size() == 1)
    errors.push_back({ErrorKind::invalid, "--optimizer", "bobyqa needs at least two parameters: use cobyla or sbplx for one"});
  const std::uint64_t need = optimizer_->min_budget(std::max<std::size_t>(1, spec_.params.size()));
  if (spec_.budget == 0)
    errors.push_back({ErrorKind::invalid, "--budget", "is required: how many evaluations (campaigns) the tune may run"});
  else if (spec_.budget < need)
    errors.push_back({ErrorKind::invalid, "--budget",
                      std::to_string(spec_.budget) + " is below what " + optimizer_->name + " needs with " +
                          std::to_string(spec_.params.size()) + " parameters: at least " + std::to_string(need)});
}

void TunePlan::resolve_params(std::vector<TuneParam> parsed, std::vector<Error>& errors) {
  std::set<std::string> varied;
  for (const VarySpec& v : spec_.campaign.vary) varied.insert(v.paths.begin(), v.paths.end());
  const json& base = campaign_->base();
  for (TuneParam& p : parsed) {
    try {
      if (varied.count(p.path)) throw Refusal(p.origin, p.path + " is drawn by the campaign: it cannot be tuned too");
      json copy = base;
      const json& leaf = field_at(copy, p.steps, p.path, p.origin);
      if (leaf.is_null())
        throw Refusal(p.origin, p.path + " is unset in the scenario (it scales with the train): set it in the scenario to tune it");
      if (!leaf.is_number_float())
        throw Refusal(p.origin, p.path + " is " + (leaf.is_number() ? std::string("an integer field") : codec::type_name(leaf)) +
                                    ", not a number field: only number fields can be tuned");
      p.start = leaf.get<double>();
      if (p.start < p.lo || p.start > p.hi)
        throw Refusal(p.origin, p.path + " starts at " + format_number(p.start) + ", outside [" + format_number(p.lo) + ", " +
                                    format_number(p.hi) + "]: widen the range or set the start in the scenario");
      params_.push_back(std::move(p));
    } catch (const Refusal& e) {
      note(errors, e);
    }
  }
}

std::vector<double> TunePlan::start() const {
  std::vector<double> x;
  for (const TuneParam& p : params_) x.push_back(p.start);
  return x;
}

json TunePlan::scenario_with(const std::vector<double>& values) const {
  json j = campaign_->base();
  for (std::size_t i = 0; i < params_.size(); ++i) field_at(j, params_[i].steps, params_[i].path, params_[i].origin) = values[i];
  return j;
}

}  // namespace hstsim::study
