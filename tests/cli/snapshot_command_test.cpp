// `hstsim snapshot` end to end, through the binary: exit status, the one-line error naming
// the field, nothing written on bad input, a decodable PNG otherwise.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "png_image.hpp"
#include "server/render/snapshot_look.hpp"

#ifndef HSTSIM_BIN
#error "HSTSIM_BIN must name the hstsim executable"
#endif

namespace hstsim::render::test {
namespace {

namespace fs = std::filesystem;

struct Outcome {
  int status = -1;
  std::string err;
};

Outcome run(const std::string& args, const std::string& env = "") {
  const fs::path err_file = fs::temp_directory_path() / ("hstsim_snapshot_err_" + std::to_string(::getpid()));
  const std::string cmd = env + " " + std::string(HSTSIM_BIN) + " snapshot " + args + " 2>" + err_file.string() + " >/dev/null";
  const int raw = std::system(cmd.c_str());
  Outcome o;
  o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(err_file);
  o.err.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  fs::remove(err_file);
  return o;
}

class SnapshotCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hstsim_snapshot_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string out() const { return (dir_ / "f.png").string(); }
  bool dir_is_empty() const { return fs::is_empty(dir_); }
  fs::path dir_;
};

TEST_F(SnapshotCommand, WritesThePngOfAShortRun) {
  const Outcome o = run("--scenario paper-case1 --to 30 --width 480 --height 300 --theme print --panels error,healthy --out " + out());
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.err, "");
  const Image img = read_png(out());
  EXPECT_EQ(img.width, 480);
  EXPECT_EQ(img.height, 300);
  // Atomic write: only the final file is left, no temporary.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 1);
}

TEST_F(SnapshotCommand, ALookRefusalIsWordedAsTheHttpQuerysIs) {
  // The same reader (read_snapshot_look) behind --width/--height/--theme/--panels and the
  // snapshot query: the command line says what GET /api/snapshot.png says, under "--" + field.
  const std::pair<std::string, render::SnapshotLookText> cases[] = {
      {"--width 20", {"20", std::nullopt, std::nullopt, std::nullopt}},
      {"--height 99999", {std::nullopt, "99999", std::nullopt, std::nullopt}},
      {"--theme dark", {std::nullopt, std::nullopt, "dark", std::nullopt}},
      {"--panels error,error", {std::nullopt, std::nullopt, std::nullopt, "error,error"}},
  };
  for (const auto& [args, text] : cases) {
    std::vector<Error> expected;
    render::read_snapshot_look(text, expected);
    ASSERT_EQ(expected.size(), 1u) << args;
    const Outcome o = run("--scenario paper-case1 " + args + " --out " + out());
    EXPECT_EQ(o.status, 2) << args;
    EXPECT_EQ(o.err, "hstsim snapshot: --" + expected[0].path + ": " + expected[0].message + "\n") << args;
  }
}

TEST_F(SnapshotCommand, BadArgumentsExitTwoNamingTheFieldAndWriteNothing) {
  const std::pair<std::string, std::string> cases[] = {
      {"--scenario paper-case1 --panels distance,torque", "--panels"},
      {"--scenario paper-case1 --from 50 --to 20", "--to"},
      {"--scenario paper-case1 --from -1", "--from"},
      {"--scenario paper-case1 --to 1e9", "--to"},
      {"--scenario paper-case1 --width 20", "--width"},
      {"--scenario paper-case1 --theme dark", "--theme"},
      {"--scenario no-such-preset", "scenario"},
  };
  for (const auto& [args, field] : cases) {
    const Outcome o = run(args + " --out " + out());
    EXPECT_EQ(o.status, 2) << args << ": " << o.err;
    EXPECT_NE(o.err.find(field), std::string::npos) << args << ": " << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << args << ": " << o.err;
    EXPECT_TRUE(dir_is_empty()) << args;
  }
  const Outcome no_dir = run("--scenario paper-case1 --out " + (dir_ / "missing" / "f.png").string());
  EXPECT_EQ(no_dir.status, 2);
  EXPECT_NE(no_dir.err.find("--out"), std::string::npos) << no_dir.err;
}

TEST_F(SnapshotCommand, ARenderFailureExitsOneWithTheReasonAndWritesNothing) {
  // No font, no figure: the renderer cannot be created.
  const Outcome o = run("--scenario paper-case1 --to 10 --out " + out(), "HSTSIM_FONT_DIR=/nonexistent");
  EXPECT_EQ(o.status, 1) << o.err;
  EXPECT_NE(o.err.find("DejaVuSans.ttf"), std::string::npos) << o.err;
  EXPECT_TRUE(dir_is_empty());
}

