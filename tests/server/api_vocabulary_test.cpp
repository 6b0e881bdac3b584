// Each enumeration and range of the API has one source, its C++ table: GET /api/meta answers the
// tables, the OpenAPI document's enumerations and bounds are filled from them (the hand-written
// document holds none of their values), and the dashboard's page hard-codes none of them.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "engine/core/enum_names.hpp"
#include "engine/runtime/runner_command.hpp"
#include "server/codec/api_codec.hpp"
#include "server/codec/api_vocabulary.hpp"
#include "server/codec/mat_writer.hpp"
#include "server/http/api.hpp"
#include "server/render/snapshot_look.hpp"
#include "server/render/track_panels.hpp"
#include "server_fixture.hpp"

namespace hstsim::testing_client {
namespace {

using nlohmann::json;

std::string source_file(const std::string& path) {
  std::ifstream in(std::string(HSTSIM_SOURCE_DIR) + "/" + path);
  EXPECT_TRUE(in) << path;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Whether each value of `e` is one of the table's (a panel and a fault kind share "force": a
/// single shared value does not make an enumeration the table's).
bool within(const json& e, const std::vector<std::string>& table) {
  for (const json& v : e)
    if (!v.is_string() || std::find(table.begin(), table.end(), v.get<std::string>()) == table.end()) return false;
  return true;
}

/// Every object of `j`, wherever it is, that has member `key`.
void collect(const json& j, const std::string& key, std::vector<json>& out) {
  if (j.is_object()) {
    if (j.contains(key)) out.push_back(j);
    for (const auto& [k, v] : j.items()) collect(v, key, out);
  } else if (j.is_array()) {
    for (const auto& v : j) collect(v, key, out);
  }
}

TEST(ApiVocabulary, MetaIsTheTables) {
  // Spelled from the owning tables themselves, not through the vocabulary, so that an entry
  // pointing at the wrong table shows.
  const json expected = {
      {"enums",
       {{"controller_kind", kControllerKinds.list()},
        {"session_controller_kind", {"adaptive", "fixed_gain", "pid"}},
        {"switching_kind", kSwitchingKinds.list()},
        {"sampling", kSamplingKinds.list()},
        {"anti_windup", kAntiWindupKinds.list()},
        {"theme", render::kThemes.list()},
        {"panel", render::kTrackPanels.list()},
        {"mat_version", codec::kMatVersions.list()},
        {"trace_format", codec::kTraceFormats.list()},
        {"fault_kind", kFaultKinds.list()},
        {"event_kind", runtime::event_kind_names()},
        {"run_status", codec::kRunStatuses.list()},
        {"error_kind", kErrorKinds.list()},
        {"control_action", runtime::Control::kActions.list()}}},
      {"ranges",
       {{"speed_factor", {{"minimum", runtime::kMinSpeedFactor}, {"maximum", runtime::kMaxSpeedFactor}}},
        {"steps", {{"minimum", runtime::kMinStepsPerCommand}, {"maximum", runtime::kMaxStepsPerCommand}}},
        {"image_side", {{"minimum", render::kMinImageSide}, {"maximum", render::kMaxImageSide}}},
        {"max_points", {{"minimum", codec::kMinTracePoints}, {"maximum", codec::kMaxTracePoints}}},
        {"every_steps", {{"minimum", codec::kMinEverySteps}, {"maximum", codec::kMaxEverySteps}}}}},
      {"labels",
       {{"controller_kind",
         {{"adaptive", "adaptive (Theorems 1-5)"}, {"fixed_gain", "fixed_gain baseline"}, {"pid", "pid baseline"},
          {"plugin", "plugin (a C library: hstsim run, batch, snapshot; a server refuses it)"}}},
        {"fault_kind",
         {{"force", "a force of its own instead of the command"},
          {"effectiveness", "loss of effectiveness"},
          {"lock_in_place", "lock_in_place (frozen at its last force)"}}}}}};
  EXPECT_EQ(codec::meta_json(), expected);
  EXPECT_EQ(codec::meta_json()["labels"]["controller_kind"].size(), kControllerKinds.list().size());
}

TEST(ApiVocabulary, TheHandWrittenDocumentHoldsNoValueOfATable) {
  const json source = json::parse(source_file("server/http/openapi.json"));
  std::vector<json> enums;
  collect(source, "enum", enums);
  ASSERT_FALSE(enums.empty());
  for (const json& e : enums)
    for (const codec::ApiEnum& t : codec::api_enums())
      EXPECT_FALSE(within(e["enum"], t.values)) << e["enum"] << " is " << t.name << "'s; mark it x-hstsim-enum";
  std::vector<json> bounded;
  collect(source, "maximum", bounded);
  for (const json& b : bounded)
    for (const codec::ApiRange& r : codec::api_ranges())
      EXPECT_FALSE(b.value("minimum", json()) == r.minimum && b["maximum"] == r.maximum)
          << b << " is range " << r.name << "; mark it x-hstsim-range";
}

TEST(ApiVocabulary, TheServedDocumentsEnumsAndBoundsAreTheTables) {
  const json doc = json::parse(http::openapi_document());
  std::vector<json> markers;
  collect(doc, "x-hstsim-enum", markers);
  collect(doc, "x-hstsim-range", markers);
  EXPECT_TRUE(markers.empty()) << markers.front();

  // Every enumeration that holds a table's value is that table, whole and in order.
  std::vector<json> enums;
  collect(doc, "enum", enums);
  std::size_t from_tables = 0;
  for (const json& e : enums)
    for (const codec::ApiEnum& t : codec::api_enums())
      if (within(e["enum"], t.values)) {
        EXPECT_EQ(e["enum"], json(t.values)) << t.name;
        ++from_tables;
      }
  // Three controller kinds (a scenario's compare list, the live comparison's, a compared run's
  // controller), mat_version, theme, switching in Gains and in GainSchema, the trace format,
  // two fault kinds (a fault, an event's), the event kind, three run statuses (the state, a
  // compared run's, a session's), the error kind and two control actions (a command, an event's).
  EXPECT_EQ(from_tables, 17u);

  const json& speed = doc["paths"]["/api/speed"]["post"]["requestBody"]["content"]["application/json"]["schema"]["properties"]["factor"]["oneOf"][0];
  EXPECT_EQ(speed["minimum"], runtime::kMinSpeedFactor);
  EXPECT_EQ(speed["maximum"], runtime::kMaxSpeedFactor);
  const json& steps = doc["paths"]["/api/control"]["post"]["requestBody"]["content"]["application/json"]["schema"]["properties"]["steps"];
  EXPECT_EQ(steps["minimum"], runtime::kMinStepsPerCommand);
  EXPECT_EQ(steps["maximum"], runtime::kMaxStepsPerCommand);
  for (const json& p : doc["paths"]["/api/snapshot.png"]["get"]["parameters"])
    if (p["name"] == "width" || p["name"] == "height") {
      EXPECT_EQ(p["schema"]["minimum"], render::kMinImageSide);
      EXPECT_EQ(p["schema"]["maximum"], render::kMaxImageSide);
    }

  // The answer's schema pins the answer: each member a const of the table.
  const json& meta = doc["components"]["schemas"]["Meta"]["properties"];
  const json answer = codec::meta_json();
  ASSERT_EQ(meta["enums"]["properties"].size(), answer["enums"].size());
  for (const auto& [name, values] : answer["enums"].items()) EXPECT_EQ(meta["enums"]["properties"][name]["const"], values) << name;
  ASSERT_EQ(meta["ranges"]["properties"].size(), answer["ranges"].size());
  for (const auto& [name, r] : answer["ranges"].items()) {
    EXPECT_EQ(meta["ranges"]["properties"][name]["properties"]["minimum"]["const"], r["minimum"]) << name;
    EXPECT_EQ(meta["ranges"]["properties"][name]["properties"]["maximum"]["const"], r["maximum"]) << name;
  }
}

TEST(ApiVocabulary, ThePageHardCodesNoneOfThem) {
  const std::string page = source_file("web/index.html");
  for (const codec::ApiEnum& e : codec::api_enums())
    for (const std::string& v : e.values)
      EXPECT_EQ(page.find("value=\"" + v + "\""), std::string::npos) << e.name << " " << v << ": the page builds it from /api/meta";
  // The selects and limits /api/meta fills: empty in the page.
  EXPECT_NE(page.find("<select id=\"controller-kind\"></select>"), std::string::npos);
  EXPECT_NE(page.find("<select id=\"speed\"></select>"), std::string::npos);
  const std::size_t steps = page.find("id=\"step-count\"");
  ASSERT_NE(steps, std::string::npos);
  const std::string input = page.substr(steps, page.find('>', steps) - steps);
  EXPECT_EQ(input.find("min="), std::string::npos) << input;
  EXPECT_EQ(input.find("max="), std::string::npos) << input;
}

class ApiMeta : public ServerFixture {};

TEST_F(ApiMeta, TheServerAnswersTheTables) {
  start();
  EXPECT_EQ(get_json("/api/meta"), codec::meta_json());
}

}  // namespace
}  // namespace hstsim::testing_client
