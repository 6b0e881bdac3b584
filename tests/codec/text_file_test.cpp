// The one whole-file reader and writer: the bytes as they are, and one wording for a file that
// cannot be read, naming it and the system's reason.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "server/codec/text_file.hpp"

namespace hstsim::codec {
namespace {

namespace fs = std::filesystem;

std::string message_of(const std::string& path) {
  try {
    read_text_file(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(read)";
}

TEST(TextFile, ReadsBackTheBytesWrittenAndSaysWhichFileItCannotRead) {
  const fs::path dir = fs::temp_directory_path() / ("hstsim_text_file_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file = (dir / "a.txt").string();
  std::string bytes = "one\r\ntwo\n";
  bytes += '\0';
  bytes += std::string(200000, 'x');  // beyond one read's buffer
  write_text_file(file, bytes);
  EXPECT_EQ(read_text_file(file), bytes);
  EXPECT_FALSE(fs::exists(file + ".tmp"));
  write_text_file(file, "");
  EXPECT_EQ(read_text_file(file), "");
  EXPECT_EQ(message_of((dir / "none.txt").string()), "cannot read " + (dir / "none.txt").string() + ": No such file or directory");
  EXPECT_EQ(message_of(dir.string()), "cannot read " + dir.string() + ": Is a directory");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hstsim::codec
