// The Python binding of silt::Simulation (pybind11). The pure-Python part,
// python/silt/__init__.py, turns dicts and keyword overrides into what these
// functions take.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "silt/api/simulation.h"
#include "silt/boundary/mesh.h"
#include "silt/io/checkpoint.h"
#include "silt/io/frame_reader.h"
#include "silt/scene/scene_parser.h"
#include "silt/sim/step.h"
#include "silt/version.h"

namespace py = pybind11;

namespace {

// A mesh problem of a scene is a scene problem, with the CLI's message.
template <class F>
auto translatingErrors(const std::string& source, F&& f) {
  try {
    return f();
  } catch (const silt::MeshError& e) {
    throw silt::SceneError(std::string(e.what()) + " (mesh of scene " + source + ")");
  }
}

template <class T>
py::array_t<T> column(const std::vector<T>& values, std::size_t rows, int components) {
  std::vector<py::ssize_t> shape{py::ssize_t(rows)};
  if (components > 1) shape.push_back(components);
  py::array_t<T> a(shape);
  if (!values.empty()) std::memcpy(a.mutable_data(), values.data(), values.size() * sizeof(T));
  return a;
}

// A frame as {"time", "index", "position": (n,3), "velocity": (n,3), "id": (n,), ...}.
py::dict frameToDict(const silt::Frame& f) {
  py::dict d;
  d["time"] = f.time;
  d["index"] = f.index;
  d["position"] = column(f.position, f.count, 3);
  for (const auto& a : f.attributes) {
    if (a.type == silt::FrameAttribute::Type::Float32) d[a.name.c_str()] = column(a.floats, f.count, a.components);
    else d[a.name.c_str()] = column(a.ints, f.count, a.components);
  }
  return d;
}

// {"simulation.endTime": 0.5} -> {"simulation.endTime=0.5"}, the values as JSON,
// as `silt run --set` takes them.
std::vector<std::string> overrideStrings(const py::object& overrides) {
  std::vector<std::string> out;
  if (overrides.is_none()) return out;
  if (!py::isinstance<py::dict>(overrides)) throw py::type_error("overrides must be a dict of 'dotted.path': value");
  const py::object dumps = py::module_::import("json").attr("dumps");
  for (const auto& [path, value] : overrides.cast<py::dict>())
    out.push_back(py::str(path).cast<std::string>() + "=" + dumps(value).cast<std::string>());
  return out;
}

// A scene from a path (str or os.PathLike) or a dict.
silt::Scene loadScene(const py::object& source, const py::object& overrides) {
  const std::vector<std::string> assignments = overrideStrings(overrides);
  if (py::isinstance<py::dict>(source)) {
    const std::string name = "<dict>";
    const std::string text = py::module_::import("json").attr("dumps")(source).cast<std::string>();
    silt::OrderedJson document = silt::OrderedJson::parse(text);
    for (const auto& o : assignments) silt::applyOverride(document, o, name);
    return silt::parseScene(document, name);
  }
  const std::string file = py::str(py::module_::import("os").attr("fspath")(source)).cast<std::string>();
  return silt::loadScene(file, assignments);
}

// Asked before each step while the GIL is released: takes it back for a
// moment so that Ctrl-C (Python's SIGINT handler) can stop the simulation
// between two steps.
struct SignalWatch {
  bool interrupted = false;
  bool operator()() {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) interrupted = true;
    return interrupted;
  }
};

}  // namespace

