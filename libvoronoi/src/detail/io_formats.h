// The strict per-format parsers behind read_scene. Each reads one whole in-memory file into a
// RawFile (vertices unwelded, polygons untriangulated, every index checked) or returns the
// first error, located by line (ascii) or element (binary). See docs/input-formats.md.
#pragma once

#include <string_view>

#include "detail/io_common.h"

namespace voronoi::detail {

/// OFF (also COFF, NOFF, STOFF and their combinations; 4OFF, nOFF and OFF BINARY are refused).
Error parse_off(std::string_view file, std::string_view stem, std::string_view bytes, RawFile& out);
/// Wavefront OBJ: v and f lines, o/g groups as objects, negative (relative) indices.
Error parse_obj(std::string_view file, std::string_view stem, std::string_view bytes, RawFile& out);
/// STL, ascii or binary (binary when the size is 84 + 50 n for the header's n).
Error parse_stl(std::string_view file, std::string_view stem, std::string_view bytes, RawFile& out);
/// PLY ascii, binary_little_endian and binary_big_endian.
Error parse_ply(std::string_view file, std::string_view stem, std::string_view bytes, RawFile& out);

}  // namespace voronoi::detail
