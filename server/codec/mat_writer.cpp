#include "server/codec/mat_writer.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "server/codec/json_reader.hpp"
#include "server/codec/mat_file.hpp"
#include "server/codec/text_file.hpp"

namespace hstsim::codec {

MatVersion parse_mat_version(const std::string& text, const std::string& field) {
  if (const std::optional<MatVersion> v = kMatVersions.value_of(text)) return *v;
  throw Refusal(field, "must be " + kMatVersions.alternatives());
}

std::string mat_valid_name(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
    out += ok ? c : '_';
  }
  if (out.empty() || !((out[0] >= 'a' && out[0] <= 'z') || (out[0] >= 'A' && out[0] <= 'Z'))) out = "x" + out;
  if (out.size() > 63) out.resize(63);
  return out;
}

MatWriter::MatWriter(const std::string& path, const std::string& header, MatVersion version) : path_(path) {
  if (version == MatVersion::v73 && !mat_v73_available())
    throw std::runtime_error("cannot write " + path + ": this build's matio has no HDF5, so no MAT v7.3; use MAT v5");
  file_ = open_mat_file(path, header, version);
}

MatWriter::~MatWriter() = default;

void MatWriter::close() {
  std::unique_ptr<MatFile> f = std::move(file_);
  if (f) f->close();
}

MatFile& MatWriter::open_file() const {
  if (!file_) throw std::runtime_error("cannot write " + path_ + ": the file is closed");
  return *file_;
}

void MatWriter::doubles(const std::string& name, const std::vector<double>& column) { open_file().doubles(name, column); }

void MatWriter::texts(const std::string& name, const std::vector<std::string>& cells) { open_file().texts(name, cells); }

void MatWriter::structure(const std::string& name, const std::vector<MatField>& fields) {
  open_file().structure(name, fields);
}

std::string mat_bytes(const std::function<void(const std::string& path)>& write) {
  std::string path = (std::filesystem::temp_directory_path() / "hstsim-mat-XXXXXX").string();
  const int fd = ::mkstemp(path.data());
  if (fd < 0) throw std::runtime_error(std::string("cannot create a temporary file: ") + std::strerror(errno));
  ::close(fd);
  struct Remove {
    const std::string& p;
    ~Remove() { std::remove(p.c_str()); }
  } remove{path};
  write(path);
  return read_text_file(path);
}

}  // namespace hstsim::codec
