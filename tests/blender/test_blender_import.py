"""Run inside Blender: blender -b --factory-startup --python-exit-code 1 --python THIS -- RUN_DIR OUT.png MESH_RUN_DIR

Imports a silt run with tools/blender/silt_blender.py, checks the frame range and the objects,
renders the last frame small with Cycles on the CPU, and checks that the picture shows sand
and water: enough pixels of each colour, by their hue. RUN_DIR's last frame has a water surface
mesh (`silt surface`), its other frames none. Then imports MESH_RUN_DIR, whose boundaries are a
mesh and a sphere, and checks where they are.
"""
import os
import sys

import bpy

run_dir, picture, mesh_run_dir = sys.argv[sys.argv.index("--") + 1:][:3]
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools", "blender"))
import silt_blender  # noqa: E402

bpy.ops.wm.read_factory_settings(use_empty=True)  # no default cube around the scene
frames = sorted(silt_blender.numbered_files(run_dir, "particles"))
result = silt_blender.import_run(run_dir)
print("silt import:", result)
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


scene = bpy.context.scene
check(result["frames"] == (frames[0] + 1, frames[-1] + 1), f"frame range {result['frames']} for silt frames {frames}")
check((scene.frame_start, scene.frame_end) == result["frames"], "the scene's frame range")
check(result["objects"]["sand"] == len(frames), f"one sand object per frame ({result['objects']['sand']})")
check(result["objects"]["water"] + result["objects"]["water_surface"] == len(frames), "one water object per frame")
check(result["objects"]["water_surface"] == 1, "the last frame's water as its surface mesh")
check(result["objects"]["boundary"] >= 1, "the boundaries")
check(scene.camera is not None, "a camera")

# Exactly the last frame's objects are visible at its Blender frame.
scene.frame_set(scene.frame_end)
last = frames[-1]
visible = sorted(o.name for o in bpy.data.objects if o.name.startswith(("silt_sand_", "silt_water")) and not o.hide_render)
check(visible == sorted([f"silt_sand_{last:06d}", f"silt_water_surface_{last:06d}"]), f"visible at the last frame: {visible}")
surface = bpy.data.objects[f"silt_water_surface_{last:06d}"]
check(len(surface.data.polygons) > 100, f"the surface mesh has its triangles ({len(surface.data.polygons)})")

scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = 8
scene.cycles.use_denoising = False
scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 200, 150, 100
scene.render.filepath = picture
scene.render.image_settings.file_format = "PNG"
bpy.ops.render.render(write_still=True)

image = bpy.data.images.load(picture)
px = list(image.pixels)
sand = water = 0
n = len(px) // 4
for i in range(n):
    r, g, b = px[4 * i], px[4 * i + 1], px[4 * i + 2]
    if r > b + 0.06 and g > b + 0.02 and r > 0.04:  # brown to tan: red over green over blue
        sand += 1
    elif b > r + 0.08 and b > g + 0.02:  # blue
        water += 1
print(f"pixels: {n}, sand-coloured {sand}, water-coloured {water}")
# Each of the two fills at least 1 % of a picture framed on them.
check(sand > 0.01 * n, f"sand is seen ({sand} pixels)")
check(water > 0.01 * n, f"water is seen ({water} pixels)")

# Mesh and sphere boundaries, where the scene puts them (silt's (x, y, z) is Blender's (x, -z, y)).
bpy.ops.wm.read_factory_settings(use_empty=True)
meshes = silt_blender.import_run(mesh_run_dir)
check(meshes["objects"]["boundary"] == 2, f"a mesh and a sphere boundary ({meshes['objects']['boundary']})")
bpy.context.view_layer.update()
for name, centre, half in (("silt_boundary_0", (0.0, 0.0, 0.0), 0.1), ("silt_boundary_1", (0.05, 0.0, -0.1), 0.03)):
    corners = [bpy.data.objects[name].matrix_world @ v.co for v in bpy.data.objects[name].data.vertices]
    lo = [min(c[a] for c in corners) for a in range(3)]
    hi = [max(c[a] for c in corners) for a in range(3)]
    ok = all(abs((lo[a] + hi[a]) / 2 - centre[a]) < 1e-3 and abs((hi[a] - lo[a]) / 2 - half) < 1e-3 for a in range(3))
    check(ok, f"{name} spans {lo} to {hi}: centre {centre}, half-size {half}")
if failures:
    sys.exit(1)
