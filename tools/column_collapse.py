#!/usr/bin/env python3
"""A planar column collapse, measured as Lube et al. (2005) measure it.

Runs scenes/sand_column.json (a dry column L0 = 5 cm long against the
channel's back wall, in a slice whose side faces slip) through the silt
module with the overrides given, and prints, at every frame from
--from-time on:
  - the runout (L - L0)/L0 to the deposit front, two ways:
      binned: bins dx wide along the flow, walked out from the back wall
        until one holds less than half a monolayer (the ctest measure,
        Validation.DrySandColumnRunoutFollowsLube2005; it moves in steps
        of dx/L0, 0.1 at dx = 5 mm);
      edge: the furthest grain of that continuous deposit (the bins before
        the first thin one) plus half a spacing, the deposit's edge, which
        moves continuously where the binned front moves a whole bin;
      mean edge: the furthest grain of the continuous deposit in each row of
        grains across the slice, averaged over the rows, plus half a spacing;
  - the top, the highest grain over the first height H0;
  - the fastest grain's speed (m/s).
The last line gives the last frame's figures. --json FILE writes them.

    PYTHONPATH=build/python python3 tools/column_collapse.py
    PYTHONPATH=build/python python3 tools/column_collapse.py --set simulation.maxTimeStep=0.00005
    PYTHONPATH=build/python python3 tools/column_collapse.py --set 'bodies.0.box.max=[0.05,0.2,0.03]' \\
        --set 'boundaries.0.box.max=[0.4,0.26,0.03]' --set 'domain.max=[0.42,0.28,0.05]'
"""
import argparse
import json
import pathlib
import sys

import numpy as np

REPO = pathlib.Path(__file__).resolve().parents[1]
SCENE = REPO / "scenes" / "sand_column.json"


def deposit_fronts(position, spacing, half_layer, z0):
    """The binned front, the edge and the mean edge (m from the back wall) of the deposit of grains at position."""
    position = position[position[:, 0] >= 0]
    x = position[:, 0]
    count = np.bincount((x / spacing).astype(int))
    thin = np.nonzero(count < half_layer)[0]
    k = int(thin[0]) if thin.size else count.size  # the first bin under half a monolayer
    binned = k * spacing
    inside = x < binned
    if not inside.any():
        return binned, 0.0, 0.0
    edge = float(x[inside].max()) + 0.5 * spacing
    # The furthest grain of the continuous deposit in each row of grains across the slice, averaged over the rows.
    row = np.floor((position[inside, 2] - z0) / spacing).astype(int)
    furthest = [x[inside][row == r].max() for r in np.unique(row)]
    return binned, edge, float(np.mean(furthest)) + 0.5 * spacing


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--set", action="append", default=[], metavar="PATH=VALUE",
                        help="override a scene value, as silt run --set does (the value is JSON)")
    parser.add_argument("--from-time", type=float, default=0.0, help="first frame time printed, s (default 0)")
    parser.add_argument("--threads", type=int, default=0, help="worker threads (default: all cores)")
    parser.add_argument("--json", metavar="FILE", help="write the last frame's figures to FILE")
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
    spacing = scene["simulation"]["particleSpacing"]
    body = scene["bodies"][0]["box"]
    length0 = body["max"][0] - body["min"][0]
    height0 = body["max"][1] - body["min"][1]
    width = body["max"][2] - body["min"][2]
    half_layer = 0.5 * width / spacing  # a monolayer bin holds width/dx grains

    sim = silt.Simulation(loaded, threads=args.threads)
    print(f"{'t (s)':>6} {'runout binned':>14} {'edge':>7} {'mean edge':>10} {'top / H0':>9} {'fastest (m/s)':>14}")
    result = None
    for frame in range(sim.frame_count):
        t = frame / sim.fps
        if t > sim.end_time + 1e-9:
            break
        sim.advance_to(t)
        if t < args.from_time - 1e-9:
            continue
        p = sim.particles
        x, v = p["position"], p["velocity"]
        binned, edge, mean_edge = deposit_fronts(x, spacing, half_layer, body["min"][2])
        fastest = float(np.sqrt((v * v).sum(axis=1)).max())
        result = {"time": t, "runoutBinned": (binned - length0) / length0,
                  "runoutEdge": (edge - length0) / length0,
                  "runoutMeanEdge": (mean_edge - length0) / length0,
                  "top": float(x[:, 1].max()) / height0, "fastest": fastest, "steps": sim.steps}
        print(f"{t:6.2f} {result['runoutBinned']:14.3f} {result['runoutEdge']:7.3f} {result['runoutMeanEdge']:10.3f} {result['top']:9.3f} "
              f"{fastest:14.4f}", flush=True)
    if result is None:
        print(f"no frame at or after t = {args.from_time} s (end time {sim.end_time} s)", file=sys.stderr)
        return 2
    print(f"at t = {result['time']:.2f} s ({result['steps']} steps): runout {result['runoutBinned']:.3f} binned, "
          f"{result['runoutEdge']:.3f} to the edge, {result['runoutMeanEdge']:.3f} to the mean edge; top {result['top']:.3f} H0")
    if args.json:
        pathlib.Path(args.json).write_text(json.dumps(result) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
