"""silt: water and sand in one SPH simulation, from Python.

    import silt
    scene = silt.load_scene("scenes/first_run.json", overrides={"simulation.endTime": 0.5})
    sim = silt.Simulation(scene, threads=2)
    sim.advance_to(0.5)          # releases the GIL; Ctrl-C stops it between two steps
    p = sim.particles            # numpy arrays: position (n, 3), velocity, id, material, saturation, ...
    sim.write_frame("out/")      # particles_NNNNNN.ply (and .vtu), as `silt run` writes them
    f = silt.read_frame("out/particles_000015.ply")

A bad scene raises silt.SceneError with the command line's message (file, JSON
path, what was found, what is allowed). docs/tutorial.md has a walk-through.
"""
import json
import os

# OpenMP's idle threads poll for 300,000 rounds before they sleep, which makes
# silt crawl beside another job (docs/performance.md, "A shared machine").
# libgomp reads this when the extension loads it, just below. Set your own
# GOMP_SPINCOUNT or OMP_WAIT_POLICY before `import silt` to override it.
if "GOMP_SPINCOUNT" not in os.environ and "OMP_WAIT_POLICY" not in os.environ:
    os.environ["GOMP_SPINCOUNT"] = "1000"

from . import _silt  # noqa: E402
from ._silt import (CheckpointError, FrameReadError, Scene, SceneError, Simulation, SimulationError, load_scene,
                    read_frame)

__version__ = _silt.__version__
__all__ = ["load_scene", "Simulation", "read_frame", "Scene", "SceneError", "CheckpointError",
           "SimulationError", "FrameReadError", "parse_overrides"]


def parse_overrides(assignments):
    """The overrides dict of load_scene from `silt run --set` assignments, "dotted.path=JSON value".

    parse_overrides(["simulation.endTime=0.5", 'simulation.pressureSolver="dfsph"'])
    == {"simulation.endTime": 0.5, "simulation.pressureSolver": "dfsph"}. Raises ValueError, naming the
    assignment, for one without "=" or whose value is not JSON.
    """
    overrides = {}
    for item in assignments:
        path, sep, value = item.partition("=")
        if not sep:
            raise ValueError(f"--set {item}: expected PATH=VALUE")
        try:
            overrides[path] = json.loads(value)
        except json.JSONDecodeError:
            raise ValueError(f"--set {item}: the value is not JSON (a string needs quotes: '\"dfsph\"')") from None
    return overrides
