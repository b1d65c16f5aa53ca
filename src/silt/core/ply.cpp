#include "silt/core/ply.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <sstream>

namespace silt::ply {
namespace {

struct TypeName {
  const char* name;
  Type type;
};
// The PLY 1.0 names and their sized aliases.
constexpr TypeName kTypeNames[] = {
    {"char", Type::Int8},     {"int8", Type::Int8},     {"uchar", Type::UInt8},   {"uint8", Type::UInt8},
    {"short", Type::Int16},   {"int16", Type::Int16},   {"ushort", Type::UInt16}, {"uint16", Type::UInt16},
    {"int", Type::Int32},     {"int32", Type::Int32},   {"uint", Type::UInt32},   {"uint32", Type::UInt32},
    {"float", Type::Float32}, {"float32", Type::Float32}, {"double", Type::Float64}, {"float64", Type::Float64}};

bool parseType(const std::string& name, Type& type) {
  for (const auto& t : kTypeNames)
    if (name == t.name) {
      type = t.type;
      return true;
    }
  return false;
}

// Reads values from the data part, binary or ascii, bounds-checked.
class Reader {
 public:
  Reader(const std::string& bytes, std::size_t start, bool ascii, bool bigEndian, const std::string& path)
      : bytes_(bytes), at_(start), ascii_(ascii), bigEndian_(bigEndian), path_(path) {}

  double next(Type type) {
    if (ascii_) return nextText();
    const int n = sizeOf(type);
    if (bytes_.size() - at_ < std::size_t(n)) throw Error(path_ + ": PLY data ends early");
    unsigned char raw[8];
    std::memcpy(raw, bytes_.data() + at_, n);
    at_ += n;
    if (bigEndian_)
      for (int i = 0, j = n - 1; i < j; ++i, --j) std::swap(raw[i], raw[j]);
    switch (type) {
      case Type::Int8: return double(std::int8_t(raw[0]));
      case Type::UInt8: return double(raw[0]);
      case Type::Int16: return load<std::int16_t>(raw);
      case Type::UInt16: return load<std::uint16_t>(raw);
      case Type::Int32: return load<std::int32_t>(raw);
      case Type::UInt32: return load<std::uint32_t>(raw);
      case Type::Float32: return load<float>(raw);
      case Type::Float64: return load<double>(raw);
    }
    return 0;
  }
  std::size_t remaining() const { return bytes_.size() - at_; }

 private:
  template <class T>
  static double load(const unsigned char* raw) {
    T v;
    std::memcpy(&v, raw, sizeof v);
    return double(v);
  }
  double nextText() {
    while (at_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[at_]))) ++at_;
    std::size_t end = at_;
    while (end < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[end]))) ++end;
    if (end == at_) throw Error(path_ + ": PLY data ends early");
    const std::string word = bytes_.substr(at_, end - at_);
    at_ = end;
    char* stop = nullptr;
    const double v = std::strtod(word.c_str(), &stop);
    if (stop == word.c_str() || *stop != '\0') throw Error(path_ + ": PLY data is not a number: '" + word + "'");
    return v;
  }

  const std::string& bytes_;
  std::size_t at_;
  bool ascii_, bigEndian_;
  const std::string& path_;
};

}  // namespace

int sizeOf(Type type) {
  switch (type) {
    case Type::Int8: case Type::UInt8: return 1;
    case Type::Int16: case Type::UInt16: return 2;
    case Type::Int32: case Type::UInt32: case Type::Float32: return 4;
    case Type::Float64: return 8;
  }
  return 0;
}

const char* nameOf(Type type) {
  switch (type) {
    case Type::Int8: return "char";
    case Type::UInt8: return "uchar";
    case Type::Int16: return "short";
    case Type::UInt16: return "ushort";
    case Type::Int32: return "int";
    case Type::UInt32: return "uint";
    case Type::Float32: return "float";
    case Type::Float64: return "double";
  }
  return "";
}

