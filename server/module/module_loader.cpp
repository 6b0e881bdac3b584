#include "server/module/module_loader.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <system_error>
#include <vector>

namespace hstsim::module {

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> search_dirs() {
  if (const char* dir = std::getenv("HSTSIM_MODULE_DIR"); dir && *dir) return {fs::path(dir)};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path bin = exe.parent_path();
  return {bin, (bin / ".." / "lib" / "hstsim").lexically_normal()};
}

/// Opens `file` from the first directory holding it; throws MissingModule.
void* open_module(const std::string& file) {
  std::string looked;
  for (const fs::path& dir : search_dirs()) {
    const fs::path path = dir / file;
    looked += (looked.empty() ? "" : ", ") + dir.string();
    std::error_code ec;
    if (!fs::exists(path, ec)) continue;
    // RTLD_LOCAL: the module's copies of our code (and its libraries' symbols) stay its own.
    if (void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL)) return handle;
    throw MissingModule("cannot load hstsim's module " + path.string() + ": " + ::dlerror());
  }
  throw MissingModule("hstsim's module " + file + " is missing (looked in " + (looked.empty() ? "no directory" : looked) +
                      "): install it beside the binary, or in ../lib/hstsim, or set HSTSIM_MODULE_DIR");
}

}  // namespace

void* module_symbol(const std::string& file, const char* symbol) {
  static std::mutex mu;
  static std::map<std::string, void*> opened;  // never closed: the module's code and objects stay valid
  std::lock_guard lk(mu);
  void*& handle = opened[file];
  if (!handle) handle = open_module(file);
  ::dlerror();
  void* address = ::dlsym(handle, symbol);
  if (!address) throw MissingModule("hstsim's module " + file + " has no " + symbol + " (a module of another version?)");
  return address;
}

}  // namespace hstsim::module
