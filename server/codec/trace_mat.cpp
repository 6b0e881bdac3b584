#include "server/codec/trace_mat.hpp"

#include <matio.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "server/codec/json_reader.hpp"
#include "server/codec/trace_columns.hpp"

namespace hstsim::codec {

namespace {

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
using MatFile = std::unique_ptr<mat_t, MatCloser>;
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatVar = std::unique_ptr<matvar_t, VarFreer>;

/// A 1 x n char array (MATLAB text), its data copied.
matvar_t* char_var(const char* name, const std::string& text) {
  std::size_t dims[2] = {1, text.size()};
  return Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, const_cast<char*>(text.data()), 0);
}

matvar_t* scalar_var(const char* name, double v) {
  std::size_t dims[2] = {1, 1};
  return Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &v, 0);
}

/// A 1 x 1 struct named `name` with fields `names` (ownership of `values` passes to it).
MatVar struct_var(const char* name, const std::vector<std::string>& names, const std::vector<matvar_t*>& values) {
  std::vector<const char*> fields;
  for (const std::string& n : names) fields.push_back(n.c_str());
  std::size_t dims[2] = {1, 1};
  MatVar s(Mat_VarCreateStruct(name, 2, dims, fields.data(), static_cast<unsigned>(fields.size())));
  if (!s) throw std::runtime_error(std::string("cannot create the MAT struct ") + name);
  for (std::size_t i = 0; i < names.size(); ++i) Mat_VarSetStructFieldByName(s.get(), fields[i], 0, values[i]);
  return s;
}

void write_var(mat_t* mat, matvar_t* v, const std::string& path, const char* what) {
  if (!v || Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE) != 0)
    throw std::runtime_error("cannot write " + path + ": variable " + what + " failed");
}

}  // namespace

std::string trace_spacing_text(const Scenario& sc, std::uint64_t every_steps) {
  char buf[96];
  if (every_steps) std::snprintf(buf, sizeof buf, "every %llu steps of dt = %.17g s", static_cast<unsigned long long>(every_steps), sc.dt);
  else std::snprintf(buf, sizeof buf, "output_every = %.17g s", sc.output_every);
  return buf;
}

MatVersion parse_mat_version(const std::string& text, const std::string& field) {
  if (text == "5") return MatVersion::v5;
  if (text == "7.3") return MatVersion::v73;
  throw CodecError(field, "must be 5 or 7.3");
}

bool mat_v73_available() {
  static const bool available = [] {
    const std::string path = (std::filesystem::temp_directory_path() / ("hstsim-mat73-probe-" + std::to_string(::getpid()) + ".mat")).string();
    mat_t* m = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT73);
    if (m) Mat_Close(m);
    std::remove(path.c_str());
    return m != nullptr;
  }();
  return available;
}

void write_trace_mat(const std::string& path, const TraceTable& table, const TraceMatInfo& info, MatVersion version) {
  if (version == MatVersion::v73 && !mat_v73_available())
    throw std::runtime_error("cannot write " + path + ": this build's matio has no HDF5, so no MAT v7.3; use MAT v5");
  const std::string header = "MATLAB 5.0 MAT-file, written by hstsim " + info.version + ": trace of " + info.scenario;
  MatFile mat(Mat_CreateVer(path.c_str(), header.c_str(), version == MatVersion::v73 ? MAT_FT_MAT73 : MAT_FT_MAT5));
  if (!mat) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));

  std::vector<std::string> names;
  for (int k = 0; k < LightSample::channels(table.xi); ++k) names.emplace_back(LightSample::name(k));
  for (std::size_t k = 0; k < names.size(); ++k) {
    std::size_t dims[2] = {table.rows(), 1};
    // Not copied: the table outlives the write.
    MatVar v(Mat_VarCreate(names[k].c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                           const_cast<double*>(table.columns[k].data()), MAT_F_DONT_COPY_DATA));
    write_var(mat.get(), v.get(), path, names[k].c_str());
  }
  std::vector<matvar_t*> units, descriptions;
  for (std::size_t k = 0; k < names.size(); ++k) {
    const TraceColumnInfo ci = trace_column_info(static_cast<int>(k));
    units.push_back(char_var(nullptr, ci.unit));
    descriptions.push_back(char_var(nullptr, ci.description));
  }
  write_var(mat.get(), struct_var("units", names, units).get(), path, "units");
  write_var(mat.get(), struct_var("description", names, descriptions).get(), path, "description");
  // columns: the names in file order, one comma list (plain text reads the same in MATLAB,
  // Octave and scipy).
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ",") + n;
  MatVar meta = struct_var("metadata", {"scenario", "dt", "spacing", "source", "hstsim_version", "columns"},
                           {char_var(nullptr, info.scenario), scalar_var(nullptr, info.dt), char_var(nullptr, info.spacing),
                            char_var(nullptr, info.source), char_var(nullptr, info.version), char_var(nullptr, list)});
  write_var(mat.get(), meta.get(), path, "metadata");
  mat.reset();
}

std::string trace_mat_bytes(const TraceTable& table, const TraceMatInfo& info, MatVersion version) {
  std::string path = (std::filesystem::temp_directory_path() / "hstsim-trace-XXXXXX").string();
  const int fd = ::mkstemp(path.data());
  if (fd < 0) throw std::runtime_error(std::string("cannot create a temporary file: ") + std::strerror(errno));
  ::close(fd);
  struct Remove {
    const std::string& p;
    ~Remove() { std::remove(p.c_str()); }
  } remove{path};
  write_trace_mat(path, table, info, version);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (!in) throw std::runtime_error("cannot read back " + path);
  return bytes.str();
}

}  // namespace hstsim::codec
