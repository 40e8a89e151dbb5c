#include "voronoi/detail/threads.h"

#include <tbb/task_arena.h>

#include <algorithm>

namespace voronoi {

void run_with_threads(int threads, const std::function<void()>& stage) {
  if (threads > 0) {
    tbb::task_arena arena(std::min(threads, kMaxThreads));
    arena.execute(stage);
  } else {
    stage();
  }
}

}  // namespace voronoi
