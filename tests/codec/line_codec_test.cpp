// Line files: the example line reads the same from JSON and CSV, both forms survive writing and
// reading back bit for bit, and every mistake is named by file, row and field.

#include "server/codec/line_codec.hpp"

#include <gtest/gtest.h>

#include <random>

#include "engine/core/line_rules.hpp"
#include "server/codec/line_csv.hpp"
#include "server/codec/scenario_codec.hpp"

namespace hstsim::codec {
namespace {

using nlohmann::json;

const std::string kLines = std::string(HSTSIM_SOURCE_DIR) + "/assets/lines/";

/// Every message of the Refusal `f` throws, one per line.
template <class F>
std::string messages_of(F&& f) {
  try {
    f();
  } catch (const Refusal& e) {
    std::string out;
    for (const Error& err : e.errors()) out += to_string(err) + "\n";
    return out;
  }
  return "(no error)";
}

const std::string kHeader = "kind,from_km,to_km,gradient_permille,radius_m,tunnel,speed_limit_kmh,name,position_km,dwell_s\n";

/// A small valid CSV line (lines 1-6), with `extra` rows appended.
std::string small_csv(const std::string& extra = "") {
  return std::string("# name: Small\n").append(kHeader) +
         "station,,,,,,,A,0.5,30\n"
         "section,0,10,12,9000,no,350,first,,\n"
         "section,10,20,-5,,yes,250,second,,\n"
         "station,,,,,,,B,19.5,0\n" +
         extra;
}

/// small_csv() without its settings line.
std::string small_body() { return small_csv().substr(small_csv().find('\n') + 1); }

std::string csv_errors(const std::string& text) { return messages_of([&] { line_from_csv_text(text, "lines/x.csv"); }); }

TEST(ExampleLine, JsonAndCsvGiveTheSameLine) {
  const LineSpec from_json = load_line_file(kLines + "neustadt-bergheim.json", "neustadt-bergheim.json");
  const LineSpec from_csv = load_line_file(kLines + "neustadt-bergheim.csv", "neustadt-bergheim.csv");
  EXPECT_EQ(from_json, from_csv);
  // What the README promises of it.
  EXPECT_EQ(from_json.stations.size(), 3u);
  EXPECT_NEAR(from_json.sections.back().to - from_json.sections.front().from, 100.5e3, 1e-9);
  int tunnels = 0;
  double max_grade = 0, min_radius = INFINITY, max_limit = 0;
  for (const LineSection& s : from_json.sections) {
    tunnels += s.tunnel;
    max_grade = std::max(max_grade, std::abs(s.gradient_permille));
    if (s.curvature > 0) min_radius = std::min(min_radius, 1.0 / s.curvature);
    max_limit = std::max(max_limit, s.speed_limit);
  }
  EXPECT_EQ(tunnels, 3);
  EXPECT_EQ(max_grade, 18);
  EXPECT_NEAR(min_radius, 7000, 1e-9);
  EXPECT_EQ(max_limit, 350 / 3.6);
  EXPECT_EQ(from_json.stations[1].dwell, 120);
}

TEST(LineFiles, ConvertToSiUnits) {
  const LineSpec l = line_from_csv_text(small_csv(), "x.csv");
  ASSERT_EQ(l.sections.size(), 2u);
  EXPECT_EQ(l.name, "Small");
  EXPECT_EQ(l.sections[0].to, 10000.0);
  EXPECT_EQ(l.sections[0].speed_limit, 350 / 3.6);
  EXPECT_EQ(l.sections[0].curvature, 1.0 / 9000);
  EXPECT_EQ(l.sections[0].gradient_permille, 12);
  EXPECT_FALSE(l.sections[0].tunnel);
  EXPECT_TRUE(l.sections[1].tunnel);
  EXPECT_EQ(l.sections[1].curvature, 0.0);
  EXPECT_EQ(l.stations[0].position, 500.0);
  EXPECT_EQ(l.stations[0].dwell, 30.0);
  EXPECT_EQ(l.driving, DrivingSpec{});
}

/// A line with values as a file gives them (km to the metre, km/h, radii in m), drawn at random.
LineSpec random_line(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> metres(1, 20000), kmh(40, 400), radius(500, 20000), grade(-400, 400), coin(0, 1);
  LineSpec l;
  l.name = "random, \"quoted\"";
  l.description = "drawn";
  double x = metres(rng) / 1000.0 - 3.0;
  const double start = x * 1000.0;
  for (int i = 0; i < 12; ++i) {
    LineSection s;
    s.from = line_units::km_to_m(x);
    x += metres(rng) / 1000.0;
    s.to = line_units::km_to_m(x);
    s.gradient_permille = grade(rng) / 20.0;
    s.curvature = coin(rng) ? line_units::radius_to_curvature(radius(rng) * 1.5) : 0.0;
    s.tunnel = coin(rng);
    s.speed_limit = line_units::kmh_to_ms(kmh(rng) / 2.0);
    if (i % 3) s.name = std::string("s").append(std::to_string(i));
    l.sections.push_back(s);
  }
  (void)start;
  for (int i = 0; i < 4; ++i)
    l.stations.push_back({"st" + std::to_string(i), i < 3 ? l.sections[4 * i].from : l.sections.back().to, 30.0 * i});
  l.tunnel_drag_factor = 1.75;
  l.driving = {0.45, 0.6, 0.35, line_units::kmh_to_ms(2.5)};
  return l;
}

TEST(LineFiles, RoundTripBitForBitInBothForms) {
  std::mt19937_64 rng(13);
  for (int k = 0; k < 200; ++k) {
    const LineSpec l = random_line(rng);
    EXPECT_EQ(line_from_json(line_to_json(l), "", nullptr), l) << line_to_json(l).dump();
    EXPECT_EQ(line_from_json_text(line_to_json(l).dump(), "x.json"), l);
    EXPECT_EQ(line_from_csv_text(line_to_csv(l), "x.csv"), l) << line_to_csv(l);
  }
  const LineSpec example = load_line_file(kLines + "neustadt-bergheim.json", "x.json");
  EXPECT_EQ(line_from_csv_text(line_to_csv(example), "x.csv"), example);
}

TEST(LineFiles, CsvMistakesNameTheFileRowAndColumn) {
  EXPECT_EQ(csv_errors(small_csv("section,20,30,0,,no,0,third,,\n")), "lines/x.csv:7: speed_limit_kmh: must be > 0\n");
  EXPECT_EQ(csv_errors(small_csv("section,21,30,0,,no,200,,,\n")),
            "lines/x.csv:7: from_km: leaves a gap: the section before (row 5) ends at 20 km, this one starts at 21 km\n");
  EXPECT_EQ(csv_errors(small_csv("section,19.5,30,0,,no,200,,,\n")),
            "lines/x.csv:7: from_km: overlaps the section before (row 5), which ends at 20 km: this one starts at 19.5 km\n");
  EXPECT_EQ(csv_errors(small_csv("section,20,20,0,,no,200,,,\n")), "lines/x.csv:7: to_km: must be greater than from_km (20 km)\n");
  EXPECT_EQ(csv_errors(small_csv("station,,,,,,,C,25,0\n")), "lines/x.csv:7: position_km: 25 km is outside the line (0 km .. 20 km)\n");
  EXPECT_EQ(csv_errors(small_csv("station,,,,,,,C,12,0\n")),
            "lines/x.csv:7: position_km: stations are listed in order along the line: 12 km is not beyond B (row 6, 19.5 km)\n");
  EXPECT_EQ(csv_errors(small_csv("station,,,,,,,C,19.8,-1\n")), "lines/x.csv:7: dwell_s: must be >= 0\n");
  EXPECT_EQ(csv_errors(small_csv("station,,,,,,,,19.8,0\n")), "lines/x.csv:7: name: is required (the station's name)\n");
  EXPECT_EQ(csv_errors(small_csv("section,20,30,0,,no,fast,,,\n")), "lines/x.csv:7: speed_limit_kmh: expected a number, got \"fast\"\n");
  EXPECT_EQ(csv_errors(small_csv("section,20,30,0,,no,,,,\n")), "lines/x.csv:7: speed_limit_kmh: is required\n");
  EXPECT_EQ(csv_errors(small_csv("section,20,30,0,0,no,200,,,\n")),
            "lines/x.csv:7: radius_m: must be > 0 (leave it empty for straight track)\n");
  EXPECT_EQ(csv_errors(small_csv("section,20,30,0,,maybe,200,,,\n")),
            "lines/x.csv:7: tunnel: expected yes or no (or true/false, 1/0; empty is no), got \"maybe\"\n");
  EXPECT_EQ(csv_errors(small_csv("section,20,30,150,,no,200,,,\n")),
            "lines/x.csv:7: gradient_permille: must be within -100 .. 100 per mille\n");
  EXPECT_EQ(csv_errors(small_csv("section,20,30,0,,no,200,,30,\n")),
            "lines/x.csv:7: position_km: a section row leaves this column empty (got \"30\")\n");
  EXPECT_EQ(csv_errors(small_csv("station,,,,,,350,C,19.8,0\n")),
            "lines/x.csv:7: speed_limit_kmh: a station row leaves this column empty (got \"350\")\n");
  EXPECT_EQ(csv_errors(small_csv("signal,20,30,0,,no,200,,,\n")), "lines/x.csv:7: kind: must be section or station, got \"signal\"\n");
  EXPECT_EQ(csv_errors(small_csv("section,20,30,0,,no,200\n")), "lines/x.csv:7: the row has fewer fields than the header row\n");
  EXPECT_EQ(csv_errors(small_csv("section,20,30,0,,no,200,,,,,\n")), "lines/x.csv:7: the row has more fields than the header row\n");
  EXPECT_EQ(csv_errors(small_csv("section,20,30,0,,no,200,\"open,,\n")), "lines/x.csv:7: a quoted field is not closed\n");
  // Several mistakes: all of them, in file order (a row the parser cannot split does not stop
  // it); the rules between rows (order, gaps) judge a file that reads cleanly.
  EXPECT_EQ(csv_errors(small_csv("section,20,30,0,,no,-1,,,\nsection,20,30\nsection,30,40,0,,no,x,,,\n")),
            "lines/x.csv:8: the row has fewer fields than the header row\n"
            "lines/x.csv:9: speed_limit_kmh: expected a number, got \"x\"\n");
  // Free comments and blank lines after the header do not shift the numbering.
  EXPECT_EQ(csv_errors(small_csv("# a comment\n\nsection,20,30,0,,no,0,,,\n")), "lines/x.csv:9: speed_limit_kmh: must be > 0\n");
  // Windows line ends.
  std::string crlf = small_csv("section,20,30,0,,no,0,,,\n");
  for (std::size_t p = crlf.find('\n'); p != std::string::npos; p = crlf.find('\n', p + 2)) crlf.insert(p, 1, '\r');
  EXPECT_EQ(csv_errors(crlf), "lines/x.csv:7: speed_limit_kmh: must be > 0\n");
}

TEST(LineFiles, CsvHeaderAndSettingsMistakes) {
  EXPECT_EQ(csv_errors("kind,from_km,to_km,speed_limit_kmh,position_km,colour\n"),
            "lines/x.csv:1: colour: unknown column (the columns are kind, from_km, to_km, gradient_permille, radius_m, "
            "curvature_per_m, tunnel, speed_limit_kmh, name, position_km, dwell_s)\n");
  EXPECT_EQ(csv_errors("kind,from_km,to_km,speed_limit_kmh,position_km,to_km\n"),
            "lines/x.csv:1: to_km: the column appears twice in the header row\n");
  EXPECT_EQ(csv_errors("# name: n\nkind,from_km,speed_limit_kmh,position_km\n"),
            "lines/x.csv:2: to_km: the header row lacks this column (the columns are kind, from_km, to_km, gradient_permille, "
            "radius_m, curvature_per_m, tunnel, speed_limit_kmh, name, position_km, dwell_s)\n");
  EXPECT_EQ(csv_errors("# name: n\n"), "lines/x.csv: no header row (kind, from_km, to_km, gradient_permille, radius_m, "
                                       "curvature_per_m, tunnel, speed_limit_kmh, name, position_km, dwell_s)\n");
  EXPECT_EQ(csv_errors(std::string("# colour: red\n").append(small_body())),
            "lines/x.csv:1: colour: unknown setting (the settings are name, description, tunnel_drag_factor, "
            "driving.max_acceleration, driving.max_deceleration, driving.max_jerk, driving.speed_margin_kmh; free comments go "
            "after the header row)\n");
  EXPECT_EQ(csv_errors(std::string("# name: n\n# driving.max_jerk: soft\n").append(small_body())),
            "lines/x.csv:2: driving.max_jerk: expected a number, got \"soft\"\n");
  EXPECT_EQ(csv_errors(std::string("# name: n\n# driving.max_jerk: 0\n").append(small_body())),
            "lines/x.csv: driving.max_jerk: must be > 0\n");
  EXPECT_EQ(csv_errors(std::string("# made up\n").append(kHeader)), "lines/x.csv:1: a comment before the header row is a setting, \"# key: value\" "
                                                 "(free comments go after the header row)\n");
  EXPECT_EQ(csv_errors(kHeader + "section,0,10,0,,no,200,,,\nstation,,,,,,,A,1,0\n"),
            "lines/x.csv: stations: a line needs at least two stations (the origin and the terminus)\n");
  EXPECT_EQ(csv_errors(kHeader + "station,,,,,,,A,1,0\n"), "lines/x.csv: sections: a line needs at least one section\n"
                                                          "lines/x.csv: stations: a line needs at least two stations (the origin and the terminus)\n");
  // Columns may come in any order, and the optional ones may be left out.
  const LineSpec l = line_from_csv_text("name,kind,speed_limit_kmh,to_km,from_km,position_km\n,section,200,10,0,\nA,station,,,,0\nB,station,,,,10\n",
                                        "x.csv");
  EXPECT_EQ(l.sections.at(0).to, 10000.0);
  EXPECT_EQ(l.sections.at(0).gradient_permille, 0.0);
}

TEST(LineFiles, JsonMistakesNameTheFileAndField) {
  json j = line_to_json(line_from_csv_text(small_csv(), "x.csv"));
  const auto errors = [&](const json& v) { return messages_of([&] { line_from_json_text(v.dump(), "lines/x.json"); }); };
  json bad = j;
  bad["sections"][1]["speed_limit_kmh"] = -3;
  EXPECT_EQ(errors(bad), "lines/x.json: sections[1].speed_limit_kmh: must be > 0\n");
  bad = j;
  bad["sections"][1]["from_km"] = 11;
  EXPECT_EQ(errors(bad), "lines/x.json: sections[1].from_km: leaves a gap: the section before (sections[0]) ends at 10 km, this one "
                         "starts at 11 km\n");
  bad = j;
  bad["sections"][0]["curvature_per_m"] = 1e-4;
  EXPECT_EQ(errors(bad), "lines/x.json: sections[0].curvature_per_m: give radius_m or curvature_per_m, not both\n");
  bad = j;
  bad["stations"][1]["platform"] = 2;
  EXPECT_EQ(errors(bad), "lines/x.json: stations[1].platform: unknown field\n");
  bad = j;
  bad["stations"][1].erase("position_km");
  EXPECT_EQ(errors(bad), "lines/x.json: stations[1].position_km: is required\n");
  bad = j;
  bad["driving"]["speed_margin_kmh"] = 260;
  EXPECT_EQ(errors(bad), "lines/x.json: driving.speed_margin_kmh: must be below every speed limit (sections[1] allows 250 km/h)\n");
  bad["driving"]["speed_margin_kmh"] = nullptr;  // a number, as every other number of a line
  EXPECT_EQ(errors(bad), "lines/x.json: driving.speed_margin_kmh: expected a number, got null\n");
  EXPECT_EQ(messages_of([] { line_from_json_text("{", "lines/x.json"); }).rfind("lines/x.json: malformed JSON", 0), 0u);
  EXPECT_EQ(messages_of([] { load_line_file("lines/x.txt", "x.txt"); }), "x.txt: a line file is .json or .csv\n");
  EXPECT_EQ(messages_of([] { load_line_file("/nonexistent/x.csv", "x.csv"); }),
            "x.csv: cannot be read: No such file or directory\n");
}

// The file is held to the engine's own rules, named in its rows and units: what the engine
// refuses of a line built in code, a file refuses with the same words.
TEST(LineFiles, AFileKeepsTheEnginesLineRules) {
  const LineSpec good = line_from_csv_text(small_csv(), "x.csv");
  const auto engine_says = [&](auto&& edit) {
    LineSpec l = good;
    edit(l);
    std::string out;
    for (const Error& e : check_line_rules(l, scenario_line_naming())) out += to_string(e) + "\n";
    return out;
  };
  // A radius under 1 m and a curvature over 1/m are one rule.
  EXPECT_EQ(csv_errors(small_csv("section,20,30,0,0.5,no,200,,,\n")),
            "lines/x.csv:7: radius_m: must be within 0 .. 1 1/m (a radius of at least 1 m)\n");
  EXPECT_EQ(engine_says([](LineSpec& l) { l.sections[1].curvature = 2.0; }),
            "line.sections[1].curvature: must be within 0 .. 1 1/m (a radius of at least 1 m)\n");
  // So is a negative curvature, named by the column the file gave it in.
  const std::string by_curvature = "kind,from_km,to_km,gradient_permille,curvature_per_m,tunnel,speed_limit_kmh,name,position_km,dwell_s\n";
  EXPECT_EQ(csv_errors("# name: Small\n" + by_curvature +
                       "station,,,,,,,A,0.5,30\nsection,0,10,12,-0.001,no,350,,,\nstation,,,,,,,B,9.5,0\n"),
            "lines/x.csv:4: curvature_per_m: must be within 0 .. 1 1/m (a radius of at least 1 m)\n");
  json j = line_to_json(good);
  j["sections"][1]["curvature_per_m"] = -1e-3;
  EXPECT_EQ(messages_of([&] { line_from_json_text(j.dump(), "lines/x.json"); }),
            "lines/x.json: sections[1].curvature_per_m: must be within 0 .. 1 1/m (a radius of at least 1 m)\n");
  EXPECT_EQ(engine_says([](LineSpec& l) { l.sections[1].curvature = -1e-3; }),
            "line.sections[1].curvature: must be within 0 .. 1 1/m (a radius of at least 1 m)\n");
  // The gradient's bound, the station's name and the speed margin.
  EXPECT_EQ(engine_says([](LineSpec& l) { l.sections[0].gradient_permille = 150.0; }),
            "line.sections[0].gradient_permille: must be within -100 .. 100 per mille\n");
  EXPECT_EQ(engine_says([](LineSpec& l) { l.stations[1].name.clear(); }), "line.stations[1].name: a station needs a name\n");
  EXPECT_EQ(engine_says([](LineSpec& l) { l.driving.speed_margin = 300 / 3.6; }),
            "line.driving.speed_margin: must be below every speed limit (line.sections[1] allows 69.44444444 m/s)\n");
  // The gap, quoted in metres by the engine and in kilometres by the file.
  EXPECT_EQ(engine_says([](LineSpec& l) { l.sections[1].from = 11e3; }),
            "line.sections[1].from: leaves a gap: the section before (line.sections[0]) ends at 10000 m, this one starts at 11000 m\n");
}

TEST(LineFiles, TheServerReadsLinesOnlyByNameInItsDirectory) {
  const LineResolver lines = lines_in_directory(kLines);
  EXPECT_EQ(lines("neustadt-bergheim.csv"), lines("neustadt-bergheim.json"));
  EXPECT_EQ(messages_of([&] { lines("../lines/neustadt-bergheim.json"); }),
            "\"../lines/neustadt-bergheim.json\": a line is named by its file name in the server's lines directory (GET "
            "/api/lines), without a directory\n");
  EXPECT_EQ(messages_of([&] { lines("/etc/passwd"); }).find("without a directory") != std::string::npos, true);
  EXPECT_EQ(messages_of([&] { lines("nowhere.json"); }).rfind("unknown line \"nowhere.json\" (", 0), 0u);
  const std::vector<std::string> names = line_file_names(kLines);
  EXPECT_NE(std::find(names.begin(), names.end(), "neustadt-bergheim.json"), names.end());
  for (const std::string& n : names) EXPECT_EQ(n.find(".scenario."), std::string::npos) << n;
}

}  // namespace
}  // namespace hstsim::codec
