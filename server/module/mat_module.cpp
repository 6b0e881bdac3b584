// libhstsim_mat.so: matio, and through it HDF5 and curl, loaded by the binary on the first MAT
// file.

#include <type_traits>

#include "server/codec/mat_file.hpp"
#include "server/module/module_entries.hpp"

extern "C" __attribute__((visibility("default"))) hstsim::codec::MatFile* hstsim_mat_open(const std::string& path,
                                                                                       const std::string& header,
                                                                                       hstsim::codec::MatVersion version) {
  static_assert(std::is_same_v<decltype(&hstsim_mat_open), hstsim::module::MatOpen>);
  return hstsim::codec::open_mat_file(path, header, version).release();
}

extern "C" __attribute__((visibility("default"))) bool hstsim_mat_v73_available() {
  static_assert(std::is_same_v<decltype(&hstsim_mat_v73_available), hstsim::module::MatV73>);
  return hstsim::codec::mat_v73_available();
}
