#include "silt/io/checkpoint.h"

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "silt/io/atomic_file.h"
#include "silt/version.h"

namespace silt {
namespace {

constexpr char kMagic[8] = {'S', 'I', 'L', 'T', 'C', 'K', 'P', 'T'};

std::uint64_t fnv1a(const char* data, std::size_t size) {
  std::uint64_t hash = 1469598103934665603ull;
  for (std::size_t k = 0; k < size; ++k) {
    hash ^= std::uint8_t(data[k]);
    hash *= 1099511628211ull;
  }
  return hash;
}

template <typename T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

// Reads from a byte buffer, refusing to run past its end.
struct Reader {
  const std::string& bytes;
  const std::string& path;
  std::size_t at = 0;
  void read(void* to, std::size_t size) {
    if (size > bytes.size() - at) throw CheckpointError(path + ": checkpoint is truncated");
    std::memcpy(to, bytes.data() + at, size);
    at += size;
  }
  template <typename T>
  T get() {
    T value;
    read(&value, sizeof(T));
    return value;
  }
};

}  // namespace

// Every ledger field, one list for writing and reading.
// With defaults, so that a checkpoint written before a field existed still loads.
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(MassLedger, emittedCount, removedCount, emittedMass, removedMass,
                                                initialMass, initialStoredWater, absorbedCount, sandEmittedCount,
                                                sandMergedCount, sandEmittedMass, blockedCount, drainedWater)

std::string encodeCheckpoint(const World& world, int frame) {
  nlohmann::json header;
  header["siltVersion"] = kVersion;
  header["frame"] = frame;
  header["time"] = world.time;
  header["steps"] = world.steps;
  header["particleSteps"] = world.particleSteps;
  header["lastTimeStep"] = world.lastTimeStep;
  header["densityIterations"] = world.densityIterations;
  header["divergenceIterations"] = world.divergenceIterations;
  header["viscosityIterations"] = world.viscosityIterations;
  header["granularIterations"] = world.granularIterations;
  header["porePressureIterations"] = world.porePressureIterations;
  header["stepsBoundBy"] = world.stepsBoundBy;
  header["particles"] = world.particles.size();
  header["nextId"] = world.particles.nextId;
  header["ledger"] = world.ledger;
  nlohmann::json emitters = nlohmann::json::array();
  for (const auto& e : world.emitters)
    emitters.push_back({{"travelled", e.travelled}, {"started", e.started}, {"pendingDrops", e.pendingDrops},
                        {"randomState", e.randomState}, {"emitted", e.emitted}});
  header["emitters"] = emitters;
  const std::string headerText = header.dump();

  std::string out(kMagic, sizeof kMagic);
  put(out, kCheckpointFormat);
  put(out, std::uint32_t(sizeof(Real)));
  put(out, std::uint64_t(headerText.size()));
  out += headerText;
  // forEachColumn is not const; the columns are only read here.
  const_cast<ParticleStore&>(world.particles).forEachColumn([&](auto& column) {
    const std::uint64_t bytes = column.size() * sizeof(column[0]);
    put(out, bytes);
    out.append(reinterpret_cast<const char*>(column.data()), bytes);
  });
  put(out, fnv1a(out.data(), out.size()));
  return out;
}

void writeCheckpoint(const World& world, int frame, const std::string& path) {
  writeFileAtomically(path, encodeCheckpoint(world, frame));
}

int readCheckpoint(const std::string& path, World& world) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(path + ": cannot open the checkpoint");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string bytes = buffer.str();
  if (bytes.size() < sizeof kMagic + 24 || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(path + ": not a silt checkpoint");
  std::uint64_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof stored, sizeof stored);
  if (fnv1a(bytes.data(), bytes.size() - sizeof stored) != stored)
    throw CheckpointError(path + ": checkpoint is damaged (checksum mismatch)");
  Reader r{bytes, path, sizeof kMagic};
  const auto format = r.get<std::uint32_t>();
  if (format != kCheckpointFormat)
    throw CheckpointError(path + ": checkpoint format " + std::to_string(format) + ", this silt reads format " +
                          std::to_string(kCheckpointFormat));
  const auto realSize = r.get<std::uint32_t>();
  if (realSize != sizeof(Real))
    throw CheckpointError(path + ": checkpoint of a " + (realSize == 4 ? "float" : "double") +
                          " build; this silt is " + (sizeof(Real) == 4 ? "float" : "double"));
  const auto headerSize = r.get<std::uint64_t>();
  if (headerSize > bytes.size() - r.at) throw CheckpointError(path + ": checkpoint is truncated");
  std::string headerText(headerSize, '\0');
  r.read(headerText.data(), headerSize);
  nlohmann::json header;
  std::uint64_t count = 0;
  ParticleId nextId = 0;
  int frame = 0;
  try {
    header = nlohmann::json::parse(headerText);
    if (header.at("siltVersion").get<std::string>() != kVersion)
      throw CheckpointError(path + ": checkpoint written by silt " + header.at("siltVersion").get<std::string>() +
                            ", this is silt " + kVersion);
    if (header.at("emitters").size() != world.emitters.size() ||
        header.at("ledger").at("emittedCount").size() != world.ledger.emittedCount.size())
      throw CheckpointError(path + ": checkpoint does not fit the scene (emitters or materials differ)");
    count = header.at("particles").get<std::uint64_t>();
    nextId = header.at("nextId").get<ParticleId>();
    frame = header.at("frame").get<int>();
    world.time = header.at("time").get<double>();
    world.steps = header.at("steps").get<std::uint64_t>();
    world.particleSteps = header.at("particleSteps").get<std::uint64_t>();
    world.lastTimeStep = header.at("lastTimeStep").get<double>();
    world.densityIterations = header.value("densityIterations", std::uint64_t(0));
    world.divergenceIterations = header.value("divergenceIterations", std::uint64_t(0));
    world.viscosityIterations = header.value("viscosityIterations", std::uint64_t(0));
    world.granularIterations = header.value("granularIterations", std::uint64_t(0));
    world.porePressureIterations = header.value("porePressureIterations", std::uint64_t(0));
    world.stepsBoundBy = header.value("stepsBoundBy", decltype(world.stepsBoundBy){});
    header.at("ledger").get_to(world.ledger);
    world.ledger.blockedCount.resize(world.ledger.emittedCount.size(), 0);  // absent before emitters could be blocked
    for (std::size_t k = 0; k < world.emitters.size(); ++k) {
      const auto& e = header.at("emitters")[k];
      EmitterState& s = world.emitters[k];
      e.at("travelled").get_to(s.travelled);
      e.at("started").get_to(s.started);
      e.at("pendingDrops").get_to(s.pendingDrops);
      e.at("randomState").get_to(s.randomState);
      e.at("emitted").get_to(s.emitted);
    }
  } catch (const nlohmann::json::exception& e) {
    throw CheckpointError(path + ": checkpoint header is malformed (" + e.what() + ")");
  }
  if (count > bytes.size()) throw CheckpointError(path + ": checkpoint particle count exceeds its size");
  world.particles.forEachColumn([&](auto& column) {
    const auto bytesOfColumn = r.get<std::uint64_t>();
    if (bytesOfColumn != count * sizeof(column[0])) throw CheckpointError(path + ": checkpoint column size mismatch");
    column.resize(count);
    r.read(column.data(), bytesOfColumn);
  });
  world.particles.nextId = nextId;
  if (r.at + sizeof stored != bytes.size()) throw CheckpointError(path + ": checkpoint has trailing bytes");
  for (const MaterialIndex m : world.particles.material)
    if (m >= world.materials.size()) throw CheckpointError(path + ": checkpoint names a material the scene lacks");
  return frame;
}

}  // namespace silt
