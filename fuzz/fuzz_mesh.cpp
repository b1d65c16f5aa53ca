// libFuzzer target: any bytes as an OBJ or a PLY mesh (SILT_FUZZ_FORMAT).
// They must parse or be rejected with a MeshError; never crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "silt/boundary/mesh.h"

#ifndef SILT_FUZZ_FORMAT
#error "define SILT_FUZZ_FORMAT as \"obj\" or \"ply\""
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    (void)silt::parseMesh(bytes, SILT_FUZZ_FORMAT, "fuzz." SILT_FUZZ_FORMAT);
  } catch (const silt::MeshError&) {
  }
  return 0;
}
