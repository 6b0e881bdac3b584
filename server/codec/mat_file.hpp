#pragma once
// The one place matio is called: a MAT file being written, behind MatWriter. It is matio's (and
// through it HDF5's and curl's) only entry point, so that the hstsim binary can leave matio out
// of its start: there, open_mat_file and mat_v73_available are the MAT module's, opened on the
// first MAT file (server/module/). Everything else (tests, benchmarks) links matio_file.cpp.

#include <memory>
#include <string>
#include <vector>

#include "server/codec/mat_writer.hpp"

namespace hstsim::codec {

/// What MatWriter writes through; each call throws std::runtime_error naming the file.
class MatFile {
 public:
  virtual ~MatFile() = default;
  virtual void doubles(const std::string& name, const std::vector<double>& column) = 0;
  virtual void texts(const std::string& name, const std::vector<std::string>& cells) = 0;
  virtual void structure(const std::string& name, const std::vector<MatField>& fields) = 0;
  /// Closes the file; the object must not be used afterwards.
  virtual void close() = 0;
};

/// Creates `path`; throws std::runtime_error naming it.
std::unique_ptr<MatFile> open_mat_file(const std::string& path, const std::string& header, MatVersion version);

}  // namespace hstsim::codec
