// Allocator settings shared by the programs (not the libraries: they are the process's choice).
#pragma once

#include <malloc.h>

namespace vorotet_apps {

/// Keeps freed memory in glibc's heap for reuse instead of returning it to the system: the grid
/// and the offset regrow vectors of tens of MB round after round, and every page handed back
/// and taken again is a fresh page fault (6.8% of `vorotet offset fandisk.off --distance 1%` by
/// perf, spread over label pools, cell arrays, caches and OpenMesh). Blocks up to 32 MiB (glibc's
/// largest mmap threshold) then come from the heap, which is trimmed only above 1 GiB free.
/// Measured: fandisk +1% 4.96 -> 4.84 s, flange +1% 2.69 -> 2.52 s (minimum of 4 alternating runs).
inline void keep_freed_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  mallopt(M_TOP_PAD, 64 << 20);
}

}  // namespace vorotet_apps
