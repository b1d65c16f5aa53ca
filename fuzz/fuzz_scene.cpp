// libFuzzer target: any bytes as a scene file. It must be rejected with a
// SceneError (or parse); never crash, hang or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <string>

#include "silt/scene/scene_parser.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const silt::OrderedJson document = silt::OrderedJson::parse(text);
    (void)silt::parseScene(document, "fuzz.json");
  } catch (const nlohmann::json::exception&) {
  } catch (const silt::SceneError&) {
  }
  return 0;
}
