#pragma once
// The one PLY reader and writer (Turk's polygon file format), for every file
// silt reads or writes as PLY: boundary meshes, particle frames, surface
// meshes and sand grains. It lives in core/ because meshes are read on the
// boundary floor and frames written on the io floor.
//
// The writer writes binary little-endian, row by row, from columns the
// caller points at (no copy). The reader reads ascii, binary little- and
// big-endian, any elements, scalar and list properties, into doubles (which
// hold every PLY scalar exactly, 64-bit integers aside, which PLY lacks).
#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace silt::ply {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

// Bytes of a value of the type; its PLY name ("float", "uchar", ...).
int sizeOf(Type type);
const char* nameOf(Type type);

// A malformed or truncated file: the message starts with the path given.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// --- writing ---

// A scalar property: row k's value is the sizeOf(type) bytes at
// base + offsetBytes + k * strideBytes, already of that type. The address is
// formed only for rows that exist, so an empty column may have a null base.
struct Column {
  std::string name;
  Type type;
  const void* base;
  std::size_t offsetBytes;
  std::size_t strideBytes;
};

// Component `component` of rows of `perRow` values of T, one row after another.
template <class T>
Column column(std::string name, Type type, const T* data, std::size_t component = 0, std::size_t perRow = 1) {
  return {std::move(name), type, data, component * sizeof(T), perRow * sizeof(T)};
}

struct ElementToWrite {
  std::string name;
  std::size_t count = 0;
  std::vector<Column> columns;
  // A face element's "property list uchar uint vertex_indices", three per row
  // (count is then triangles->size()).
  const std::vector<std::array<std::uint32_t, 3>>* triangles = nullptr;
};

// The whole file: header (format, comments, elements), then the rows.
std::string encode(const std::vector<std::string>& comments, const std::vector<ElementToWrite>& elements);

// --- reading ---

struct Property {
  std::string name;
  Type type = Type::Float32;  // of the values (a list's items)
  bool isList = false;
  Type countType = Type::UInt8;  // a list's length type
  std::vector<double> values;    // count values, or every list's items one after the other
  std::vector<std::size_t> rowStart;  // lists only: row k is values[rowStart[k], rowStart[k + 1])
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
  const Property* find(const std::string& property) const;
};

struct File {
  std::string format;  // "ascii", "binary_little_endian" or "binary_big_endian"
  std::vector<std::string> comments;
  std::vector<Element> elements;
  const Element* find(const std::string& element) const;
};

// Parses a PLY file's bytes; path is for messages. Throws Error on a bad
// header, an unknown type, a count larger than the data, or data that ends early.
File decode(const std::string& bytes, const std::string& path);

}  // namespace silt::ply
