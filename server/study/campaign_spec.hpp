#pragma once
// What a campaign is, as given on the command line (`hstsim batch --scenario X --vary ...`) or in a
// campaign file (`--spec`), and as recorded in the output's campaign.json: the base scenario, the
// fields varied and their distributions, the number of samples, the seed, the overrides of
// `hstsim run`. Nothing about how it is run (jobs, shards) belongs here: that never changes a result.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace hstsim::study {

/// One varied field (or several that take the same draw, e.g. the motor of three fault entries).
struct VarySpec {
  std::vector<std::string> paths;  // scenario field paths, each written with the draw
  std::string dist;                // the distribution as written, e.g. "uniform(100, 900)"
  std::string name;                // the results column; empty = the first path
  std::string origin;              // where it was given, for messages: "--vary ..." or "vary[2]"

  const std::string& column() const { return name.empty() ? paths.front() : name; }
  bool operator==(const VarySpec& o) const { return paths == o.paths && dist == o.dist && name == o.name; }
};

struct CampaignSpec {
  nlohmann::json scenario;           // the base scenario in its complete form (every field explicit)
  std::string scenario_source;       // the preset or file it was read from, for people
  std::optional<double> dt;          // s, overrides as `hstsim run` takes them
  std::optional<double> duration;    // s
  std::optional<std::string> controller;  // adaptive | fixed_gain | pid
  /// Controllers side by side on every sample, as a scenario's "compare" list: kind names or
  /// controller objects (server/INTERFACES.md, "Comparing controllers"); one results row each.
  /// Empty: the scenario's controller alone.
  nlohmann::json compare = nlohmann::json::array();
  std::uint64_t samples = 0;         // random draws per grid point; 0 = not given
  std::string samples_origin = "samples";  // where it was given, for messages: "samples" or "--samples"
  std::uint64_t seed = 1;
  std::vector<VarySpec> vary;
  int worst = 10;                    // worst samples kept as scenario files, per controller
  std::string rank_by = "max_abs_e_after_100s";  // the metric that ranks them and that the plots show
  /// The results files: "csv" (results.csv, always written: it is the campaign's record, which
  /// --resume and batch-merge read) and "mat" (results.mat beside it, from results.csv at the end).
  std::vector<std::string> formats = {"csv"};
  std::string mat_version = "5";     // of results.mat: 5, or 7.3 (HDF5) where matio has it
  std::string hstsim_version;        // of the hstsim that wrote the file; empty when given by hand
  bool operator==(const CampaignSpec& o) const = default;
};

/// `PATH[,PATH...]=DIST`, as --vary takes it. Throws Refusal at "--vary".
VarySpec parse_vary_argument(const std::string& arg);

/// The base scenario of a preset name or a scenario file, in its complete form; a "compare" list
/// in it goes to `*compare` (the complete form has none; without `compare` it is refused). Throws
/// Refusal (path "scenario" when it is neither, the field's path for a bad file).
nlohmann::json base_scenario_json(const std::string& file_or_preset, nlohmann::json* compare = nullptr);

/// A campaign file: "scenario" (a preset, a file relative to `base_dir`, or a scenario object),
/// "samples", "seed", "vary": [{"path": P | [P...], "dist": D, "name"?}], "dt", "duration",
/// "controller", "compare" (replaces the scenario's list), "worst", "rank_by", "formats"
/// (["csv"] or ["csv", "mat"]), "mat_version" ("5" or "7.3"); also "hstsim_version" and "total_samples" as campaign.json
/// writes them. Strict: unknown fields are refused. Throws Refusal.
CampaignSpec campaign_spec_from_json(const nlohmann::json& j, const std::string& base_dir);
/// Reads and parses a campaign file (JSON). Throws Refusal.
CampaignSpec load_campaign_spec(const std::string& file);

/// The JSON of a file; throws Refusal at `path` with `unreadable` when it cannot be
/// read, or naming the parser's position when it is not JSON.
nlohmann::json read_json_file(const std::string& file, const std::string& path, const std::string& unreadable);

/// The spec as campaign.json holds it (the scenario embedded), readable back by
/// campaign_spec_from_json. `total_samples` is written for people and ignored on reading.
nlohmann::json campaign_spec_to_json(const CampaignSpec& spec, std::uint64_t total_samples);

}  // namespace hstsim::study
