#pragma once
// results.csv on disk: read row by row (a row cut short by a killed process is recognised and
// left out), written row by row with every failure reported, and merged from several sorted
// tables into one (the shards of a campaign, or a resumed campaign's old and new rows) without
// holding more than one row of each in memory.

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace hstsim::study {

class ResultsReader {
 public:
  /// Opens `path` and reads its header. Throws std::runtime_error naming the file.
  explicit ResultsReader(const std::string& path);
  ~ResultsReader();
  ResultsReader(const ResultsReader&) = delete;
  ResultsReader& operator=(const ResultsReader&) = delete;

  const std::string& header() const { return header_; }
  const std::string& path() const { return path_; }
  /// The next row without its newline; false at the end. A last line without a newline (a write
  /// cut short by a killed process) is not returned: truncated() is then true.
  bool next(std::string& row);
  bool truncated() const { return truncated_; }

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
  std::string header_;
  bool truncated_ = false;
  char* buf_ = nullptr;
  std::size_t cap_ = 0;
};

class ResultsWriter {
 public:
  /// Creates (or truncates) `path` and writes the header. Throws std::runtime_error.
  ResultsWriter(const std::string& path, const std::string& header);
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  /// Appends rows (each with its newline) and hands them to the kernel, so that a killed process
  /// loses at most the rows of the sample it was writing. Throws std::runtime_error.
  void write(const std::string& rows);
  /// Closes; throws std::runtime_error if anything failed.
  void close();

 private:
  std::string path_;
  std::FILE* f_ = nullptr;
};

struct MergeStats {
  std::uint64_t rows = 0;
  std::uint64_t samples = 0;
};

/// Merges tables sorted by sample (each sample's rows together in one table) into `output`,
/// written beside it first and renamed into place. Every input must have `header`; a sample in
/// two inputs, rows out of order or a malformed row are errors naming the file and the sample.
/// `on_sample(sample, rows)` sees each merged sample with its rows. Throws std::runtime_error.
MergeStats merge_results(const std::vector<std::string>& inputs, const std::string& output, const std::string& header,
                         const std::function<void(std::uint64_t sample, std::uint64_t rows)>& on_sample = {});

}  // namespace hstsim::study
