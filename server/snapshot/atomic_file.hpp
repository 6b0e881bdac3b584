#pragma once
// A file that appears whole or not at all: written to a temporary file in the same directory,
// synced, then renamed over the target, so that a reader never sees half a PNG.

#include <cstdint>
#include <string>
#include <vector>

namespace hstsim::snapshot {

/// Throws std::runtime_error naming the file and the system's reason; leaves no temporary file.
void write_file_atomically(const std::string& path, const std::vector<std::uint8_t>& bytes);

}  // namespace hstsim::snapshot
