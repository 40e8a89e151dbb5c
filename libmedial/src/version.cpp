#include "medial/version.h"

namespace medial {
std::string_view version() { return "0.1.0"; }
}  // namespace medial
