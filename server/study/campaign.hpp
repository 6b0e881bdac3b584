#pragma once
// A campaign checked and ready to run: every path resolved against the base scenario, every
// distribution parsed and matched to its field's type, the sample design fixed. Immutable and
// safe to share between worker threads.
//
// The design. Grids make a full factorial; random distributions are drawn on top of it:
//   G = the product of the grid sizes (1 without grids), N = spec.samples (random draws per grid
//   point; 1 when only grids are given), total = G x N samples, numbered i = 0 .. total-1.
//   Sample i is grid point c = i / N (mixed radix over the grids in the order given, the first
//   grid the slowest) and random replicate r = i mod N. Its random draws come from the streams
//   (seed, r, k) of counter_rng.hpp, k the index of the vary entry: every grid point sees the
//   same N random draws (common random numbers, so that differences between grid points are the
//   grid's effect, not the luck of the draw), and sample i depends on nothing but the seed and i.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "server/codec/comparison.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/study/campaign_spec.hpp"
#include "server/study/distribution.hpp"
#include "server/study/results_table.hpp"
#include "server/study/scenario_path.hpp"

namespace hstsim::study {

/// Which share of a campaign a process runs: the samples i with i mod count == index.
struct Shard {
  std::uint64_t index = 0;  // 0 .. count-1
  std::uint64_t count = 1;
  bool operator==(const Shard&) const = default;
  bool owns(std::uint64_t sample) const { return sample % count == index; }
  /// How many of `total` samples it owns.
  std::uint64_t size(std::uint64_t total) const { return total / count + (index < total % count ? 1 : 0); }
  /// Its k-th sample.
  std::uint64_t sample(std::uint64_t k) const { return index + k * count; }
};

/// "i/N", 0 <= i < N. Throws Refusal at "--shard".
Shard parse_shard(const std::string& text);

/// The kind of scenario field a path names, from its value in the complete form.
enum class FieldKind { real, integer, text, boolean };

class Campaign {
 public:
  /// Checks the spec: the overrides (as `hstsim run` does), every path (it must name a number,
  /// an enumerated string or a boolean of the base scenario), every distribution (syntax, range,
  /// and that it fits the field: integers for integer fields, words for enumerations), the
  /// design's size. Throws Refusal listing every mistake, each naming its argument.
  /// `plugins` opens a plugin controller's library (none: one is refused, as by a server).
  explicit Campaign(CampaignSpec spec, codec::PluginLoader plugins = {});

  const CampaignSpec& spec() const { return spec_; }
  /// The spec asks for results.mat.
  bool wants_mat() const { return std::find(spec_.formats.begin(), spec_.formats.end(), "mat") != spec_.formats.end(); }
  /// The base scenario with the overrides applied, complete form.
  const nlohmann::json& base() const { return base_; }
  std::uint64_t total() const { return total_; }
  std::uint64_t grid_points() const { return grid_points_; }
  std::uint64_t samples_per_point() const { return per_point_; }
  /// The results columns of the drawn values, in vary order.
  std::vector<std::string> columns() const;
  /// What those columns hold: a drawn word or boolean is text, a drawn number a number.
  std::vector<ColumnKind> column_kinds() const;
  FieldKind field_kind(std::size_t vary) const { return targets_[vary].kind; }
  const Distribution& distribution(std::size_t vary) const { return targets_[vary].dist; }

  /// Rows per sample in results.csv: one per controller run on it, the scenario's own (or the
  /// --controller override) or each of the compare list's; everything downstream (resume, merge,
  /// summary per controller) counts by this.
  std::uint64_t rows_per_sample() const { return compare_names_.empty() ? 1 : compare_names_.size(); }
  /// The names of the compared runs, in the list's order (empty without a compare list).
  const std::vector<std::string>& compare_names() const { return compare_names_; }
  /// The runs of a sample's scenario (from scenario_json()): each compared controller on its own
  /// copy, named as in the list; or the scenario alone, named for its controller kind. Throws
  /// Refusal when the drawn scenario is invalid.
  std::vector<codec::ComparedRun> runs(const nlohmann::json& scenario) const;
  /// The names runs() gives its runs, without building them: what the rows of a sample whose
  /// drawn scenario is invalid are named.
  std::vector<std::string> run_names(const nlohmann::json& scenario) const;

  /// The values of sample i (i < total()), one per vary entry, as written into the scenario.
  std::vector<nlohmann::json> draws(std::uint64_t sample) const;
  /// The base scenario with `values` (from draws()) written at every path.
  nlohmann::json scenario_json(const std::vector<nlohmann::json>& values) const;

 private:
  struct Target {
    std::vector<std::vector<PathStep>> paths;
    Distribution dist;
    FieldKind kind = FieldKind::real;
    std::uint64_t radix = 1;  // grids: the number of grid points of the grids after this one
  };
  /// The construction's steps; each adds what it refuses to `errors`, except read_base(), which
  /// throws at once (nothing else can be judged without a valid base).
  void read_base();
  /// Each --vary's paths and distribution, checked on the base; whether a distribution did not
  /// parse (the design cannot tell then whether it draws at random).
  bool read_targets(std::vector<Error>& errors);
  void check_outputs(std::vector<Error>& errors) const;
  /// The grids' full factorial crossed with the random draws: grid_points_, per_point_, total_.
  void lay_out_design(bool undrawn, std::vector<Error>& errors);
  CampaignSpec spec_;
  codec::PluginLoader plugins_;
  nlohmann::json base_;
  std::vector<Target> targets_;
  std::uint64_t grid_points_ = 1, per_point_ = 1, total_ = 1;
  std::vector<std::string> compare_names_;
};

}  // namespace hstsim::study
