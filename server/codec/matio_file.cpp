#include "server/codec/mat_file.hpp"

#include <matio.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace hstsim::codec {

namespace {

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

/// A cell array of `rows` x `cols` holding `cells` as text (column-major, as MATLAB stores it).
MatVar cell_var(const char* name, const std::vector<std::string>& cells, std::size_t rows, std::size_t cols) {
  std::size_t dims[2] = {rows, cols};
  MatVar c(Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, nullptr, 0));
  if (!c) return c;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    matvar_t* t = char_var(nullptr, cells[i]);
    if (!t) return nullptr;
    Mat_VarSetCell(c.get(), static_cast<int>(i), t);  // the cell owns it now
  }
  return c;
}

void write_var(mat_t* mat, matvar_t* v, const std::string& path, const std::string& what) {
  if (!v || Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE) != 0)
    throw std::runtime_error("cannot write " + path + ": variable " + what + " failed");
}

class MatioFile : public MatFile {
 public:
  MatioFile(const std::string& path, const std::string& header, MatVersion version) : path_(path) {
  mat_ = Mat_CreateVer(path.c_str(), header.c_str(), version == MatVersion::v73 ? MAT_FT_MAT73 : MAT_FT_MAT5);
    if (!mat_) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  }
  ~MatioFile() override {
    if (mat_) Mat_Close(mat_);
  }

  void doubles(const std::string& name, const std::vector<double>& column) override {
    std::size_t dims[2] = {column.size(), 1};
    // Not copied: `column` outlives the write.
    MatVar v(Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(column.data()),
                           MAT_F_DONT_COPY_DATA));
    write_var(mat_, v.get(), path_, name);
  }

  void texts(const std::string& name, const std::vector<std::string>& cells) override {
    write_var(mat_, cell_var(name.c_str(), cells, cells.size(), 1).get(), path_, name);
  }

  void structure(const std::string& name, const std::vector<MatField>& fields) override {
    std::vector<const char*> names;
    for (const MatField& f : fields) names.push_back(f.name.c_str());
    std::size_t dims[2] = {1, 1};
    MatVar s(Mat_VarCreateStruct(name.c_str(), 2, dims, names.data(), static_cast<unsigned>(names.size())));
    if (!s) throw std::runtime_error("cannot write " + path_ + ": cannot create the struct " + name);
    for (const MatField& f : fields) {
      matvar_t* v = nullptr;
      if (const auto* text = std::get_if<std::string>(&f.value)) v = char_var(nullptr, *text);
      else if (const auto* number = std::get_if<double>(&f.value)) v = scalar_var(nullptr, *number);
      else {
        const auto& list = std::get<std::vector<std::string>>(f.value);
        v = cell_var(nullptr, list, 1, list.size()).release();
      }
      if (!v) throw std::runtime_error("cannot write " + path_ + ": cannot create " + name + "." + f.name);
      Mat_VarSetStructFieldByName(s.get(), f.name.c_str(), 0, v);  // the struct owns it now
    }
    write_var(mat_, s.get(), path_, name);
  }

  void close() override {
    mat_t* m = mat_;
    mat_ = nullptr;
    if (Mat_Close(m) != 0) throw std::runtime_error("cannot write " + path_ + ": closing it failed");
  }

 private:
  std::string path_;
  mat_t* mat_ = nullptr;
};

}  // namespace

std::unique_ptr<MatFile> open_mat_file(const std::string& path, const std::string& header, MatVersion version) {
  return std::make_unique<MatioFile>(path, header, version);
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

}  // namespace hstsim::codec
