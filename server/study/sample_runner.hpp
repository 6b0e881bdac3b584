#pragma once
// One sample of a campaign: draw its values, build and validate its scenario, run it headless
// under each controller, and turn each run into a results row. A sample never throws for what
// its scenario does: a scenario that fails validation is an `invalid` row, a divergence a
// `diverged` row, any other failure of the run an `error` row.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <string>

#include "engine/core/scenario.hpp"
#include "server/study/campaign.hpp"

namespace hstsim::study {

struct SampleResult {
  std::string rows;  // the results rows, each with its newline
  int failed = 0;    // rows that are not `finished`
};

/// Thrown by run_sample when `interrupted` turned true while a run was going on: the sample is
/// not finished and nothing of it may be kept.
struct SampleInterrupted {};

/// Runs sample `sample` (< campaign.total()). `interrupted` is polled at every output time of
/// the runs (every 0.1 s of simulated time in the presets).
SampleResult run_sample(const Campaign& campaign, std::uint64_t sample, const std::function<bool()>& interrupted);

/// The scenario of a sample as a file `hstsim run` reproduces its row from: the complete form
/// with that row's controller (in a comparison, the run named `controller`), named
/// "<base> sample <i>", its description listing the drawn values. Throws Refusal when
/// the drawn scenario is invalid.
nlohmann::json sample_scenario_file(const Campaign& campaign, std::uint64_t sample, const std::string& controller = "");

}  // namespace hstsim::study
