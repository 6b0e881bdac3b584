// The hstsim binary's matio entry points: the MAT module's, opened on the first MAT file. They
// replace, at link time, those of server/codec/matio_file.cpp (which the module holds), so that
// the binary links neither matio nor HDF5.

#include <memory>

#include "server/codec/mat_file.hpp"
#include "server/module/module_entries.hpp"
#include "server/module/module_loader.hpp"

namespace hstsim::codec {

std::unique_ptr<MatFile> open_mat_file(const std::string& path, const std::string& header, MatVersion version) {
  const auto open = reinterpret_cast<module::MatOpen>(module::module_symbol(module::kMatModule, module::kMatOpen));
  return std::unique_ptr<MatFile>(open(path, header, version));
}

bool mat_v73_available() {
  return reinterpret_cast<module::MatV73>(module::module_symbol(module::kMatModule, module::kMatV73))();
}

}  // namespace hstsim::codec