std::string encode(const std::vector<std::string>& comments, const std::vector<ElementToWrite>& elements) {
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\n";
  for (const auto& c : comments) header << "comment " << c << "\n";
  std::size_t dataBytes = 0;
  for (const auto& e : elements) {
    header << "element " << e.name << " " << e.count << "\n";
    std::size_t row = 0;
    for (const auto& c : e.columns) {
      header << "property " << nameOf(c.type) << " " << c.name << "\n";
      row += sizeOf(c.type);
    }
    if (e.triangles) {
      header << "property list uchar uint vertex_indices\n";
      row += 1 + 3 * 4;
    }
    dataBytes += row * e.count;
  }
  header << "end_header\n";
  std::string out = header.str();
  std::size_t at = out.size();
  out.resize(at + dataBytes);
  char* data = out.data();
  for (const auto& e : elements)
    for (std::size_t k = 0; k < e.count; ++k) {
      for (const auto& c : e.columns) {
        const int n = sizeOf(c.type);
        std::memcpy(data + at, static_cast<const char*>(c.base) + c.offsetBytes + k * c.strideBytes, n);
        at += n;
      }
      if (e.triangles) {
        data[at++] = 3;
        std::memcpy(data + at, (*e.triangles)[k].data(), 12);
        at += 12;
      }
    }
  return out;
}

const Property* Element::find(const std::string& property) const {
  for (const auto& p : properties)
    if (p.name == property) return &p;
  return nullptr;
}

const Element* File::find(const std::string& element) const {
  for (const auto& e : elements)
    if (e.name == element) return &e;
  return nullptr;
}

File decode(const std::string& bytes, const std::string& path) {
  File file;
  if (bytes.rfind("ply", 0) != 0) throw Error(path + ": not a PLY file (first line is not 'ply')");
  std::size_t at = 0;
  bool ended = false;
  while (at < bytes.size()) {
    std::size_t eol = bytes.find('\n', at);
    if (eol == std::string::npos) eol = bytes.size();
    std::string line = bytes.substr(at, eol - at);
    at = std::min(bytes.size(), eol + 1);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "format") words >> file.format;
    else if (word == "comment") {
      std::getline(words >> std::ws, word);
      file.comments.push_back(word);
    } else if (word == "element") {
      Element e;
      long long count = -1;
      words >> e.name >> count;
      if (count < 0 || count > 500000000) throw Error(path + ": PLY element '" + e.name + "' has a bad count");
      e.count = std::size_t(count);
      file.elements.push_back(e);
    } else if (word == "property") {
      if (file.elements.empty()) throw Error(path + ": PLY property before any element");
      Property p;
      std::string type, countType;
      words >> type;
      bool known;
      if (type == "list") {
        p.isList = true;
        words >> countType >> type >> p.name;
        known = parseType(countType, p.countType) && parseType(type, p.type);
      } else {
        words >> p.name;
        known = parseType(type, p.type);
      }
      if (!known) throw Error(path + ": PLY property '" + p.name + "' has an unknown type");
      file.elements.back().properties.push_back(p);
    } else if (word == "end_header") {
      ended = true;
      break;
    }
  }
  if (!ended) throw Error(path + ": the PLY header has no end_header");
  if (file.format != "ascii" && file.format != "binary_little_endian" && file.format != "binary_big_endian")
    throw Error(path + ": PLY format '" + file.format + "' is not ascii or binary");
  const bool ascii = file.format == "ascii";
  Reader in(bytes, at, ascii, file.format == "binary_big_endian", path);
  for (auto& e : file.elements) {
    if (e.properties.empty()) continue;  // nothing to read
    // Each value takes at least its size (binary) or a character (ascii): a
    // count beyond the data is refused before anything is allocated for it.
    std::size_t rowBytes = 0;
    for (const auto& p : e.properties) rowBytes += ascii ? 1 : std::size_t(sizeOf(p.isList ? p.countType : p.type));
    if (e.count > in.remaining() / rowBytes)
      throw Error(path + ": PLY element '" + e.name + "' has more rows than data");
    for (auto& p : e.properties) {
      if (p.isList) p.rowStart.reserve(e.count + 1);
      else p.values.reserve(e.count);
    }
    for (std::size_t k = 0; k < e.count; ++k)
      for (auto& p : e.properties) {
        if (!p.isList) {
          p.values.push_back(in.next(p.type));
          continue;
        }
        const double n = in.next(p.countType);
        if (!(n >= 0 && n <= 1000)) throw Error(path + ": PLY list of bad length");  // NaN too
        if (p.rowStart.empty()) p.rowStart.push_back(0);
        for (int item = 0; item < int(n); ++item) p.values.push_back(in.next(p.type));
        p.rowStart.push_back(p.values.size());
      }
  }
  return file;
}

}  // namespace silt::ply
