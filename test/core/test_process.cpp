#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdlib>

#include "dr_strategy/core/process.hpp"

namespace {

long minorFaults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

// Allocates, writes and frees one 24 MiB block; returns the minor page faults that cost.
long faultsOfOneBlock() {
  const size_t n = 24u << 20;
  const long before = minorFaults();
  void* block = std::malloc(n);
  volatile char* p = static_cast<volatile char*>(block);  // the writes must happen
  for (size_t i = 0; i < n; i += 4096) p[i] = 1;
  const long faults = minorFaults() - before;
  std::free(block);
  return faults;
}

}  // namespace

// What libtorch does every update: a large tensor freed and allocated again. Once the process
// keeps its freed memory, the second block reuses the first one's pages (6,144 pages of 4 KiB
// fault in on the first use; glibc's defaults fault them in again on every use).
TEST(Process, AFreedLargeBlockIsReusedWithoutNewPageFaults) {
  drs::core::keepFreedHeapMemory();
  EXPECT_GT(faultsOfOneBlock(), 3000);
  EXPECT_LT(faultsOfOneBlock(), 300);
  EXPECT_LT(faultsOfOneBlock(), 300);
}
