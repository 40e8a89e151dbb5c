// libFuzzer target of one reader (built once per format: VOROTET_FUZZ_PARSER is parse_off,
// parse_obj, parse_stl or parse_ply, VOROTET_FUZZ_NAME the file name in messages). Beyond "no
// crash, no leak, no UB": a failed read names the file and leaves a known status; a successful
// one has finite coordinates, every face at least 3 corners and every index in range; the peak
// heap stays within kHeapMultiple times the input size (docs/RELIABILITY.md).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string_view>

#include "detail/io_formats.h"
#include "fuzz_common.h"

namespace {

// A parse holds 24 bytes per vertex and 24 per face plus 4 per corner; the smallest records
// ("v 0 0 0\n", "f 1 1 1\n", 4-byte binary PLY faces) give about 9x the input, and vectors
// that grow by doubling up to 2x more (measured: 7.4x for 5000 "f 1 1 1" lines). A lying count
// must not reserve more than that, so 16x plus a small constant is the budget.
constexpr long long kHeapMultiple = 16;
constexpr long long kHeapSlack = 16 << 10;

void check_raw(const voronoi::detail::RawFile& raw) {
  using vorotet_fuzz::fail;
  for (const voronoi::Vec3& v : raw.vertices) {
    if (!std::isfinite(v.x()) || !std::isfinite(v.y()) || !std::isfinite(v.z())) {
      fail("a successful read holds a non-finite coordinate");
    }
  }
  std::uint64_t faces = 0;
  for (const voronoi::detail::RawObject& obj : raw.objects) {
    const std::size_t n = obj.face_count();
    if (obj.offsets.size() != n + 1 || obj.face_line.size() != n || obj.offsets[0] != 0 ||
        obj.offsets[n] != obj.corners.size()) {
      fail("a successful read's face arrays disagree");
    }
    for (std::size_t f = 0; f < n; ++f) {
      if (obj.offsets[f + 1] < obj.offsets[f] + 3) fail("a face with fewer than 3 corners");
    }
    for (std::uint32_t c : obj.corners) {
      if (c >= raw.vertices.size()) fail("a face index out of range");
    }
    faces += n;
  }
  if (faces != raw.raw_faces) fail("raw_faces differs from the faces read");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vorotet_fuzz::HeapWatch::install();
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  vorotet_fuzz::HeapWatch::start();
  long long peak = 0;
  {
    voronoi::detail::RawFile raw;
    const voronoi::Error e =
        voronoi::detail::VOROTET_FUZZ_PARSER(VOROTET_FUZZ_NAME, "fuzz", bytes, raw);
    if (e.ok()) {
      check_raw(raw);
    } else {
      if (e.file != VOROTET_FUZZ_NAME) vorotet_fuzz::fail("an error that does not name the file");
      if (e.message.empty()) vorotet_fuzz::fail("an error without a message");
      if (!voronoi::is_input_error(e.status)) vorotet_fuzz::fail("an error that is not input's");
      // A line number is one of the file's lines (or the one after its last).
      const auto lines = std::count(bytes.begin(), bytes.end(), '\n');
      if (e.line < 0 || e.line > lines + 1) vorotet_fuzz::fail("an error line outside the file");
    }
    peak = vorotet_fuzz::HeapWatch::stop();
  }
  vorotet_fuzz::check_heap(peak, size, kHeapMultiple, kHeapSlack);
  return 0;
}
