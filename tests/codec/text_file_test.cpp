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

/// What `f` throws, or "(none)".
template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(none)";
}
std::string read_message_of(const std::string& path) {
  return message_of([&] { read_text_file(path); });
}
std::string write_message_of(const std::string& path) {
  return message_of([&] { write_text_file(path, "x"); });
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
  EXPECT_EQ(read_message_of((dir / "none.txt").string()), "cannot read " + (dir / "none.txt").string() + ": No such file or directory");
  EXPECT_EQ(read_message_of(dir.string()), "cannot read " + dir.string() + ": Is a directory");
  fs::remove_all(dir);
}

// A file that cannot be written names the file and the system's reason, and leaves neither the
// file nor its temporary behind.
TEST(TextFile, SaysWhichFileItCannotWriteAndWhy) {
  const fs::path dir = fs::temp_directory_path() / ("hstsim_text_file_w_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string missing = (dir / "no" / "a.txt").string();
  EXPECT_EQ(write_message_of(missing), "cannot write " + missing + ".tmp: No such file or directory");
  // A directory where the file should be: the temporary is written, the rename is refused.
  const std::string taken = (dir / "taken").string();
  fs::create_directories(fs::path(taken) / "inside");
  const std::string m = write_message_of(taken);
  EXPECT_EQ(m.rfind("cannot write " + taken + ": ", 0), 0u) << m;
  EXPECT_GT(m.size(), ("cannot write " + taken + ": ").size()) << m;
  EXPECT_FALSE(fs::exists(taken + ".tmp"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hstsim::codec
