// `hstsim run` as a user calls it: the files it writes, its exit status and its one-line errors.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "hstsim_process.hpp"

namespace {

namespace fs = std::filesystem;

using namespace cli_test;

class RunCommand : public cli_test::ScratchDirTest<false> {
 protected:
};

TEST_F(RunCommand, WritesTraceAndMetrics) {
  const Result r = hstsim("run --scenario paper-case2 --duration 20 --quiet --out " + dir_.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::istringstream trace(slurp(dir_ / "trace.csv"));
  std::string header;
  std::getline(trace, header);
  EXPECT_EQ(header.rfind("t,x,v,xm,vm,e,ev,F,nu0", 0), 0u) << header;
  std::string line, last;
  int rows = 0;
  while (std::getline(trace, line)) {
    if (rows == 3) {
      EXPECT_EQ(line.substr(0, line.find(',')), "0.3");  // the 0.1 s grid, printed short
    }
    last = line;
    ++rows;
  }
  EXPECT_EQ(rows, 201);
  EXPECT_EQ(last.substr(0, last.find(',')), "20");

  const nlohmann::json m = nlohmann::json::parse(slurp(dir_ / "metrics.json"));
  for (const char* key : {"max_abs_e", "rms_e", "max_abs_e_after_100s", "final_abs_e", "max_abs_ev", "max_abs_F", "steps",
                          "wall_s", "chattering_hz"})
    EXPECT_TRUE(m.contains(key)) << key;
  EXPECT_EQ(m["steps"], 20000);
  EXPECT_EQ(m["status"], "finished");
  EXPECT_TRUE(m["refused_commands"].empty()) << m.dump();
  EXPECT_NEAR(m["max_abs_e"].get<double>(), 0.55, 1e-9);  // the initial offset
}

TEST_F(RunCommand, SameRunTwiceGivesTheSameTrace) {
  ASSERT_EQ(hstsim("run --scenario paper-case3 --duration 30 --quiet --out " + (dir_ / "a").string()).status, 0);
  ASSERT_EQ(hstsim("run --scenario paper-case3 --duration 30 --quiet --out " + (dir_ / "b").string()).status, 0);
  EXPECT_EQ(slurp(dir_ / "a" / "trace.csv"), slurp(dir_ / "b" / "trace.csv"));
}

TEST_F(RunCommand, BaselineControllerOnTheSameScenario) {
  const std::string common = "run --scenario paper-case2 --duration 5 --quiet --out ";
  ASSERT_EQ(hstsim(common + (dir_ / "adaptive").string()).status, 0);
  const Result r = hstsim(common + (dir_ / "pid").string() + " --controller pid");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json m = nlohmann::json::parse(slurp(dir_ / "pid" / "metrics.json"));
  EXPECT_EQ(m["controller"], "pid");
  EXPECT_EQ(m["scenario"], "paper-case2");
  EXPECT_EQ(nlohmann::json::parse(slurp(dir_ / "adaptive" / "metrics.json"))["controller"], "adaptive");
  // The same train, reference and initial state; another force from the first step on.
  std::istringstream a(slurp(dir_ / "adaptive" / "trace.csv")), p(slurp(dir_ / "pid" / "trace.csv"));
  std::string ha, hp, a0, p0, a1, p1;
  std::getline(a, ha), std::getline(p, hp), std::getline(a, a0), std::getline(p, p0), std::getline(a, a1), std::getline(p, p1);
  EXPECT_EQ(ha, hp);
  auto first_cells = [](const std::string& row, int n) {
    std::size_t end = 0;
    for (int i = 0; i < n; ++i) end = row.find(',', end) + 1;
    return row.substr(0, end);
  };
  EXPECT_EQ(first_cells(a0, 5), first_cells(p0, 5)) << "t, x, v, xm, vm at t = 0";
  EXPECT_NE(first_cells(a1, 3), first_cells(p1, 3)) << "another motion by t = 0.1 s";
  EXPECT_NE(m["max_abs_F"], nlohmann::json::parse(slurp(dir_ / "adaptive" / "metrics.json"))["max_abs_F"]);
}

/// Bad input: exit status 2, one line naming what is wrong, nothing written.
void expect_refused(const Result& r, const std::string& words, const fs::path& dir) {
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(words), std::string::npos) << "expected \"" << words << "\" in: " << r.err;
  EXPECT_FALSE(fs::exists(dir / "trace.csv"));
  EXPECT_FALSE(fs::exists(dir / "metrics.json"));
}

TEST_F(RunCommand, RefusesBadArguments) {
  const std::string out = " --quiet --out " + dir_.string();
  expect_refused(hstsim("run" + out), "--scenario", dir_);
  expect_refused(hstsim("run --scenario paper-case9" + out), "neither a readable file nor a preset", dir_);
  expect_refused(hstsim("run --scenario paper-case2 --dt -1" + out), "--dt: must be > 0", dir_);
  expect_refused(hstsim("run --scenario paper-case2 --duration 0" + out), "--duration", dir_);
  expect_refused(hstsim("run --scenario paper-case2 --dt abc" + out), "--dt", dir_);
  expect_refused(hstsim("run --scenario paper-case2 --controller lqr" + out), "--controller", dir_);
  expect_refused(hstsim("run --scenario paper-case2 --frobnicate" + out), "frobnicate", dir_);
  expect_refused(hstsim("fly"), "fly", dir_);
}

TEST_F(RunCommand, RefusesBadScenarioFilesNamingTheField) {
  fs::create_directories(dir_);
  const fs::path bad = dir_ / "bad.json";
  std::ofstream(bad) << R"({"train": {"motors": 4}, "faults": [{"motor": 7, "from": 10}]})";
  expect_refused(hstsim("run --quiet --scenario " + bad.string() + " --out " + (dir_ / "o").string()), "faults[0].motor", dir_ / "o");
  std::ofstream(bad) << R"({"duration": 10,)";
  expect_refused(hstsim("run --quiet --scenario " + bad.string() + " --out " + (dir_ / "o").string()), "malformed JSON", dir_ / "o");
}

TEST_F(RunCommand, AFileWithSeveralMistakesHasThemAllReportedOneLineEach) {
  fs::create_directories(dir_);
  const fs::path bad = dir_ / "bad.json";
  std::ofstream(bad) << R"({"dt": 0, "train": {"motors": 4}, "faults": [{"motor": 7, "from": 10}],
                            "initial": {"estimate_ratio": -1}, "controller": {"r2": "fast"}})";
  const Result r = hstsim("run --quiet --scenario " + bad.string() + " --out " + (dir_ / "o").string());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err,
            "hstsim run: controller.r2: expected a number, got a string\n"
            "hstsim run: dt: must be > 0\n"
            "hstsim run: faults[0].motor: motor 7 out of range 1..4\n"
            "hstsim run: initial.estimate_ratio: must be > 0\n");
  EXPECT_FALSE(fs::exists(dir_ / "o" / "trace.csv"));
}

