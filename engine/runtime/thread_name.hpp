#pragma once
// Names for the process's threads, as `top -H`, `ps -L`, perf and gdb show them, and as
// tests/bench/server_load.sh finds the simulation thread to read its CPU time.

namespace hstsim::runtime {

/// Names the calling thread (Linux keeps the first 15 characters; elsewhere a no-op).
void name_this_thread(const char* name);

}  // namespace hstsim::runtime
