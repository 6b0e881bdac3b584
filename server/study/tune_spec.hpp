#pragma once
// What a tune is, as given on the command line (`hstsim tune --campaign C --param P=lin(a,b)
// ...`) or in a tune file (`--spec tune.json`), and as tune.json records it: the campaign whose
// samples every candidate runs, the fields tuned and their ranges, what is minimised and under
// which constraints, the optimizer, its budget and seed, the validation campaign. The command
// line and the file give the same strings ("controller.r1=log(0.1,10)", "max_abs_F<=1.2e6"),
// which tune_plan.hpp is the one parser of. How it is run (jobs, the directory) is not here: it
// never changes a result.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "server/study/campaign_spec.hpp"

namespace hstsim::study {

struct TuneSpec {
  CampaignSpec campaign;                 // the tuning set: its base scenario and drawn samples
  std::vector<std::string> params;       // "PATH=lin(lo,hi)" or "PATH=log(lo,hi)"
  std::string objective = "max_abs_e_after_100s";  // a results.csv metric
  std::string over = "max";              // max | p95 | mean over the campaign's samples
  std::vector<std::string> constraints;  // "METRIC<=VALUE", on the worst sample
  std::string optimizer = "bobyqa";      // bobyqa | cobyla | sbplx | crs2 | isres (NLopt)
  std::uint64_t budget = 0;              // evaluations; 0 = not given
  std::uint64_t seed = 1;                // of the stochastic optimizers (crs2, isres)
  std::optional<std::uint64_t> validate_seed;     // default: the campaign's seed + 1
  std::optional<std::uint64_t> validate_samples;  // default: the campaign's samples
  std::string hstsim_version;            // of the hstsim that wrote tune.json; empty when given by hand
  bool operator==(const TuneSpec&) const = default;
};

/// A tune file: "campaign" (a campaign file relative to `base_dir`, or a campaign object as
/// campaign.json holds it), "params", "objective", "over", "constraints", "optimizer", "budget",
/// "seed", "validate_seed", "validate_samples"; also "hstsim_version" as tune.json writes it.
/// Strict: unknown fields are refused. Throws Refusal (the campaign's own errors under "campaign").
TuneSpec tune_spec_from_json(const nlohmann::json& j, const std::string& base_dir);
/// Reads and parses a tune file. Throws Refusal at "--spec".
TuneSpec load_tune_spec(const std::string& file);
/// The campaign file `file`, its errors under `flag`.
CampaignSpec load_tune_campaign(const std::string& file, const std::string& flag);

/// The spec with the campaign embedded, readable back by tune_spec_from_json.
nlohmann::json tune_spec_to_json(const TuneSpec& spec);

}  // namespace hstsim::study
