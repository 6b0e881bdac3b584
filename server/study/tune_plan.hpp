#pragma once
// A tune checked and ready to run: every parameter's path resolved on the campaign's base
// scenario (any number field of the complete form, the gains of gain_table() under "controller"
// among them), its range and scale parsed; the objective and the constraints matched to the
// results metrics; the optimizer and its budget. The construction refuses every mistake at
// once, each naming its argument, before anything runs.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "server/study/campaign.hpp"
#include "server/study/tune_spec.hpp"

namespace hstsim::study {

enum class ParamScale { lin, log };

/// One tuned field: `path=lin(lo,hi)` or `path=log(lo,hi)`.
struct TuneParam {
  std::string path;
  std::vector<PathStep> steps;
  ParamScale scale = ParamScale::lin;
  double lo = 0.0, hi = 0.0;
  double start = 0.0;  // its value in the base scenario: the optimizer's starting point
  std::string origin;  // "--param ..." or "params[1]"

  /// The value at u in [0, 1] of the range (lin: lo + (hi - lo) u; log: geometric).
  double value_at(double u) const;
  /// The inverse of value_at.
  double unit_of(double value) const;
};

/// `METRIC<=VALUE`: the metric's largest value over the samples must not exceed VALUE.
struct TuneConstraint {
  std::string metric;
  double limit = 0.0;
  std::string origin;
};

/// The optimizers: NLopt's, by the names a tune takes.
struct OptimizerInfo {
  const char* name;
  bool constraints;  // takes inequality constraints itself
  bool global;       // draws random numbers (the seed matters)
  /// The fewest evaluations it needs with n parameters to do anything (its initial design).
  std::uint64_t min_budget(std::size_t n) const;
};
const std::vector<OptimizerInfo>& optimizer_table();

/// `PATH=lin(lo,hi)` / `PATH=log(lo,hi)`, syntax and range only. Throws Refusal at `origin`.
TuneParam parse_tune_param(const std::string& text, const std::string& origin);
/// `METRIC<=VALUE`, syntax only. Throws Refusal at `origin`.
TuneConstraint parse_tune_constraint(const std::string& text, const std::string& origin);

class TunePlan {
 public:
  /// Checks the spec; throws Refusal listing every mistake. `plugins` as for a campaign.
  explicit TunePlan(TuneSpec spec, codec::PluginLoader plugins = {});

  const TuneSpec& spec() const { return spec_; }
  const Campaign& campaign() const { return *campaign_; }
  const std::vector<TuneParam>& params() const { return params_; }
  const std::vector<TuneConstraint>& constraints() const { return constraints_; }
  const OptimizerInfo& optimizer() const { return *optimizer_; }
  /// The validation campaign: the tuning campaign's spec with the validation seed and samples.
  const CampaignSpec& validation() const { return validation_; }
  std::vector<double> start() const;

  /// The campaign's base scenario (complete form) with `values` written at the params' paths.
  nlohmann::json scenario_with(const std::vector<double>& values) const;

 private:
  void check_optimizer(std::vector<Error>& errors);
  void resolve_params(std::vector<TuneParam> parsed, std::vector<Error>& errors);
  TuneSpec spec_;
  std::optional<Campaign> campaign_;
  std::vector<TuneParam> params_;
  std::vector<TuneConstraint> constraints_;
  const OptimizerInfo* optimizer_ = nullptr;
  CampaignSpec validation_;
};

}  // namespace hstsim::study
