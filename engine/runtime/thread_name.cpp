#include "engine/runtime/thread_name.hpp"

#if defined(__linux__)
#include <pthread.h>

#include <cstring>
#endif

namespace hstsim::runtime {

void name_this_thread(const char* name) {
#if defined(__linux__)
  char buf[16];  // the kernel's limit, with the terminating zero
  std::strncpy(buf, name, sizeof buf - 1);
  buf[sizeof buf - 1] = '\0';
  pthread_setname_np(pthread_self(), buf);
#else
  (void)name;
#endif
}

}  // namespace hstsim::runtime