PYBIND11_MODULE(_silt, m) {
  m.doc() = "silt: water and sand in one SPH simulation (the C++ core; import silt, not this)";
  m.attr("__version__") = silt::kVersion;
  m.attr("git_revision") = silt::kGitRevision;

  // Bad input (the CLI's exit code 2) raises SceneError, with the CLI's message.
  auto& sceneError = py::register_exception<silt::SceneError>(m, "SceneError", PyExc_ValueError);
  py::register_exception<silt::CheckpointError>(m, "CheckpointError", sceneError.ptr());
  // The physics failed (the CLI's exit code 3).
  py::register_exception<silt::SimulationError>(m, "SimulationError", PyExc_RuntimeError);
  py::register_exception<silt::FrameReadError>(m, "FrameReadError", PyExc_ValueError);

  py::class_<silt::Scene>(m, "Scene", "A validated scene, every default resolved")
      .def_property_readonly("file", [](const silt::Scene& s) { return s.file; })
      .def("to_json", [](const silt::Scene& s) { return silt::sceneToJson(s).dump(); },
           "The resolved scene as JSON text (what run.json holds under \"scene\")");

  m.def("load_scene", &loadScene, py::arg("source"), py::arg("overrides") = py::none(),
        "A validated scene from a file path or a dict (docs/scene-format.md). overrides: {\"dotted.path\": value},\n"
        "as `silt run --set path=value`. Relative mesh paths of a dict scene resolve from the current folder.");

  py::class_<silt::Simulation>(m, "Simulation", "A running simulation")
      .def(py::init([](const py::object& source, int threads) {
             const silt::Scene scene =
                 py::isinstance<silt::Scene>(source) ? source.cast<silt::Scene>() : loadScene(source, py::none());
             auto sim = translatingErrors(scene.file, [&] {
               py::gil_scoped_release release;
               return silt::Simulation(scene);
             });
             sim.setThreads(threads);
             return sim;
           }),
           py::arg("scene"), py::arg("threads") = 0,
           "A simulation of a Scene (from load_scene), a scene file's path or a scene dict")
      .def_static(
          "resume",
          [](const std::string& dir, const py::object& overrides, int threads) {
            auto sim = translatingErrors(dir + "/run.json", [&] {
              py::gil_scoped_release release;
              return silt::Simulation::resume(dir, overrideStrings(overrides));
            });
            sim.setThreads(threads);
            return sim;
          },
          py::arg("dir"), py::arg("overrides") = py::none(), py::arg("threads") = 0,
          "Continues a stopped run from dir/run.json and dir/checkpoint.silt")
      .def_property_readonly("time", &silt::Simulation::time)
      .def_property_readonly("end_time", [](const silt::Simulation& s) { return s.schedule().endTime; })
      .def_property_readonly("fps", [](const silt::Simulation& s) { return s.schedule().fps; })
      .def_property_readonly("frame_count", [](const silt::Simulation& s) { return s.schedule().frameCount(); })
      .def_property_readonly("next_frame", &silt::Simulation::nextFrame)
      .def_property_readonly("steps", [](const silt::Simulation& s) { return s.world().steps; })
      .def_property_readonly(
          "stages",
          [](const silt::Simulation& s) {
            std::vector<std::string> names;
            for (const auto& stage : s.world().stages) names.push_back(stage->name());
            return names;
          },
          "The stages one step runs, in order: what the scene needs (sim/stage.h)")
      .def_property_readonly("particle_count", [](const silt::Simulation& s) { return s.world().particles.size(); })
      .def_property_readonly("threads", &silt::Simulation::threads)
      .def_property_readonly("scene", &silt::Simulation::scene, py::return_value_policy::copy)
      .def(
          "advance_to",
          [](silt::Simulation& s, double t) {
            // A target a few ulps before now (0.3 after advancing to 0.1 + 0.1 + 0.1,
            // which is 0.30000000000000004) is where the simulation already is; one
            // further back is an error.
            const double slack = 1e-12 * std::max(1.0, std::abs(s.time()));
            if (!(t >= s.time() - slack)) {
              std::ostringstream message;
              message.precision(17);
              message << "advance_to: t = " << t << " s is before the simulation's time, " << s.time() << " s";
              throw py::value_error(message.str());
            }
            SignalWatch watch;
            bool done;
            {
              py::gil_scoped_release release;
              done = s.advanceTo(t, std::ref(watch));
            }
            if (watch.interrupted) throw py::error_already_set();
            return done;
          },
          py::arg("t"))
      .def_property_readonly("particles", [](const silt::Simulation& s) { return frameToDict(s.frame()); })
      .def_property_readonly(
          "stats",
          [](const silt::Simulation& s) { return py::module_::import("json").attr("loads")(s.stats().dump()); },
          "The state now as a dict, with the keys of a line of stats.jsonl: time, steps, particles and mass per "
          "material, water (free, stored, total, drained, ...), the solvers' iterations")
      .def("write_frame", &silt::Simulation::writeFrame, py::arg("dir"), py::call_guard<py::gil_scoped_release>())
      .def("write_checkpoint", &silt::Simulation::writeCheckpoint, py::arg("path"),
           py::call_guard<py::gil_scoped_release>())
      .def(
          "run",
          [](silt::Simulation& s, const std::string& dir, bool preview) {
            SignalWatch watch;
            silt::RunOptions options;
            options.preview = preview;
            options.stop = std::ref(watch);
            silt::RunSummary summary;
            {
              py::gil_scoped_release release;
              summary = s.run(dir, options);
            }
            if (watch.interrupted) throw py::error_already_set();
            py::dict d;
            d["finished"] = summary.finished;
            d["last_frame"] = summary.lastFrame;
            d["wall_seconds"] = summary.wallSeconds;
            d["particle_steps"] = summary.particleSteps;
            d["checkpoint"] = summary.checkpointPath;
            d["preview"] = summary.previewPath;
            return d;
          },
          py::arg("dir"), py::arg("preview") = true);

  m.def(
      "read_frame", [](const std::string& path) { return frameToDict(silt::readPlyFrame(path)); }, py::arg("path"));
}
