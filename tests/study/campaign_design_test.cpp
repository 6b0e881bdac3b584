// The sample design of campaign.hpp: how N and grids combine, that sample i's values depend on
// nothing but the seed and i, and that bad specs are refused before anything runs, every
// mistake at once and each naming its argument.

#include <gtest/gtest.h>

#include <set>

#include "server/codec/json_reader.hpp"
#include "server/study/campaign.hpp"
#include "study_fixture.hpp"

namespace hstsim::study {
namespace {

using nlohmann::json;
using test::small_spec;

std::vector<Error> refusals(const CampaignSpec& spec) {
  try {
    Campaign c(spec);
  } catch (const Refusal& e) {
    return e.errors();
  }
  return {};
}

bool has(const std::vector<Error>& errors, const std::string& path, const std::string& words) {
  for (const Error& e : errors)
    if (e.path == path && e.message.find(words) != std::string::npos) return true;
  return false;
}

TEST(CampaignDesign, RandomDrawsOnly) {
  const Campaign c(small_spec(24));
  EXPECT_EQ(c.total(), 24u);
  EXPECT_EQ(c.grid_points(), 1u);
  EXPECT_EQ(c.columns(), (std::vector<std::string>{"faults[0].from", "faults[0].motor", "faults[0].force[0].const"}));
  EXPECT_EQ(c.field_kind(1), FieldKind::integer);
  EXPECT_EQ(c.field_kind(0), FieldKind::real);
  EXPECT_EQ(c.base()["duration"], 120.0);  // the override
}

TEST(CampaignDesign, GridsMakeAFullFactorialFirstGridSlowestCrossedWithTheSameRandomDraws) {
  CampaignSpec s = small_spec(5);
  s.vary.push_back(parse_vary_argument("controller.r2=grid(1,3,3)"));
  s.vary.push_back(parse_vary_argument("controller.switching.kind=choice(sign,sat)"));
  s.vary.push_back(parse_vary_argument("initial.estimate_ratio=grid(0.5,1,2)"));
  const Campaign c(s);
  EXPECT_EQ(c.grid_points(), 6u);
  EXPECT_EQ(c.samples_per_point(), 5u);
  ASSERT_EQ(c.total(), 30u);
  std::set<std::pair<double, double>> points;
  for (std::uint64_t i = 0; i < c.total(); ++i) {
    const std::vector<json> v = c.draws(i);
    const std::uint64_t point = i / 5, r = i % 5;
    EXPECT_EQ(v[3].get<double>(), 1.0 + static_cast<double>(point / 2)) << i;      // r2: the slowest
    EXPECT_EQ(v[5].get<double>(), point % 2 ? 1.0 : 0.5) << i;                       // the fastest
    points.insert({v[3].get<double>(), v[5].get<double>()});
    // Common random numbers: every grid point sees replicate r's draws.
    const std::vector<json> first = c.draws(r);
    for (std::size_t k : {0u, 1u, 2u, 4u}) EXPECT_EQ(v[k], first[k]) << "sample " << i << " field " << k;
  }
  EXPECT_EQ(points.size(), 6u);
}

TEST(CampaignDesign, GridsAloneNeedNoSampleCount) {
  CampaignSpec s = small_spec(0);
  s.vary = {parse_vary_argument("controller.r2=grid(1,3,3)"), parse_vary_argument("faults[0].motor=grid(1,16,16)")};
  const Campaign c(s);
  EXPECT_EQ(c.total(), 48u);
  EXPECT_EQ(c.draws(47)[1], json(16));
  s.samples = 2;
  EXPECT_TRUE(has(refusals(s), "samples", "would repeat identical runs"));
}

TEST(CampaignDesign, SampleIsAFunctionOfSeedAndIndexOnly) {
  const CampaignSpec s = small_spec(50);
  const Campaign a(s);
  std::vector<std::vector<json>> forward;
  for (std::uint64_t i = 0; i < a.total(); ++i) forward.push_back(a.draws(i));
  const Campaign b(s);
  for (std::uint64_t i = a.total(); i-- > 0;) EXPECT_EQ(b.draws(i), forward[i]) << i;
  // More samples: the first 50 unchanged. Another field appended: the others' draws unchanged.
  CampaignSpec more = s;
  more.samples = 80;
  more.vary.push_back(parse_vary_argument("controller.r2=uniform(1,3)"));
  const Campaign m(more);
  for (std::uint64_t i = 0; i < 50; ++i) {
    const std::vector<json> v = m.draws(i);
    EXPECT_EQ(std::vector<json>(v.begin(), v.begin() + 3), forward[i]) << i;
  }
  CampaignSpec other = s;
  other.seed = 12;
  const Campaign o(other);
  EXPECT_NE(o.draws(0), forward[0]);
  EXPECT_NE(a.draws(1), forward[0]);
}

TEST(CampaignDesign, OneDrawIsWrittenToEveryLinkedPath) {
  const Campaign c(small_spec(8));
  for (std::uint64_t i = 0; i < 8; ++i) {
    const std::vector<json> v = c.draws(i);
    const json sc = c.scenario_json(v);
    for (int f = 0; f < 3; ++f) EXPECT_EQ(sc["faults"][f]["motor"], v[1]);
    EXPECT_EQ(sc["faults"][0]["from"], v[0]);
    EXPECT_EQ(sc["faults"][0]["force"][0]["const"], v[2]);
    EXPECT_EQ(sc["faults"][1]["from"], 1000.0);  // the rest as the base has it
  }
}

TEST(CampaignDesign, EveryMistakeIsRefusedAtOnceNamingItsArgument) {
  CampaignSpec s = small_spec(10);
  s.vary = {parse_vary_argument("faults[7].from=uniform(1,2)"),
            parse_vary_argument("faults[0].motor=uniform(1,16)"),
            parse_vary_argument("controller.switching.kind=choice(sign,sad)"),
            parse_vary_argument("controller.r2=uniform(5,1)"),
            parse_vary_argument("controller.r1=choice(sat)"),
            parse_vary_argument("controller.failure_compensation=choice(true,false)"),
            parse_vary_argument("controller.paper_signs=int(0,1)"),
            parse_vary_argument("controller.gains=uniform(1,2)"),
            parse_vary_argument("faults[0].motor,faults[0].from=int(1,3)")};
  s.rank_by = "speed";
  const std::vector<Error> e = refusals(s);
  EXPECT_TRUE(has(e, "--vary faults[7].from=uniform(1,2)", "faults[7] does not exist")) << e.size();
  EXPECT_TRUE(has(e, "--vary faults[0].motor=uniform(1,16)", "is an integer field"));
  EXPECT_TRUE(has(e, "--vary controller.switching.kind=choice(sign,sad)", "choice \"sad\": controller.switching.kind: "));
  EXPECT_TRUE(has(e, "--vary controller.r2=uniform(5,1)", "a must be less than b"));
  EXPECT_TRUE(has(e, "--vary controller.r1=choice(sat)", "is a number field"));
  EXPECT_TRUE(has(e, "--vary controller.paper_signs=int(0,1)", "is a true/false field"));
  EXPECT_TRUE(has(e, "--vary controller.gains=uniform(1,2)", "is an object"));
  EXPECT_TRUE(has(e, "--vary faults[0].motor,faults[0].from=int(1,3)", "faults[0].motor is varied twice"));
  EXPECT_TRUE(has(e, "rank_by", "\"speed\" is not a metric"));
  EXPECT_FALSE(has(e, "--vary controller.failure_compensation=choice(true,false)", ""));
}

TEST(CampaignDesign, AMalformedDistributionIsRefusedWithoutWhatWouldOnlyFollowFromIt) {
  // With the only random draw unreadable, the design cannot tell whether --samples 5 repeats
  // identical runs: that is not said, only what is wrong.
  CampaignSpec s = small_spec(5);
  s.vary = {parse_vary_argument("faults[0].from=uniform(1,")};
  const std::vector<Error> e = refusals(s);
  ASSERT_EQ(e.size(), 1u) << e.back().path << ": " << e.back().message;
  EXPECT_EQ(e[0].path, "--vary faults[0].from=uniform(1,");
}

TEST(CampaignDesign, ACountWrittenWithAnExponentIsAWholeNumberAndMeetsTheCampaignsLimit) {
  const auto spec = [](const json& samples) {
    json j = json::parse(R"js({"scenario": "paper-case2", "vary": [{"path": "faults[0].from", "dist": "uniform(20,110)"}]})js");
    j["samples"] = samples;
    return campaign_spec_from_json(j, "");
  };
  EXPECT_EQ(spec(json::parse("1e3")).samples, 1000u);
  const std::vector<Error> e = refusals(spec(json::parse("1e12")));
  ASSERT_EQ(e.size(), 1u);
  EXPECT_TRUE(has(e, "samples", "1000000000000 would make more than 1e9 samples, the most a campaign runs"))
      << "named as the file names it: " << e[0].path << ": " << e[0].message;
  for (const char* bad : {"1.5", "-1", "1e30", "\"ten\""}) {
    try {
      spec(json::parse(bad));
      ADD_FAILURE() << bad << " was taken as a count";
    } catch (const Refusal& err) {
      EXPECT_EQ(err.errors()[0].path, "samples") << bad;
      EXPECT_EQ(err.errors()[0].message, "expected a whole number >= 0") << bad;
    }
  }
}

TEST(CampaignDesign, SamplesAreRequiredWithRandomDraws) {
  EXPECT_TRUE(has(refusals(small_spec(0)), "samples", "is required"));
  CampaignSpec s = small_spec(0);
  s.samples_origin = "--samples";  // as hstsim batch's flag sets it
  EXPECT_TRUE(has(refusals(s), "--samples", "is required"));
}

TEST(CampaignDesign, TooManySamplesWithNothingDrawnIsOneMistake) {
  // Leaving samples out fixes it; the campaign's limit is not a second mistake then.
  const json j = json::parse(R"js({"scenario": "paper-case2", "samples": 1e12,
                                   "vary": [{"path": "faults[0].from", "dist": "grid(20,110,4)"}]})js");
  const std::vector<Error> e = refusals(campaign_spec_from_json(j, ""));
  ASSERT_EQ(e.size(), 1u) << e.back().message;
  EXPECT_EQ(e[0].path, "samples");
  EXPECT_EQ(e[0].message, "1000000000000 samples with nothing drawn at random would repeat identical runs"
                          " (grids alone make their full factorial: leave samples out)");
}

TEST(CampaignDesign, ABadOverrideIsNamedByItsFlag) {
  CampaignSpec s = small_spec(3);
  s.dt = -1.0;
  try {
    Campaign c(s);
    FAIL() << "accepted";
  } catch (const Refusal& e) {
    EXPECT_EQ(e.path(), "--dt");
  }
  s.dt.reset();
  s.controller = "pid";
  EXPECT_EQ(Campaign(s).base()["controller"]["kind"], "pid");
}

TEST(CampaignDesign, ShardsOwnEverySampleOnce) {
  EXPECT_EQ(parse_shard("2/4"), (Shard{2, 4}));
  for (const char* bad : {"4/4", "1", "a/b", "1/0", "-1/3", "1/3x"}) EXPECT_THROW(parse_shard(bad), Refusal) << bad;
  std::vector<int> owners(103, 0);
  for (std::uint64_t k = 0; k < 4; ++k) {
    const Shard s{k, 4};
    for (std::uint64_t j = 0; j < s.size(103); ++j) ++owners[s.sample(j)];
  }
  for (int o : owners) EXPECT_EQ(o, 1);
}

}  // namespace
}  // namespace hstsim::study
