#pragma once
// The shared libraries the hstsim binary opens on first use instead of at start: the renderer
// (OSMesa/EGL, and through OSMesa LLVM) and matio (and through it HDF5 and curl). Linked in, they
// made every command load 57 libraries and relocate them before main, for a run that draws and
// writes MATLAB files never. Each is a MODULE library installed beside the binary.
//
// Where a module is looked for, in order: $HSTSIM_MODULE_DIR alone if it is set; else the
// directory of the running binary (/proc/self/exe: the build tree, where the modules are built
// next to it), then ../lib/hstsim from there (an install: /usr/local/bin/hstsim and
// /usr/local/lib/hstsim/, as the container image has them).

#include <stdexcept>
#include <string>

namespace hstsim::module {

/// A module is not installed, or cannot be opened (a library it needs is missing); the message
/// names the file, where it was looked for, and the loader's reason.
class MissingModule : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The address of `symbol` in the module file `file` (e.g. "libhstsim_render.so"). The module is
/// opened once, on the first call, and stays loaded; safe from any thread. Throws MissingModule.
void* module_symbol(const std::string& file, const char* symbol);

}  // namespace hstsim::module
