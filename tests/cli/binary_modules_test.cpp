// The hstsim binary without the renderer and matio linked in: what it needs from the loader, and
// what it says when a module it opens on first use is not there. A copy of the binary in a
// temporary folder has no module beside it; the same copy with the modules in ../lib/hstsim is
// the container image's layout. The other tests of tests/cli run the built binary beside its
// modules (snapshot's PNG decoded, batch's plots and results.mat read back).

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#ifndef HSTSIM_BIN
#error "HSTSIM_BIN must name the hstsim executable"
#endif

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int status = -1;
  std::string out;
};

/// `cmd` through the shell, its stdout and stderr together.
Outcome shell(const std::string& cmd) {
  Outcome o;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return o;
  std::array<char, 4096> buf{};
  while (const std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) o.out.append(buf.data(), n);
  const int raw = ::pclose(p);
  o.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return o;
}

/// The NEEDED entries of an ELF file's dynamic section.
std::set<std::string> needed(const fs::path& file) {
  const Outcome o = shell("readelf -d " + file.string());
  EXPECT_EQ(o.status, 0) << o.out;
  std::set<std::string> libs;
  std::istringstream lines(o.out);
  for (std::string line; std::getline(lines, line);) {
    if (line.find("(NEEDED)") == std::string::npos) continue;
    const std::size_t a = line.find('['), b = line.find(']');
    if (a != std::string::npos && b > a) libs.insert(line.substr(a + 1, b - a - 1));
  }
  return libs;
}

bool any_starts_with(const std::set<std::string>& libs, const std::string& prefix) {
  for (const std::string& l : libs)
    if (l.rfind(prefix, 0) == 0) return true;
  return false;
}

const fs::path kBin(HSTSIM_BIN);
const char* const kHeavy[] = {"libOSMesa", "libEGL", "libGL", "libLLVM", "libmatio", "libhdf5", "libcurl"};

TEST(BinaryModules, TheBinaryNeedsNeitherTheGlStackNorMatio) {
  const std::set<std::string> direct = needed(kBin);
  ASSERT_FALSE(direct.empty());
  ASSERT_TRUE(any_starts_with(direct, "libc.so")) << "readelf did not read the binary";
  for (const char* lib : kHeavy) EXPECT_FALSE(any_starts_with(direct, lib)) << lib << " is NEEDED by " << kBin;
  // Nor through another library: everything the loader maps at start.
  const Outcome ldd = shell("ldd " + kBin.string());
  ASSERT_EQ(ldd.status, 0) << ldd.out;
  for (const char* lib : kHeavy) EXPECT_EQ(ldd.out.find(lib), std::string::npos) << lib << " is loaded at start:\n" << ldd.out;
}

TEST(BinaryModules, TheModulesBesideItHoldTheLibraries) {
  const fs::path dir = kBin.parent_path();
  EXPECT_TRUE(any_starts_with(needed(dir / "libhstsim_render.so"), "libOSMesa"));
  EXPECT_TRUE(any_starts_with(needed(dir / "libhstsim_mat.so"), "libmatio"));
}

class LoneBinary : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("hstsim_modules_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "bin");
    fs::copy_file(kBin, bin());
  }
  void TearDown() override { fs::remove_all(root_); }
  std::string bin() const { return (root_ / "bin" / "hstsim").string(); }
  /// The modules as the container image has them: /usr/local/bin/hstsim, /usr/local/lib/hstsim/.
  void install_modules() {
    fs::create_directories(root_ / "lib" / "hstsim");
    for (const char* m : {"libhstsim_render.so", "libhstsim_mat.so"})
      fs::copy_file(kBin.parent_path() / m, root_ / "lib" / "hstsim" / m);
  }
  fs::path root_;
};

TEST_F(LoneBinary, SnapshotNamesTheMissingRenderModule) {
  const std::string png = (root_ / "f.png").string();
  const Outcome o = shell("HSTSIM_MODULE_DIR= " + bin() + " snapshot --scenario paper-case1 --to 5 --out " + png);
  EXPECT_EQ(o.status, 2) << o.out;
  EXPECT_EQ(o.out.rfind("hstsim snapshot: cannot render: hstsim's module libhstsim_render.so is missing (looked in " +
                            (root_ / "bin").string(),
                        0),
            0u)
      << o.out;
  EXPECT_FALSE(fs::exists(png));
}

TEST_F(LoneBinary, RunWithMatNamesTheMissingMatModule) {
  const std::string out = (root_ / "out").string();
  const Outcome o =
      shell("HSTSIM_MODULE_DIR= " + bin() + " run --scenario paper-case1 --duration 1 --format mat --quiet --out " + out);
  EXPECT_EQ(o.status, 2) << o.out;
  EXPECT_NE(o.out.find("hstsim run: hstsim's module libhstsim_mat.so is missing"), std::string::npos) << o.out;
  EXPECT_FALSE(fs::exists(fs::path(out) / "trace.mat"));
}

TEST_F(LoneBinary, RunWithoutMatNeedsNoModule) {
  const std::string out = (root_ / "out").string();
  const Outcome o = shell("HSTSIM_MODULE_DIR= " + bin() + " run --scenario paper-case1 --duration 1 --quiet --out " + out);
  EXPECT_EQ(o.status, 0) << o.out;
  EXPECT_TRUE(fs::exists(fs::path(out) / "trace.csv"));
}

TEST_F(LoneBinary, FindsTheModulesInTheInstallLayout) {
  install_modules();
  const std::string png = (root_ / "f.png").string(), out = (root_ / "out").string();
  const Outcome snap = shell("HSTSIM_MODULE_DIR= " + bin() + " snapshot --scenario paper-case1 --to 5 --out " + png);
  EXPECT_EQ(snap.status, 0) << snap.out;
  EXPECT_TRUE(fs::exists(png));
  const Outcome mat =
      shell("HSTSIM_MODULE_DIR= " + bin() + " run --scenario paper-case1 --duration 1 --format mat --quiet --out " + out);
  EXPECT_EQ(mat.status, 0) << mat.out;
  EXPECT_TRUE(fs::exists(fs::path(out) / "trace.mat"));
}

TEST_F(LoneBinary, HstsimModuleDirNamesTheOnlyFolderLookedIn) {
  install_modules();
  const std::string png = (root_ / "f.png").string();
  // Set, it replaces the folders beside the binary (which hold the modules here).
  const Outcome o = shell("HSTSIM_MODULE_DIR=" + (root_ / "none").string() + " " + bin() +
                          " snapshot --scenario paper-case1 --to 5 --out " + png);
  EXPECT_EQ(o.status, 2) << o.out;
  EXPECT_NE(o.out.find("libhstsim_render.so is missing (looked in " + (root_ / "none").string() + ")"), std::string::npos)
      << o.out;
  // Pointed at the build tree's folder, the lone binary draws.
  const Outcome drawn = shell("HSTSIM_MODULE_DIR=" + kBin.parent_path().string() + " " + bin() +
                              " snapshot --scenario paper-case1 --to 5 --out " + png);
  EXPECT_EQ(drawn.status, 0) << drawn.out;
  EXPECT_TRUE(fs::exists(png));
}

}  // namespace
