#pragma once
// Process-level settings that must be in place before libraries initialise.

namespace drs::core {

/// If OMP_WAIT_POLICY is unset, sets it to PASSIVE and re-executes the program with the same
/// arguments (the OpenMP runtime reads it only when it loads). Spinning OpenMP workers otherwise
/// starve every other process on a shared 2-core machine: measured 26 s vs 5.5 s per agent
/// update with a second learner running. Call first thing in main(); returns if the variable is
/// already set or the re-exec fails.
void preferPassiveOpenMp(char** argv);

/// Makes freed heap memory stay with the process: blocks up to 32 MiB come from the heap rather
/// than fresh mappings (M_MMAP_THRESHOLD) and the heap is given back to the system only above
/// 1 GiB of free space at its top (M_TRIM_THRESHOLD). libtorch allocates and frees its tensors
/// every update; with glibc's defaults each of those blocks was mapped and unmapped again, which
/// cost about 11,000 minor page faults per agent update (about 20 after). Call early in main().
void keepFreedHeapMemory();

}  // namespace drs::core
