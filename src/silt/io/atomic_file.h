#pragma once
#include <string>

namespace silt {

// Writes bytes to "path.tmp" and renames it over path, so that a reader (or
// a killed run) never sees a half-written file. Throws std::runtime_error.
void writeFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace silt
