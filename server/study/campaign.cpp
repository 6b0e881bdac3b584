#include "server/study/campaign.hpp"

#include <algorithm>
#include <charconv>
#include <set>

#include "server/codec/json_reader.hpp"
#include "server/codec/mat_writer.hpp"
#include "server/codec/trace_format.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/study/results_table.hpp"

namespace hstsim::study {

using nlohmann::json;

namespace {

constexpr std::uint64_t kMaxSamples = 1'000'000'000;

const char* kind_words(FieldKind k) {
  switch (k) {
    case FieldKind::real: return "a number field: it takes uniform, loguniform, normal, int, grid or a choice of numbers";
    case FieldKind::integer: return "an integer field: it takes int(a,b), a choice of integers or a grid of integers";
    case FieldKind::text: return "an enumerated field: it takes choice(word, ...)";
    case FieldKind::boolean: return "a true/false field: it takes choice(true, false)";
  }
  return "";
}

bool fits(const Distribution& d, FieldKind k) {
  switch (k) {
    case FieldKind::real: return d.numeric();
    case FieldKind::integer: return d.integral();
    case FieldKind::text: return d.strings();
    case FieldKind::boolean: return d.booleans();
  }
  return false;
}

std::uint64_t parse_count(const std::string& s, bool& ok) {
  std::uint64_t v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  ok = r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty();
  return v;
}

json as_field_value(const json& v, FieldKind kind) {
  if (kind == FieldKind::real && v.is_number()) return v.get<double>();
  return v;
}

}  // namespace

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  bool ok_i = false, ok_n = false;
  Shard s;
  if (slash != std::string::npos) {
    s.index = parse_count(text.substr(0, slash), ok_i);
    s.count = parse_count(text.substr(slash + 1), ok_n);
  }
  if (!ok_i || !ok_n || s.count == 0)
    throw Refusal("--shard", "\"" + text + "\": expected i/N with 0 <= i < N (shards are numbered from 0)");
  if (s.index >= s.count)
    throw Refusal("--shard", "\"" + text + "\": shard " + std::to_string(s.index) + " of " +
                                 std::to_string(s.count) + " does not exist (0.." + std::to_string(s.count - 1) + ")");
  return s;
}

Campaign::Campaign(CampaignSpec spec, codec::PluginLoader plugins) : spec_(std::move(spec)), plugins_(std::move(plugins)) {
  read_base();
  std::vector<Error> errors;
  const bool undrawn = read_targets(errors);
  check_outputs(errors);
  lay_out_design(undrawn, errors);
  if (!errors.empty()) throw Refusal(std::move(errors));
}

void Campaign::read_base() {
  // The base: the overrides applied and checked as `hstsim run` checks them.
  // Nothing else can be checked without a valid base: its errors are thrown at once.
  {
    codec::ScenarioRequest request;
    request.source = spec_.scenario;
    request.overrides = {spec_.dt, spec_.duration, std::nullopt, spec_.controller};
    request.plugins = plugins_;
    base_ = codec::scenario_to_json(codec::load_scenario_request(request).scenario);
  }
  // A comparison: every entry checked on the base now (names, fields), so that a typo is refused
  // before anything runs; thrown at once like the base's errors.
  if (!spec_.compare.is_array()) throw Refusal("compare", "expected a list of controllers (kind names or controller objects)");
  if (!spec_.compare.empty()) {
    codec::refuse_controller_override(true, spec_.controller.has_value());
    for (const codec::ComparedRun& r : runs(base_)) compare_names_.push_back(r.name);
  }
}

