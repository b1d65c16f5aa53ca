#!/usr/bin/env bash
# ctest's Blender.ImportAndRender: a short sand-and-water run, imported and rendered in real Blender.
# Usage: tests/blender/run.sh SILT_BINARY WORK_DIR. Exits 77 (ctest: skipped) when Blender cannot run here.
set -euo pipefail
silt=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
if ! command -v blender > /dev/null || ! blender -b --factory-startup --python-expr "import bpy" > /dev/null 2>&1; then
  echo "Blender is not installed or cannot start headless here (scripts/setup.sh installs it): skipped"
  exit 77
fi
rm -rf "$work"
"$silt" run "$here/../../scenes/first_run.json" -o "$work/run" -q --no-preview --threads 2 \
  --set simulation.particleSpacing=0.0075 --set simulation.endTime=0.4 --set output.fps=10
# The last frame's water as a surface mesh; the others stay points.
"$silt" surface "$work/run" --frames last -q
# A run whose boundaries are a mesh and a sphere.
"$silt" run "$here/../data/mesh_container.json" -o "$work/mesh_run" -q --no-preview --threads 2 --end 0.1
blender -b --factory-startup --python-exit-code 1 --python "$here/test_blender_import.py" -- "$work/run" "$work/render.png" "$work/mesh_run"
