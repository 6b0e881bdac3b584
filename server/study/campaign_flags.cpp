#include "server/study/campaign_flags.hpp"

#include "server/study/campaign.hpp"

namespace hstsim::study {

bool CampaignFlags::any() const {
  return !scenario.empty() || !spec.empty() || !vary.empty() || samples || seed || dt || duration || controller ||
         !compare.empty() || worst || rank_by || !formats.empty() || mat_version;
}

CampaignSpec campaign_spec_of(const CampaignFlags& o, const codec::PluginLoader& plugins) {
  CampaignSpec s;
  if (!o.spec.empty()) {
    if (!o.scenario.empty()) throw Refusal("--spec", "give --scenario or --spec, not both");
    if (!o.vary.empty()) throw Refusal("--vary", "the campaign file has the varied fields: edit it, or use --scenario");
    s = load_campaign_spec(o.spec);
  } else {
    if (o.scenario.empty()) throw Refusal("--scenario", "give --scenario (with --vary) or --spec, or --resume DIR");
    s.scenario = base_scenario_json(o.scenario, &s.compare);
    s.scenario_source = o.scenario;
    s.samples_origin = "--samples";  // the flag is where a campaign of the command line takes it
  }
  // Every mistake at once: the --vary arguments that do not parse, and what the campaign's own
  // check finds in the others.
  std::vector<Error> errors;
  for (const std::string& v : o.vary) {
    try {
      s.vary.push_back(parse_vary_argument(v));
    } catch (const Refusal& e) {
      errors.insert(errors.end(), e.errors().begin(), e.errors().end());
    }
  }
  if (o.samples) {
    s.samples = *o.samples;
    s.samples_origin = "--samples";
  }
  if (o.seed) s.seed = *o.seed;
  if (o.dt) s.dt = o.dt;
  if (o.duration) s.duration = o.duration;
  if (o.controller) s.controller = o.controller;
  if (!o.compare.empty()) s.compare = o.compare;  // kind names, replacing the file's list
  if (o.worst) s.worst = *o.worst;
  if (o.rank_by) s.rank_by = *o.rank_by;
  if (!o.formats.empty()) s.formats = o.formats;
  if (o.mat_version) s.mat_version = *o.mat_version;
  s.hstsim_version.clear();
  if (!errors.empty()) {
    try {
      const Campaign check(s, plugins);
    } catch (const Refusal& e) {
      errors.insert(errors.end(), e.errors().begin(), e.errors().end());
    }
    throw Refusal(std::move(errors));
  }
  return s;
}

}  // namespace hstsim::study