TEST_F(RunCommand, AScheduledCommandTheRunRefusesIsAWarningAndInTheMetrics) {
  // Valid as a file, refused when its time comes: fault 1 has already ended at t = 3 s.
  fs::create_directories(dir_);
  const fs::path sc = dir_ / "late_repair.json";
  std::ofstream(sc) << R"({"duration": 10, "faults": [{"motor": 1, "from": 1, "to": 2, "force": 0}],
    "schedule": [{"at": 3, "op": "repair", "id": 1}, {"at": 4, "op": "gains", "r2": 2.5}]})";
  const Result r = hstsim("run --quiet --scenario " + sc.string() + " --out " + dir_.string());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("warning: at t = 3 s, schedule[0].id: fault 1 already ended"), std::string::npos) << r.err;
  const nlohmann::json m = nlohmann::json::parse(slurp(dir_ / "metrics.json"));
  ASSERT_EQ(m["refused_commands"].size(), 1u) << m.dump();
  EXPECT_DOUBLE_EQ(m["refused_commands"][0]["t"].get<double>(), 3.0);
  EXPECT_NE(m["refused_commands"][0]["message"].get<std::string>().find("schedule[0]"), std::string::npos);
  EXPECT_EQ(m["status"], "finished");
}

TEST_F(RunCommand, DivergenceIsReportedWithStatus1) {
  fs::create_directories(dir_);
  const fs::path sc = dir_ / "literal.json";
  std::ofstream(sc) << R"({"duration": 400, "initial": {"x": 0.55},
    "controller": {"gains": {"a": 2, "b": 2, "c": 2, "theta": 2, "D": 2}}})";
  const Result r = hstsim("run --quiet --scenario " + sc.string() + " --out " + dir_.string());
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("diverged"), std::string::npos) << r.err;
  const nlohmann::json m = nlohmann::json::parse(slurp(dir_ / "metrics.json"));
  EXPECT_EQ(m["status"], "diverged");
  ASSERT_TRUE(m.contains("diverged_at"));
  // The trace is written up to the divergence.
  std::istringstream trace(slurp(dir_ / "trace.csv"));
  std::string line, last;
  while (std::getline(trace, line)) last = line;
  const double t_last = std::stod(last.substr(0, last.find(',')));
  EXPECT_LE(t_last, m["diverged_at"].get<double>());
  EXPECT_GT(t_last, m["diverged_at"].get<double>() - 0.1 - 1e-9) << "the last output time before it";
}

}  // namespace

