#pragma once
// Process-level settings that must be in place before libraries initialise.

namespace drs::core {

/// If OMP_WAIT_POLICY is unset, sets it to PASSIVE and re-executes the program with the same
/// arguments (the OpenMP runtime reads it only when it loads). Spinning OpenMP workers otherwise
/// starve every other process on a shared 2-core machine: measured 26 s vs 5.5 s per agent
/// update with a second learner running. Call first thing in main(); returns if the variable is
/// already set or the re-exec fails.
void preferPassiveOpenMp(char** argv);

/// Makes freed heap memory stay with the process: every block comes from the heap, never from a
/// fresh mapping (M_MMAP_MAX 0), and the heap is never given back to the system (M_TRIM_THRESHOLD
/// -1), so the process keeps its peak. libtorch allocates and frees its tensors every update;
/// with glibc's defaults each large block was mapped and unmapped again, and its first writes
/// page-faulted (a third of the time of the K-NN reward's distance blocks at paper sizes; about
/// 11,000 minor faults per cpu-preset update). Call early in main().
void keepFreedHeapMemory();

}  // namespace drs::core
