// Thread limits of the parallel stages: one way to honour an options' `threads`.
// Internal (voronoi/detail/): shared by libvoronoi and libmedial, not part of the API.
#pragma once

#include <functional>

namespace voronoi {

/// Runs `stage` in a TBB arena of `threads` threads, or as called (TBB's default) when
/// `threads` <= 0. Results never depend on it; only how many cores the stage may use.
void run_with_threads(int threads, const std::function<void()>& stage);

}  // namespace voronoi
