// A bad line is refused with the field named (check_line(), validate(), expand_line()).

#include <gtest/gtest.h>

#include <algorithm>

#include "line_fixtures.hpp"

namespace hstsim {
namespace {

/// The paths of validate()'s errors for the synthetic line after `edit`.
template <class Edit>
std::vector<std::string> paths_after(Edit&& edit) {
  Scenario sc;
  sc.line = fixtures::synthetic_20km();
  apply_line(sc, false);
  edit(sc);
  std::vector<std::string> out;
  for (const Error& e : validate(sc)) out.push_back(e.path);
  return out;
}

bool has(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

TEST(LineValidation, TheSyntheticLineIsValid) {
  EXPECT_TRUE(paths_after([](Scenario&) {}).empty());
}

TEST(LineValidation, EachRuleNamesItsField) {
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->sections[3].to = s.line->sections[3].from; }), "line.sections[3].to"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->sections[2].from += 1.0; }), "line.sections[2].from"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->sections[1].speed_limit = 0.0; }), "line.sections[1].speed_limit"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->driving.speed_margin = 30.0; }), "line.driving.speed_margin"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->sections[4].gradient_permille = kNaN; }),
                  "line.sections[4].gradient_permille"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->sections[4].curvature = 2.0; }), "line.sections[4].curvature"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->sections[4].curvature = -1e-3; }), "line.sections[4].curvature"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->sections[4].gradient_permille = 101.0; }),
                  "line.sections[4].gradient_permille"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->stations[1].name.clear(); }), "line.stations[1].name"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->sections.clear(); }), "line.sections"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->stations.pop_back(); }), "line.stations"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->stations[1].position = 25000.0; }), "line.stations[1].position"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->stations[1].position = 100.0; }), "line.stations[1].position"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->stations[0].dwell = -1.0; }), "line.stations[0].dwell"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->tunnel_drag_factor = 0.0; }), "line.tunnel_drag_factor"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->driving.max_acceleration = 0.0; }), "line.driving.max_acceleration"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->driving.max_deceleration = -1.0; }), "line.driving.max_deceleration"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->driving.max_jerk = kInf; }), "line.driving.max_jerk"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.line->driving.speed_margin = -1.0; }), "line.driving.speed_margin"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.train.length = 0.0; }), "train.length"));
  // Modes or a reference other than the line's (apply_line() forgotten or undone).
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.modes = {paper_mode()}; }), "modes"));
  EXPECT_TRUE(has(paths_after([](Scenario& s) { s.reference = paper_reference(); }), "reference"));
}

TEST(LineValidation, MessagesSayWhatIsWrong) {
  LineSpec l = fixtures::synthetic_20km();
  l.sections[3].to = l.sections[3].from - 5.0;
  try {
    expand_line(l, TrainSpec{});
    FAIL() << "expand_line accepted a bad line";
  } catch (const Refusal& e) {
    ASSERT_FALSE(e.errors().empty());
    EXPECT_EQ(to_string(e.errors().front()), "line.sections[3].to: must be greater than from (7000 m)");
    EXPECT_STREQ(e.what(), "must be greater than from (7000 m)") << "what() is the message; to_string() adds the field";
  }
  // apply_line leaves the scenario as it was.
  Scenario sc;
  sc.line = l;
  const Scenario before = sc;
  EXPECT_THROW(apply_line(sc, false), Refusal);
  EXPECT_EQ(sc, before);
}

}  // namespace
}  // namespace hstsim
