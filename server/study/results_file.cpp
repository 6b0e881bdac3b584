#include "server/study/results_file.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "server/study/results_table.hpp"

namespace hstsim::study {

namespace {

[[noreturn]] void fail(const std::string& what, const std::string& path, int err) {
  throw std::runtime_error(what + " " + path + (err ? std::string(": ") + std::strerror(err) : std::string()));
}

}  // namespace

ResultsReader::ResultsReader(const std::string& path) : path_(path) {
  f_ = std::fopen(path.c_str(), "rb");
  if (!f_) fail("cannot read", path, errno);
  if (!next(header_)) {
    truncated_ = false;
    throw std::runtime_error(path + " has no header line");
  }
}

ResultsReader::~ResultsReader() {
  if (f_) std::fclose(f_);
  std::free(buf_);
}

bool ResultsReader::next(std::string& row) {
  const ssize_t n = ::getline(&buf_, &cap_, f_);
  if (n <= 0) {
    if (std::ferror(f_)) fail("cannot read", path_, errno);
    return false;
  }
  if (buf_[n - 1] != '\n') {
    truncated_ = true;
    return false;
  }
  row.assign(buf_, static_cast<std::size_t>(n - 1));
  return true;
}

ResultsWriter::ResultsWriter(const std::string& path, const std::string& header) : path_(path) {
  f_ = std::fopen(path.c_str(), "wb");
  if (!f_) fail("cannot write", path, errno);
  write(header + "\n");
}

ResultsWriter::~ResultsWriter() {
  if (f_) std::fclose(f_);
}

void ResultsWriter::write(const std::string& rows) {
  if (std::fwrite(rows.data(), 1, rows.size(), f_) != rows.size() || std::fflush(f_) != 0) fail("cannot write", path_, errno);
}

void ResultsWriter::close() {
  if (!f_) return;
  const int rc = std::fclose(f_);
  f_ = nullptr;
  if (rc != 0) fail("cannot write", path_, errno);
}

MergeStats merge_results(const std::vector<std::string>& inputs, const std::string& output, const std::string& header,
                         const std::function<void(std::uint64_t, std::uint64_t)>& on_sample) {
  struct Input {
    std::unique_ptr<ResultsReader> reader;
    std::string row;
    std::uint64_t sample = 0;
    bool live = false;
  };
  std::vector<Input> in(inputs.size());
  auto advance = [&](Input& x) {
    const std::uint64_t previous = x.sample;
    const bool had = x.live;
    x.live = x.reader->next(x.row);
    if (!x.live) {
      if (x.reader->truncated()) throw std::runtime_error(x.reader->path() + ": its last row is cut short");
      return;
    }
    if (!row_sample(x.row, x.sample)) throw std::runtime_error(x.reader->path() + ": a row does not start with a sample number");
    if (had && x.sample < previous)
      throw std::runtime_error(x.reader->path() + ": sample " + std::to_string(x.sample) + " comes after sample " +
                               std::to_string(previous) + " (the rows must be in sample order)");
  };
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    in[i].reader = std::make_unique<ResultsReader>(inputs[i]);
    if (in[i].reader->header() != header)
      throw std::runtime_error(inputs[i] + ": its columns differ from this campaign's (" + in[i].reader->header() + ")");
    advance(in[i]);
  }
  const std::string tmp = output + ".tmp";
  MergeStats stats;
  {
    ResultsWriter out(tmp, header);
    std::string chunk;
    for (;;) {
      Input* best = nullptr;
      for (Input& x : in)
        if (x.live && (!best || x.sample < best->sample)) best = &x;
      if (!best) break;
      const std::uint64_t s = best->sample;
      for (Input& x : in)
        if (&x != best && x.live && x.sample == s)
          throw std::runtime_error("sample " + std::to_string(s) + " is in both " + best->reader->path() + " and " +
                                   x.reader->path());
      std::uint64_t rows = 0;
      chunk.clear();
      while (best->live && best->sample == s) {
        chunk += best->row;
        chunk += '\n';
        ++rows;
        advance(*best);
      }
      out.write(chunk);
      stats.rows += rows;
      ++stats.samples;
      if (on_sample) on_sample(s, rows);
    }
    out.close();
  }
  std::error_code ec;
  std::filesystem::rename(tmp, output, ec);
  if (ec) throw std::runtime_error("cannot write " + output + ": " + ec.message());
  return stats;
}

}  // namespace hstsim::study
