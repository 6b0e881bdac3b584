#pragma once
// The options of `hstsim batch` that make a campaign's spec, whoever gives them: the command
// line (server/cli) or hstsim.batch's keyword arguments (server/python). One reading of them, so
// that both run the same campaign from the same options.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "server/codec/scenario_request.hpp"
#include "server/study/campaign_spec.hpp"

namespace hstsim::study {

struct CampaignFlags {
  std::string scenario;                 // file or preset name (or spec)
  std::string spec;                     // campaign file
  std::vector<std::string> vary;        // PATH[,PATH...]=DIST
  std::optional<std::uint64_t> samples;
  std::optional<std::uint64_t> seed;
  std::optional<double> dt;             // s
  std::optional<double> duration;       // s
  std::optional<std::string> controller;
  std::vector<std::string> compare;     // controller kinds side by side on every sample
  std::optional<int> worst;
  std::optional<std::string> rank_by;
  std::vector<std::string> formats;     // results files: csv (always), mat (results.mat); empty: the spec's
  std::optional<std::string> mat_version;  // of results.mat: 5 or 7.3
  /// Any of them given (--resume takes none).
  bool any() const;
};

/// The spec of the flags: scenario and vary, or the spec file with the other flags overriding
/// it. Throws Refusal with every mistake at once, each naming its flag ("--vary", ...).
CampaignSpec campaign_spec_of(const CampaignFlags& flags, const codec::PluginLoader& plugins);

}  // namespace hstsim::study