bool Campaign::read_targets(std::vector<Error>& errors) {
  auto note = [&](const Refusal& e) { errors.insert(errors.end(), e.errors().begin(), e.errors().end()); };
  bool undrawn = false;  // some distribution did not parse
  std::set<std::string> seen_paths, seen_columns(result_fixed_columns().begin(), result_fixed_columns().end());
  for (const VarySpec& v : spec_.vary) {
    Target t;
    bool ok = true;
    try {
      t.dist = parse_distribution(v.dist, v.origin);
    } catch (const Refusal& e) {
      note(e);
      ok = false;
      undrawn = true;
    }
    for (std::size_t p = 0; p < v.paths.size(); ++p) {
      const std::string& path = v.paths[p];
      try {
        if (!seen_paths.insert(path).second) throw Refusal(v.origin, path + " is varied twice");
        std::vector<PathStep> steps = parse_scenario_path(path, v.origin);
        const json& leaf = field_at(base_, steps, path, v.origin);
        FieldKind kind;
        if (leaf.is_number_float() || leaf.is_null()) kind = FieldKind::real;
        else if (leaf.is_number_integer() || leaf.is_number_unsigned()) kind = FieldKind::integer;
        else if (leaf.is_string()) kind = FieldKind::text;
        else if (leaf.is_boolean()) kind = FieldKind::boolean;
        else throw Refusal(v.origin, path + " is " + codec::type_name(leaf) + ", not a number, word or true/false; name one of its fields");
        if (p > 0 && kind != t.kind)
          throw Refusal(v.origin, path + " is not the same kind of field as " + v.paths.front() + " (one draw is written to both)");
        t.kind = kind;
        t.paths.push_back(std::move(steps));
      } catch (const Refusal& e) {
        note(e);
        ok = false;
      }
    }
    if (!seen_columns.insert(v.column()).second) {
      errors.push_back({ErrorKind::invalid, v.origin, "the results column \"" + v.column() + "\" is taken; give another name"});
      ok = false;
    }
    if (ok && !fits(t.dist, t.kind)) {
      errors.push_back({ErrorKind::invalid, v.origin, v.paths.front() + " is " + kind_words(t.kind) + " (got " + t.dist.text + ")"});
      ok = false;
    }
    // An enumerated value is wrong or right by itself: try each one on the base now, so that a
    // typo is refused before anything runs instead of making every sample invalid.
    if (ok && (t.kind == FieldKind::text || t.kind == FieldKind::boolean)) {
      for (const json& value : t.dist.choices) {
        json trial = base_;
        for (std::size_t p = 0; p < t.paths.size(); ++p) field_at(trial, t.paths[p], v.paths[p], v.origin) = value;
        try {
          (void)codec::scenario_from_json(trial);
        } catch (const Refusal& e) {
          for (const Error& err : e.errors())
            if (std::find(v.paths.begin(), v.paths.end(), err.path) != v.paths.end()) {
              errors.push_back({ErrorKind::invalid, v.origin, "choice " + value.dump() + ": " + to_string(err)});
              ok = false;
              break;
            }
        }
      }
    }
    targets_.push_back(std::move(t));
  }
  return undrawn;
}

void Campaign::check_outputs(std::vector<Error>& errors) const {
  if (std::find(result_metric_columns().begin(), result_metric_columns().end(), spec_.rank_by) == result_metric_columns().end()) {
    std::string names;
    for (const std::string& m : result_metric_columns())
      if (m != "refused_commands" && m != "diverged_at") names += (names.empty() ? "" : ", ") + m;
    errors.push_back({ErrorKind::invalid, "rank_by", "\"" + spec_.rank_by + "\" is not a metric (" + names + ")"});
  }
  if (spec_.worst < 0 || spec_.worst > 1000) errors.push_back({ErrorKind::invalid, "worst", "must be 0 .. 1000"});
  for (const std::string& f : spec_.formats)
    if (!codec::kTraceFileFormats.value_of(f))
      errors.push_back({ErrorKind::invalid, "formats", "\"" + f + "\" is not a results format (" + codec::kTraceFileFormats.joined() + ")"});
  if (!codec::kMatVersions.value_of(spec_.mat_version))
    errors.push_back({ErrorKind::invalid, "mat_version", "must be " + codec::kMatVersions.alternatives()});
  else if (spec_.mat_version == "7.3" && wants_mat() && !codec::mat_v73_available())
    errors.push_back({ErrorKind::invalid, "mat_version", "this build's matio has no HDF5, so no MAT v7.3; use 5"});
}

