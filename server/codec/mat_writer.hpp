#pragma once
// MATLAB files through matio, for every table hstsim writes as one (trace.mat, a campaign's
// results.mat): numeric columns as n x 1 double vectors, text columns as n x 1 cell arrays of
// char rows (what MATLAB's load() gives back as a cellstr: strcmp, categorical and table() take
// it as it is), and 1 x 1 structs of text, number and text-list fields for units, descriptions
// and metadata. MAT v5 always; v7.3 (HDF5) where this matio has it (mat_v73_available()).

#include <functional>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "engine/core/enum_table.hpp"


namespace hstsim::codec {

enum class MatVersion { v5, v73 };

inline constexpr EnumNames<MatVersion, 2> kMatVersions{"MAT version", {"5", "7.3"}, {MatVersion::v5, MatVersion::v73}};

/// "5" or "7.3"; throws Refusal naming `field` otherwise.
MatVersion parse_mat_version(const std::string& text, const std::string& field);
/// Whether this matio writes v7.3 (it needs HDF5), found by trying: matio has no query for it.
bool mat_v73_available();

/// A valid MATLAB variable or field name for `text`, as matlab.lang.makeValidName makes one:
/// every character but letters, digits and '_' becomes '_', a name that does not start with a
/// letter gets an 'x' in front, and it is cut to MATLAB's 63 characters.
std::string mat_valid_name(const std::string& text);

/// A struct field: text (1 x n char), a number (1 x 1 double) or a list of texts (1 x n cell).
struct MatField {
  std::string name;  // a valid MATLAB name
  std::variant<std::string, double, std::vector<std::string>> value;
};

class MatFile;

class MatWriter {
 public:
  /// Creates `path` with `header` as the v5 file's descriptive text (at most 116 bytes are kept).
  /// Throws std::runtime_error naming the file; for v7.3 without HDF5 it says so.
  MatWriter(const std::string& path, const std::string& header, MatVersion version);
  ~MatWriter();
  MatWriter(const MatWriter&) = delete;
  MatWriter& operator=(const MatWriter&) = delete;

  /// An n x 1 double vector (written from `column`, not copied). Each throws std::runtime_error
  /// naming the file and the variable.
  void doubles(const std::string& name, const std::vector<double>& column);
  /// An n x 1 cell array of 1 x k char rows (UTF-8 text).
  void texts(const std::string& name, const std::vector<std::string>& cells);
  /// A 1 x 1 struct.
  void structure(const std::string& name, const std::vector<MatField>& fields);
  /// Closes the file; throws std::runtime_error if that failed.
  void close();

 private:
  MatFile& open_file() const;  // throws once closed

  std::string path_;
  std::unique_ptr<MatFile> file_;
};

/// What `write(path)` writes, as bytes (for a download): written to a temporary file that is
/// removed afterwards, whatever happens.
std::string mat_bytes(const std::function<void(const std::string& path)>& write);

}  // namespace hstsim::codec
