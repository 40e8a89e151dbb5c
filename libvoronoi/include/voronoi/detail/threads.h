// Thread limits of the parallel stages: one way to honour an options' `threads`.
// Internal (voronoi/detail/): shared by libvoronoi and libmedial, not part of the API.
#pragma once

#include <functional>

namespace voronoi {

/// The most threads a stage asks for: TBB's arena crashes on its way out from about 65536
/// (libtbb 2021.8, Debian 12: `vorotet distance --threads 70000` segfaulted). The option checks
/// refuse more (check_options of the jobs); run_with_threads takes at most this many.
inline constexpr int kMaxThreads = 1024;

/// Runs `stage` in a TBB arena of `threads` threads (at most kMaxThreads), or as called (TBB's
/// default) when `threads` <= 0. Results never depend on it; only how many cores it may use.
void run_with_threads(int threads, const std::function<void()>& stage);

}  // namespace voronoi
