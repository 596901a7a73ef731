#include "dr_strategy/core/process.hpp"

#include <malloc.h>
#include <unistd.h>

#include <cstdlib>

namespace drs::core {

void preferPassiveOpenMp(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY")) return;
  setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
  execv("/proc/self/exe", argv);  // only returns on failure: carry on with the active policy
}

void keepFreedHeapMemory() {
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);
}

}  // namespace drs::core