TEST_F(SnapshotCommand, ADivergedRunStillWritesItsPlotAndExitsOne) {
  // Like `hstsim run`: the output is written, the status says the run failed (that the recording
  // stops at the divergence and marks it: TrackRecording.ADivergedRunIsRecordedUpToThereAndMarked).
  const fs::path file = dir_ / "diverge.json";
  std::ofstream(file) << R"({"name": "diverge", "duration": 100, "initial": {"x": -0.5},
                            "limits": {"max_abs_e": 0.1}})";
  const Outcome o = run("--scenario " + file.string() + " --width 320 --height 200 --out " + out());
  EXPECT_EQ(o.status, 1) << o.err;
  EXPECT_NE(o.err.find("diverged at t = 0"), std::string::npos) << o.err;
  EXPECT_EQ(read_png(out()).width, 320);
}

TEST_F(SnapshotCommand, ABadScenarioFileNamesItsField) {
  const fs::path file = dir_ / "bad.json";
  std::ofstream(file) << R"({"name": "bad", "train": {"motors": 0}})";
  const Outcome o = run("--scenario " + file.string() + " --out " + out());
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find("train.motors"), std::string::npos) << o.err;
  EXPECT_FALSE(fs::exists(out()));
}

/// The pixels of the palette's colours 2 and 3 (the second and third runs of a comparison).
std::pair<int, int> compared_run_pixels(const Image& img) {
  const ThemeStyle& st = theme_style(Theme::light);
  int green = 0, purple = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      green += img.at(x, y) == st.palette[2];
      purple += img.at(x, y) == st.palette[3];
    }
  return {green, purple};
}

TEST_F(SnapshotCommand, AComparisonDrawsEveryRun) {
  const std::string common = " --to 30 --width 640 --height 400 --panels error,force --out " + out();
  Outcome o = run("--scenario paper-case1" + common);
  ASSERT_EQ(o.status, 0) << o.err;
  const auto [green0, purple0] = compared_run_pixels(read_png(out()));
  EXPECT_EQ(green0 + purple0, 0) << "one run: the colours of compared runs are not used";

  o = run("--scenario paper-case1 --compare adaptive,pid,fixed_gain" + common);
  ASSERT_EQ(o.status, 0) << o.err;
  EXPECT_EQ(o.err, "");
  const auto [green, purple] = compared_run_pixels(read_png(out()));
  EXPECT_GT(green, 100) << "pid's curves and swatch";
  EXPECT_GT(purple, 100) << "fixed_gain's curves and swatch";

  // The same from a file's "compare"; --compare replaces the file's list.
  const fs::path file = dir_ / "cmp.json";
  std::ofstream(file) << R"({"name": "cmp", "duration": 30, "compare": ["adaptive", {"name": "pid", "kind": "pid"}]})";
  o = run("--scenario " + file.string() + common);
  ASSERT_EQ(o.status, 0) << o.err;
  const auto [green2, purple2] = compared_run_pixels(read_png(out()));
  EXPECT_GT(green2, 100);
  EXPECT_EQ(purple2, 0) << "two runs";
}

TEST_F(SnapshotCommand, AComparisonsMistakesAreNamedAndADivergedRunExitsOne) {
  const fs::path bad = dir_ / "bad.json";
  std::ofstream(bad) << R"({"name": "bad", "compare": ["adaptive", "pdi"]})";
  Outcome o = run("--scenario " + bad.string() + " --out " + out());
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find("compare[1]"), std::string::npos) << o.err;
  o = run("--scenario paper-case1 --compare adaptive,pdi --out " + out());
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_NE(o.err.find("--compare"), std::string::npos) << o.err;
  fs::remove(bad);
  EXPECT_TRUE(dir_is_empty());

  // Both runs break the base scenario's limit at once (a comparison's entries change only the
  // controller); the message names each run, and the plot is still written.
  const fs::path file = dir_ / "diverge.json";
  std::ofstream(file) << R"({"name": "diverge", "duration": 20, "initial": {"x": -0.5}, "limits": {"max_abs_e": 0.1},
                            "compare": ["adaptive", "pid"]})";
  o = run("--scenario " + file.string() + " --width 320 --height 200 --panels error --out " + out());
  EXPECT_EQ(o.status, 1) << o.err;
  EXPECT_NE(o.err.find("diverge (run adaptive) diverged at t = 0"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("diverge (run pid) diverged at t = 0"), std::string::npos) << o.err;
  EXPECT_EQ(read_png(out()).width, 320);
}

}  // namespace
}  // namespace hstsim::render::test
