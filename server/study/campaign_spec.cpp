#include "server/study/campaign_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "server/codec/json_reader.hpp"
#include "server/codec/preset_library.hpp"
#include "server/codec/scenario_codec.hpp"
#include "server/codec/text_file.hpp"

namespace hstsim::study {

using nlohmann::json;

VarySpec parse_vary_argument(const std::string& arg) {
  VarySpec v;
  v.origin = "--vary " + arg;
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
    throw Refusal(v.origin, "expected PATH=DIST, e.g. faults[0].from=uniform(100,900)");
  std::string paths = arg.substr(0, eq);
  std::size_t start = 0;
  while (start <= paths.size()) {
    const auto comma = paths.find(',', start);
    std::string p = paths.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto b = p.find_first_not_of(' '), e = p.find_last_not_of(' ');
    p = b == std::string::npos ? "" : p.substr(b, e - b + 1);
    if (p.empty()) throw Refusal(v.origin, "an empty path in \"" + paths + "\"");
    v.paths.push_back(p);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  v.dist = arg.substr(eq + 1);
  return v;
}

namespace {

/// The complete form of a scenario object; its "compare" list, if any, moved to `*compare`.
json complete_form(json scenario, json* compare) {
  if (compare && scenario.is_object() && scenario.contains("compare")) {
    *compare = scenario["compare"];
    scenario.erase("compare");
  }
  return codec::scenario_to_json(codec::scenario_from_json(scenario));
}

}  // namespace

json base_scenario_json(const std::string& file_or_preset, json* compare) {
  return complete_form(codec::scenario_source_json(file_or_preset), compare);
}

namespace {

std::uint64_t read_count(codec::ObjectReader& r, const char* key, std::uint64_t fallback) {
  const json* v = r.get(key);
  if (!v) return fallback;
  // 1e12 is a count as well: the limits on counts are the campaign's to name, not the reader's.
  if (const std::optional<std::uint64_t> n = codec::whole_count(*v)) return *n;
  throw Refusal(r.path(key), "expected a whole number >= 0");
}

VarySpec vary_from_json(const json& j, const std::string& path) {
  codec::ObjectReader r(j, path);
  VarySpec v;
  v.origin = path;
  const json* p = r.get("path");
  if (!p) throw Refusal(r.path("path"), "is required");
  if (p->is_string()) {
    v.paths.push_back(p->get<std::string>());
  } else if (p->is_array() && !p->empty()) {
    for (std::size_t i = 0; i < p->size(); ++i) {
      if (!(*p)[i].is_string()) throw Refusal(index_path(r.path("path"), i), "expected a field path (a string)");
      v.paths.push_back((*p)[i].get<std::string>());
    }
  } else {
    throw Refusal(r.path("path"), "expected a field path or a non-empty list of them");
  }
  v.dist = r.required_string("dist");
  v.name = r.string("name", "");
  r.finish();
  return v;
}

}  // namespace

CampaignSpec campaign_spec_from_json(const json& j, const std::string& base_dir) {
  codec::ObjectReader r(j, "");
  CampaignSpec s;
  const json* sc = r.get("scenario");
  if (!sc) throw Refusal("scenario", "is required (a preset name, a scenario file or a scenario object)");
  if (sc->is_string()) {
    s.scenario_source = sc->get<std::string>();
    std::string file = s.scenario_source;
    if (codec::preset_text(file).empty() && !base_dir.empty() && std::filesystem::path(file).is_relative())
      file = (std::filesystem::path(base_dir) / file).string();
    try {
      s.scenario = base_scenario_json(file, &s.compare);
    } catch (const Refusal& e) {
      std::vector<Error> errs = e.errors();
      for (Error& err : errs) err.path = err.path == "scenario" ? "scenario" : join_path("scenario", err.path);
      throw Refusal(std::move(errs));
    }
  } else if (sc->is_object()) {
    try {
      s.scenario = complete_form(*sc, &s.compare);
    } catch (const Refusal& e) {
      std::vector<Error> errs = e.errors();
      for (Error& err : errs) err = under("scenario", err);
      throw Refusal(std::move(errs));
    }
    s.scenario_source = r.string("scenario_source", "");
  } else {
    throw Refusal("scenario", "expected a preset name, a file name or a scenario object");
  }
  if (!sc->is_object() && r.has("scenario_source")) r.get("scenario_source");
  s.samples = read_count(r, "samples", 0);
  s.seed = read_count(r, "seed", s.seed);
  if (const json* v = r.get("vary")) {
    if (!v->is_array()) throw Refusal("vary", "expected a list of {\"path\", \"dist\"}");
    for (std::size_t i = 0; i < v->size(); ++i) s.vary.push_back(vary_from_json((*v)[i], index_path("vary", i)));
  }
  s.dt = r.optional_number("dt");
  s.duration = r.optional_number("duration");
  if (const json* c = r.get("controller"); c && !c->is_null()) {
    if (!c->is_string()) throw Refusal("controller", "expected adaptive, fixed_gain or pid");
    s.controller = c->get<std::string>();
  }
  if (const json* c = r.get("compare")) {
    if (!c->is_array()) throw Refusal("compare", "expected a list of controllers (kind names or controller objects)");
    s.compare = *c;
  }
  s.worst = static_cast<int>(read_count(r, "worst", static_cast<std::uint64_t>(s.worst)));
  s.rank_by = r.string("rank_by", s.rank_by);
  if (const json* f = r.get("formats")) {
    if (!f->is_array() || f->empty() || !std::all_of(f->begin(), f->end(), [](const json& x) { return x.is_string(); }))
      throw Refusal("formats", "expected a list of result formats: [\"csv\"] or [\"csv\", \"mat\"]");
    s.formats = f->get<std::vector<std::string>>();
  }
  s.mat_version = r.string("mat_version", s.mat_version);
  s.hstsim_version = r.string("hstsim_version", "");
  r.get("total_samples");  // derived; written for people
  r.finish();
  return s;
}

json read_json_file(const std::string& file, const std::string& path, const std::string& unreadable) {
  std::string text;
  try {
    text = codec::read_text_file(file);
  } catch (const std::runtime_error&) {
    throw Refusal(path, unreadable);
  }
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw Refusal(path, file + ": malformed JSON: " + e.what());
  }
}

CampaignSpec load_campaign_spec(const std::string& file) {
  const json j = read_json_file(file, "--spec", "cannot read " + file);
  return campaign_spec_from_json(j, std::filesystem::path(file).parent_path().string());
}

json campaign_spec_to_json(const CampaignSpec& s, std::uint64_t total_samples) {
  json j = json::object();
  j["hstsim_version"] = s.hstsim_version;
  j["scenario_source"] = s.scenario_source;
  j["samples"] = s.samples;
  j["total_samples"] = total_samples;
  j["seed"] = s.seed;
  json vary = json::array();
  for (const VarySpec& v : s.vary) {
    json e = {{"path", v.paths.size() == 1 ? json(v.paths.front()) : json(v.paths)}, {"dist", v.dist}};
    if (!v.name.empty()) e["name"] = v.name;
    vary.push_back(e);
  }
  j["vary"] = vary;
  j["dt"] = s.dt ? json(*s.dt) : json(nullptr);
  j["duration"] = s.duration ? json(*s.duration) : json(nullptr);
  j["controller"] = s.controller ? json(*s.controller) : json(nullptr);
  j["compare"] = s.compare;
  j["worst"] = s.worst;
  j["rank_by"] = s.rank_by;
  j["formats"] = s.formats;
  j["mat_version"] = s.mat_version;
  j["scenario"] = s.scenario;
  return j;
}

}  // namespace hstsim::study