namespace {

/// Runs the hstsim binary with `args`, capturing stdout (the comparison's table) in `err`.
Result hstsim_stdout(const std::string& args) { return run_hstsim(args, " 2>/dev/null"); }

/// paper-case2 with a compare list, shortened to `duration` seconds, written to `path`.
void write_comparison(const fs::path& path, const nlohmann::json& compare, double duration) {
  nlohmann::json j = nlohmann::json::parse(slurp(HSTSIM_SOURCE_DIR "/assets/scenarios/paper-case2.json"));
  j["duration"] = duration;
  j["compare"] = compare;
  std::ofstream(path) << j.dump(2);
}

TEST_F(RunCommand, EachComparedControllerRunsExactlyAsItDoesAlone) {
  fs::create_directories(dir_);
  const nlohmann::json sat = {{"name", "adaptive-sat"}, {"switching", {{"kind", "sat"}, {"eps", 1e-3}}}};
  write_comparison(dir_ / "cmp.json", nlohmann::json::array({"adaptive", "fixed_gain", "pid", sat}), 150.0);
  const Result table = hstsim_stdout("run --quiet --scenario " + (dir_ / "cmp.json").string() + " --out " + (dir_ / "cmp").string());
  ASSERT_EQ(table.status, 0);

  // Each alone: the base scenario with that controller, as a user would run it.
  const std::string base = "run --quiet --scenario paper-case2 --duration 150 --out ";
  for (const char* kind : {"fixed_gain", "pid"})
    ASSERT_EQ(hstsim(base + (dir_ / kind).string() + " --controller " + kind).status, 0);
  ASSERT_EQ(hstsim(base + (dir_ / "adaptive").string()).status, 0);
  nlohmann::json alone_sat = nlohmann::json::parse(slurp(HSTSIM_SOURCE_DIR "/assets/scenarios/paper-case2.json"));
  alone_sat["controller"]["switching"] = sat["switching"];
  std::ofstream(dir_ / "sat.json") << alone_sat.dump();
  ASSERT_EQ(hstsim("run --quiet --duration 150 --scenario " + (dir_ / "sat.json").string() + " --out " + (dir_ / "adaptive-sat").string()).status, 0);

  const nlohmann::json metrics = nlohmann::json::parse(slurp(dir_ / "cmp" / "metrics.json"));
  ASSERT_EQ(metrics.size(), 4u) << metrics.dump();
  for (const char* name : {"adaptive", "fixed_gain", "pid", "adaptive-sat"}) {
    const std::string traced = slurp(dir_ / "cmp" / (std::string("trace-") + name + ".csv"));
    ASSERT_GT(traced.size(), 1000u) << name;
    EXPECT_TRUE(traced == slurp(dir_ / name / "trace.csv")) << name << ": the trace differs from the run alone";
    nlohmann::json alone = nlohmann::json::parse(slurp(dir_ / name / "metrics.json"));
    nlohmann::json compared = metrics[name];
    for (nlohmann::json* m : {&alone, &compared}) {
      m->erase("wall_s");  // the machine's, not the run's
      m->erase("steps_per_second");
    }
    EXPECT_EQ(compared, alone) << name;
    EXPECT_NE(table.err.find(name), std::string::npos) << table.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "cmp" / "trace.csv"));
  // The table's rows in the order of the list, the adaptive law's error smallest.
  EXPECT_LT(table.err.find("\nadaptive "), table.err.find("\nfixed_gain "));
  EXPECT_LT(table.err.find("\npid "), table.err.find("\nadaptive-sat "));
  EXPECT_LT(metrics["adaptive"]["max_abs_e_after_100s"].get<double>(), metrics["fixed_gain"]["max_abs_e_after_100s"].get<double>());
  // Then the energy and comfort table, the runs again in the list's order, with metrics.json's figures.
  const std::size_t ride = table.err.find("\n\ncontroller ");
  ASSERT_NE(ride, std::string::npos) << table.err;
  EXPECT_NE(table.err.find("drawn", ride), std::string::npos);
  EXPECT_EQ(table.err.find("max delay"), std::string::npos) << "no line, no stop columns";
  std::size_t previous = ride;
  for (const char* name : {"adaptive", "fixed_gain", "pid", "adaptive-sat"}) {
    const std::size_t row = table.err.find(std::string("\n") + name + " ", previous + 1);
    ASSERT_NE(row, std::string::npos) << name << " in " << table.err;
    char drawn[32];
    std::snprintf(drawn, sizeof drawn, " %.2f ", metrics[name]["energy_drawn_kwh"].get<double>());
    EXPECT_NE(table.err.substr(row, table.err.find('\n', row + 1) - row).find(drawn), std::string::npos) << name;
    previous = row;
  }
}

