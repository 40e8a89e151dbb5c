#pragma once
#include <string_view>

namespace medial {
/// Version of the medial library (matches the CMake project version).
std::string_view version();
}  // namespace medial
