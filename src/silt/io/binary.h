#pragma once
// Little-endian binary records for the PLY, VTU and checkpoint writers.
#include <cstring>
#include <string>

namespace silt {

// Appends the bytes of a trivially copyable value (x86 and ARM are little-endian).
template <typename T>
void appendRaw(std::string& out, const T& value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

}  // namespace silt