TEST_F(RunCommand, CompareOnTheCommandLineNamesTheKinds) {
  const Result r = hstsim("run --quiet --scenario paper-case1 --duration 5 --compare pid,adaptive --out " + dir_.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "trace-pid.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "trace-adaptive.csv"));
  const nlohmann::json m = nlohmann::json::parse(slurp(dir_ / "metrics.json"));
  EXPECT_EQ(m["pid"]["controller"], "pid");
  EXPECT_EQ(m["adaptive"]["controller"], "adaptive");
}

TEST_F(RunCommand, ABadComparisonIsRefusedWithEveryMistakeAndWritesNothing) {
  fs::create_directories(dir_);
  write_comparison(dir_ / "bad.json", nlohmann::json::array({"adaptive", "pdi", "adaptive"}), 10.0);
  const Result r = hstsim("run --scenario " + (dir_ / "bad.json").string() + " --out " + (dir_ / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("hstsim run: compare[1]: unknown controller kind \"pdi\""), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("hstsim run: compare[2]: \"adaptive\" names two runs"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));

  const Result both = hstsim("run --scenario paper-case2 --compare pid --controller pid --out " + (dir_ / "out").string());
  EXPECT_EQ(both.status, 2);
  EXPECT_NE(both.err.find("hstsim run: --controller: a comparison runs the controllers it lists"), std::string::npos) << both.err;
  const Result unknown = hstsim("run --scenario paper-case2 --compare pid,pdi --out " + (dir_ / "out").string());
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("pdi"), std::string::npos) << unknown.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

}  // namespace

namespace {

// hstsim run --line: the line under a scenario is the scenario that names it, and a bad line file
// is named by file, row and column.
TEST_F(RunCommand, ALineReplacesTheScenariosModesAndReference) {
  fs::create_directories(dir_);
  const std::string lines = std::string(HSTSIM_SOURCE_DIR) + "/assets/lines/";
  const std::string named = lines + "neustadt-bergheim-motor-failure-freeze.scenario.json";
  // The same scenario without its line, and with the paper's time modes and reference instead.
  nlohmann::json bare = nlohmann::json::parse(slurp(named));
  bare.erase("line");
  bare["modes"].push_back({{"from", 400}, {"a", 0.00863}, {"b", 7.295e-06}, {"c", 2.24e-06}});
  bare["reference"] = {{"x0", 0}, {"transitions", {{{"t0", 0}, {"t1", 300}, {"v0", 0}, {"v1", 50}}}}};
  std::ofstream(dir_ / "bare.json") << bare.dump();
  const std::string opts = " --quiet --duration 120";
  ASSERT_EQ(hstsim("run --scenario " + named + opts + " --out " + (dir_ / "a").string()).status, 0);
  const Result b = hstsim("run --scenario " + (dir_ / "bare.json").string() + " --line " + lines + "neustadt-bergheim.csv" + opts +
                          " --out " + (dir_ / "b").string());
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(slurp(dir_ / "a" / "trace.csv"), slurp(dir_ / "b" / "trace.csv"));
  EXPECT_GT(slurp(dir_ / "a" / "trace.csv").size(), 1000u);

  // Alone: the default scenario on the line, standing at the first station.
  const Result alone = hstsim("run --line " + lines + "neustadt-bergheim.json" + opts + " --out " + (dir_ / "c").string());
  ASSERT_EQ(alone.status, 0) << alone.err;
  const std::string trace = slurp(dir_ / "c" / "trace.csv");
  const std::string first = trace.substr(trace.find('\n') + 1);
  EXPECT_EQ(first.substr(0, first.find(',', first.find(',') + 1)), "0,500");

  std::ofstream(dir_ / "bad.csv") << "kind,from_km,to_km,speed_limit_kmh,position_km,name\nsection,0,10,0,,\nstation,,,,0,A\nstation,,,,10,B\n";
  const Result bad = hstsim("run --quiet --line " + (dir_ / "bad.csv").string() + " --out " + (dir_ / "d").string());
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err, "hstsim run: --line: " + (dir_ / "bad.csv").string() + ":2: speed_limit_kmh: must be > 0\n");
  EXPECT_FALSE(fs::exists(dir_ / "d" / "trace.csv"));
  // A file that cannot be read is named once, as typed.
  const std::string missing = (dir_ / "no-such-line.csv").string();
  const Result unread = hstsim("run --quiet --line " + missing + " --out " + (dir_ / "e").string());
  EXPECT_EQ(unread.status, 2);
  EXPECT_EQ(unread.err, "hstsim run: --line: " + missing + ": cannot be read: No such file or directory\n");
  EXPECT_FALSE(fs::exists(dir_ / "e" / "trace.csv"));
}

}  // namespace
