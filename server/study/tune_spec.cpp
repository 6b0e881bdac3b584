#include "server/study/tune_spec.hpp"

#include <filesystem>

#include "server/codec/json_reader.hpp"

namespace hstsim::study {

using nlohmann::json;

namespace {

std::vector<std::string> read_strings(codec::ObjectReader& r, const char* key) {
  std::vector<std::string> out;
  const json* v = r.get(key);
  if (!v) return out;
  if (!v->is_array()) throw Refusal(r.path(key), "expected a list of strings");
  for (std::size_t i = 0; i < v->size(); ++i) {
    if (!(*v)[i].is_string()) throw Refusal(index_path(r.path(key), i), "expected a string");
    out.push_back((*v)[i].get<std::string>());
  }
  return out;
}

std::optional<std::uint64_t> read_count(codec::ObjectReader& r, const char* key) {
  const json* v = r.get(key);
  if (!v || v->is_null()) return std::nullopt;
  if (const std::optional<std::uint64_t> n = codec::whole_count(*v)) return n;
  throw Refusal(r.path(key), "expected a whole number >= 0");
}

Refusal under_campaign(const Refusal& e, const std::string& where) {
  std::vector<Error> errs = e.errors();
  for (Error& err : errs) err = under(where, err);
  return Refusal(std::move(errs));
}

}  // namespace

CampaignSpec load_tune_campaign(const std::string& file, const std::string& flag) {
  try {
    return load_campaign_spec(file);
  } catch (const Refusal& e) {
    std::vector<Error> errs = e.errors();
    for (Error& err : errs) err.path = err.path == "--spec" ? flag : join_path(flag, err.path);
    throw Refusal(std::move(errs));
  }
}

TuneSpec tune_spec_from_json(const json& j, const std::string& base_dir) {
  codec::ObjectReader r(j, "");
  TuneSpec s;
  const json* c = r.get("campaign");
  if (!c) throw Refusal("campaign", "is required (a campaign file or a campaign object)");
  if (c->is_string()) {
    std::string file = c->get<std::string>();
    if (!base_dir.empty() && std::filesystem::path(file).is_relative()) file = (std::filesystem::path(base_dir) / file).string();
    s.campaign = load_tune_campaign(file, "campaign");
  } else if (c->is_object()) {
    try {
      s.campaign = campaign_spec_from_json(*c, base_dir);
    } catch (const Refusal& e) {
      throw under_campaign(e, "campaign");
    }
  } else {
    throw Refusal("campaign", "expected a campaign file name or a campaign object");
  }
  s.params = read_strings(r, "params");
  s.objective = r.string("objective", s.objective);
  s.over = r.string("over", s.over);
  s.constraints = read_strings(r, "constraints");
  s.optimizer = r.string("optimizer", s.optimizer);
  s.budget = read_count(r, "budget").value_or(0);
  s.seed = read_count(r, "seed").value_or(s.seed);
  s.validate_seed = read_count(r, "validate_seed");
  s.validate_samples = read_count(r, "validate_samples");
  s.hstsim_version = r.string("hstsim_version", "");
  r.finish();
  return s;
}

TuneSpec load_tune_spec(const std::string& file) {
  const json j = read_json_file(file, "--spec", "cannot read " + file);
  return tune_spec_from_json(j, std::filesystem::path(file).parent_path().string());
}

json tune_spec_to_json(const TuneSpec& s) {
  json j = json::object();
  j["hstsim_version"] = s.hstsim_version;
  j["params"] = s.params;
  j["objective"] = s.objective;
  j["over"] = s.over;
  j["constraints"] = s.constraints;
  j["optimizer"] = s.optimizer;
  j["budget"] = s.budget;
  j["seed"] = s.seed;
  j["validate_seed"] = s.validate_seed ? json(*s.validate_seed) : json(nullptr);
  j["validate_samples"] = s.validate_samples ? json(*s.validate_samples) : json(nullptr);
  json campaign = campaign_spec_to_json(s.campaign, 0);
  campaign.erase("total_samples");
  j["campaign"] = campaign;
  return j;
}

}  // namespace hstsim::study
