// Files that appear whole or not at all, called directly.

#include "server/snapshot/atomic_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace hstsim::snapshot {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hstsim_atomic_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<std::uint8_t> read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  std::size_t entries() const { return std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}); }
  fs::path dir_;
};

TEST_F(AtomicFile, WritesAndReplacesLeavingNoTemporary) {
  const fs::path f = dir_ / "f.png";
  write_file_atomically(f.string(), {1, 2, 3});
  EXPECT_EQ(read(f), (std::vector<std::uint8_t>{1, 2, 3}));
  write_file_atomically(f.string(), {9});
  EXPECT_EQ(read(f), (std::vector<std::uint8_t>{9}));
  EXPECT_EQ(entries(), 1u);
}

TEST_F(AtomicFile, AMissingDirectoryIsNamedAndNothingIsLeft) {
  const fs::path f = dir_ / "missing" / "f.png";
  try {
    write_file_atomically(f.string(), {1});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
  EXPECT_EQ(entries(), 0u);
}

TEST_F(AtomicFile, ATargetThatCannotBeReplacedKeepsItsOldContentAndNoTemporary) {
  const fs::path target = dir_ / "busy";
  fs::create_directories(target / "inside");  // a non-empty directory: rename over it fails
  EXPECT_THROW(write_file_atomically(target.string(), {1}), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(target / "inside"));
  EXPECT_EQ(entries(), 1u);
}

}  // namespace
}  // namespace hstsim::snapshot
