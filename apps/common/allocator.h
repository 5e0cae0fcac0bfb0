#pragma once
// The allocator's policy for the micro solvers' short-lived work matrices.
//
// glibc serves a request above 128 KiB by mmap and returns it to the kernel when it is freed;
// the next request of that size faults its pages in again. The static cell solver allocates
// about 2 MB of dense matrices per Newton iteration of an 80-grain cell, and on the project VM
// those page faults took two thirds of an evaluation (bench_cell: 11 ms, 3.2 ms with the
// blocks kept; docs/performance.md). Keeping freed blocks in the process (heap, not mmap,
// below 32 MiB, and no trimming below 256 MiB) removes that cost at the price of holding the
// largest working set reached.
#include <cstdlib> // defines __GLIBC__ with glibc
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace cosmic::apps {

inline void keep_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20); // glibc's largest on 64-bit
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

} // namespace cosmic::apps
