// How no exception leaves the library: each entry point that returns a result with an `error`
// runs its body through no_throw, which turns an exception (an allocation that failed, a CGAL
// precondition or assertion) into kInternal in that result.
// Internal (voronoi/detail/): shared by libvoronoi and libmedial, not part of the API.
#pragma once

#include <exception>
#include <new>
#include <string>

#include "voronoi/status.h"

namespace voronoi {

/// body(), or a default Result whose `error` is kInternal naming the exception.
template <typename Result, typename Body>
Result no_throw(Body&& body) {
  std::string what;
  try {
    return body();
  } catch (const std::bad_alloc&) {
    what = "out of memory";
  } catch (const std::exception& e) {
    what = std::string("exception: ") + e.what();
  } catch (...) {
    what = "unknown exception";
  }
  Result failed;
  failed.error = make_error(Status::kInternal, what);
  return failed;
}

}  // namespace voronoi
