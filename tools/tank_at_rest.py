#!/usr/bin/env python3
"""The tank at rest: does still water stay still?

Runs scenes/tank_at_rest.json (water 20 cm deep in a 10 cm box, dx = 5 mm,
settled for 1.5 s before t = 0) through the silt module and checks every
frame from t = 1 s to the end against the pressure-solver gate of
docs/validation.md:
  - the RMS speed of all particles is under 2 mm/s;
  - the interior pressure gradient, a least-squares line of p against
    height over the particles two kernel supports (4 dx) from the walls,
    the floor and the surface, is within 3 % of rho_0 g.
Prints one line per frame and exits 0 when every frame holds, 1 otherwise,
and 2 (with the scene's error) for an override the scene refuses.

    PYTHONPATH=build/python python3 tools/tank_at_rest.py                  # WCSPH
    PYTHONPATH=build/python python3 tools/tank_at_rest.py --set 'simulation.pressureSolver="dfsph"' \\
        --set simulation.xsph=0.1
"""
import argparse
import json
import pathlib
import sys

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[1]
SCENE = REPO / "scenes" / "tank_at_rest.json"


def rms_speed(velocity):
    """Root-mean-square speed of the particles, m/s."""
    return float(np.sqrt(np.mean(np.sum(np.asarray(velocity, dtype=float) ** 2, axis=1))))


def interior_gradient_over_rho_g(position, pressure, box_min, box_max, margin, rho0, g):
    """-dp/dy / (rho_0 g) of the particles margin inside the box's side walls and floor and margin under
    the surface (the 99.5th-percentile height, so a few splashed particles do not set it)."""
    x = np.asarray(position, dtype=float)
    p = np.asarray(pressure, dtype=float)
    top = np.quantile(x[:, 1], 0.995)
    inside = ((x[:, 0] > box_min[0] + margin) & (x[:, 0] < box_max[0] - margin) &
              (x[:, 2] > box_min[2] + margin) & (x[:, 2] < box_max[2] - margin) &
              (x[:, 1] > box_min[1] + margin) & (x[:, 1] < top - margin))
    if inside.sum() < 10:
        raise ValueError(f"only {inside.sum()} particles lie {margin} m inside the tank: too few for a gradient")
    slope = np.polyfit(x[inside, 1], p[inside], 1)[0]
    return float(-slope / (rho0 * g))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--set", action="append", default=[], metavar="PATH=VALUE",
                        help="override a scene value, as silt run --set does (the value is JSON)")
    parser.add_argument("--from-time", type=float, default=1.0, help="first frame time checked, s (default 1)")
    parser.add_argument("--threads", type=int, default=0, help="worker threads (default: all cores)")
    parser.add_argument("--max-speed", type=float, default=0.002, help="RMS speed gate, m/s (default 0.002)")
    parser.add_argument("--gradient-tolerance", type=float, default=0.03, help="gradient gate (default 0.03)")
    args = parser.parse_args(argv)

    import silt  # after the arguments, so that --help works without the module

    try:
        overrides = silt.parse_overrides(args.set)
    except ValueError as error:
        parser.error(str(error))
    try:
        loaded = silt.load_scene(SCENE, overrides=overrides)
    except silt.SceneError as error:  # the file, the JSON path, what was found and what is allowed
        print(error, file=sys.stderr)
        return 2
    scene = json.loads(loaded.to_json())
    box = scene["boundaries"][0]["box"]
    material = next(iter(scene["materials"].values()))
    spacing = scene["simulation"]["particleSpacing"]
    margin = 4 * spacing  # two kernel supports (the support radius is 2 dx, docs/model.md)
    g = float(np.linalg.norm(scene["simulation"]["gravity"]))

    sim = silt.Simulation(loaded, threads=args.threads)
    worst_speed, worst_gradient, frames = 0.0, 0.0, 0
    print(f"{'t (s)':>6} {'RMS speed (mm/s)':>17} {'gradient / rho g':>17}")
    for frame in range(sim.frame_count):
        t = frame / sim.fps
        if t > sim.end_time + 1e-9:
            break
        sim.advance_to(t)
        if t < args.from_time - 1e-9:
            continue
        p = sim.particles
        speed = rms_speed(p["velocity"])
        gradient = interior_gradient_over_rho_g(p["position"], p["pressure"], box["min"], box["max"], margin,
                                                material["density"], g)
        worst_speed, worst_gradient = max(worst_speed, speed), max(worst_gradient, abs(gradient - 1))
        frames += 1
        print(f"{t:6.2f} {1000 * speed:17.2f} {gradient:17.3f}", flush=True)
    if frames == 0:
        print(f"no frame at or after t = {args.from_time} s (end time {sim.end_time} s)", file=sys.stderr)
        return 2
    holds = worst_speed < args.max_speed and worst_gradient < args.gradient_tolerance
    print(f"{frames} frames from t = {args.from_time} s: RMS speed at most {1000 * worst_speed:.2f} mm/s "
          f"(gate {1000 * args.max_speed:.1f}), gradient within {100 * worst_gradient:.1f} % "
          f"(gate {100 * args.gradient_tolerance:.0f} %): {'holds' if holds else 'FAILS'}")
    return 0 if holds else 1


if __name__ == "__main__":
    sys.exit(main())