void Campaign::lay_out_design(bool undrawn, std::vector<Error>& errors) {
  bool random = false;
  grid_points_ = 1;
  for (std::size_t k = targets_.size(); k-- > 0;) {
    Target& t = targets_[k];
    if (!t.dist.is_grid()) {
      random = random || !t.dist.text.empty();
      continue;
    }
    t.radix = grid_points_;
    if (t.dist.points > 0 && grid_points_ > kMaxSamples / t.dist.points) {
      errors.push_back({ErrorKind::invalid, spec_.vary[k].origin, "the grids make more than 1e9 samples"});
      break;
    }
    grid_points_ *= std::max<std::uint64_t>(1, t.dist.points);
  }
  // A distribution that did not parse may be random or not: what follows from that is not known.
  if (undrawn) {
    per_point_ = std::max<std::uint64_t>(1, spec_.samples);
  } else if (spec_.samples == 0) {
    if (random) errors.push_back({ErrorKind::invalid, spec_.samples_origin, "is required: how many random draws (per grid point)"});
    per_point_ = 1;
  } else {
    per_point_ = spec_.samples;
    // Leaving samples out is then the whole fix: the limit below is not a second mistake.
    if (!random && spec_.samples > 1) {
      errors.push_back({ErrorKind::invalid, spec_.samples_origin,
                        std::to_string(spec_.samples) + " samples with nothing drawn at random would repeat identical runs"
                        " (grids alone make their full factorial: leave " + spec_.samples_origin + " out)"});
      per_point_ = 1;
    }
  }
  if (per_point_ > kMaxSamples / grid_points_)
    errors.push_back({ErrorKind::invalid, spec_.samples_origin,
                      std::to_string(per_point_) + (grid_points_ > 1 ? " per grid point times " + std::to_string(grid_points_) + " grid points" : "") +
                          " would make more than 1e9 samples, the most a campaign runs"});
  total_ = grid_points_ * per_point_;
}

std::vector<codec::ComparedRun> Campaign::runs(const json& scenario) const {
  codec::ScenarioRequest request;
  request.source = scenario;
  if (!spec_.compare.empty()) std::get<json>(request.source)["compare"] = spec_.compare;
  request.plugins = plugins_;
  codec::LoadedScenario loaded = codec::load_scenario_request(request);
  // A single run is named for its controller in the results rows.
  if (loaded.compare.empty()) return {{codec::single_run_name(scenario), std::move(loaded.scenario)}};
  return std::move(loaded.compare);
}

std::vector<std::string> Campaign::run_names(const json& scenario) const {
  if (spec_.compare.empty()) return {codec::single_run_name(scenario)};
  return compare_names_;
}

std::vector<std::string> Campaign::columns() const {
  std::vector<std::string> c;
  for (const VarySpec& v : spec_.vary) c.push_back(v.column());
  return c;
}

std::vector<ColumnKind> Campaign::column_kinds() const {
  std::vector<ColumnKind> k;
  for (const Target& t : targets_)
    k.push_back(t.kind == FieldKind::text || t.kind == FieldKind::boolean ? ColumnKind::text : ColumnKind::number);
  return k;
}

std::vector<json> Campaign::draws(std::uint64_t sample) const {
  const std::uint64_t point = sample / per_point_;
  const std::uint64_t replicate = sample % per_point_;
  std::vector<json> values;
  values.reserve(targets_.size());
  for (std::size_t k = 0; k < targets_.size(); ++k) {
    const Target& t = targets_[k];
    if (t.dist.is_grid()) {
      values.push_back(as_field_value(t.dist.grid_point((point / t.radix) % t.dist.points), t.kind));
    } else {
      DrawStream stream(spec_.seed, replicate, k);
      values.push_back(as_field_value(t.dist.draw(stream), t.kind));
    }
  }
  return values;
}

json Campaign::scenario_json(const std::vector<json>& values) const {
  json j = base_;
  for (std::size_t k = 0; k < targets_.size(); ++k)
    for (std::size_t p = 0; p < targets_[k].paths.size(); ++p)
      field_at(j, targets_[k].paths[p], spec_.vary[k].paths[p], spec_.vary[k].origin) = values[k];
  return j;
}

}  // namespace hstsim::study
