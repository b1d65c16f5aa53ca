"""silt run importer for Blender 3.4+ (pure Python).

Imports a `silt run` output folder as one animated scene:
- water: the surface meshes of each frame (surface_water_NNNNNN.ply, from `silt surface`),
  or its particles as points when there are none;
- sand: its particles as points, with a material whose colour follows `saturation`, dry to wet;
- the scene's boundaries (boxes, spheres, meshes) and its camera (or one framed on the particles).

Install: Edit > Preferences > Add-ons > Install..., pick this file, tick "Import: silt run".
Then File > Import > silt run (run.json). From a script or `blender -b --python`:

    import sys; sys.path.insert(0, "tools/blender")
    import silt_blender
    silt_blender.import_run("output/first_run")

silt is y-up and Blender z-up: everything is built in silt's coordinates under one empty,
"silt_run", turned +90 degrees about x.
"""
import json
import math
import os
import re
import struct

bl_info = {
    "name": "Import: silt run",
    "author": "silt",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "File > Import > silt run (run.json)",
    "description": "Imports a silt run folder (particles, surfaces, boundaries, camera) as an animated scene",
    "category": "Import-Export",
}

DRY_SAND = (0.86, 0.74, 0.53, 1.0)  # the colours of silt's own preview (surface/grains.cpp)
WET_SAND = (0.36, 0.25, 0.15, 1.0)
WATER = (0.10, 0.36, 0.80, 1.0)

_PLY_TYPES = {"char": "b", "int8": "b", "uchar": "B", "uint8": "B", "short": "h", "int16": "h", "ushort": "H",
              "uint16": "H", "int": "i", "int32": "i", "uint": "I", "uint32": "I", "float": "f", "float32": "f",
              "double": "d", "float64": "d"}


def read_ply(path):
    """A binary little-endian PLY as {"vertex": {name: list}, "faces": [[i, j, k], ...]}.

    Reads what silt writes: frames (one vertex element of scalars) and surface meshes
    (vertices plus a face element with one vertex_indices list).
    """
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply\n") or end < 0:
        raise ValueError(f"{path}: not a PLY file")
    elements = []
    for line in data[:end].decode("ascii", "replace").splitlines():
        words = line.split()
        if not words:
            continue
        if words[0] == "format" and words[1] != "binary_little_endian":
            raise ValueError(f"{path}: format {words[1]}; silt writes binary_little_endian")
        if words[0] == "element":
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property":
            elements[-1][2].append(tuple(words[1:]))
    offset = end + len(b"end_header\n")
    out = {"vertex": {}, "faces": []}
    for name, count, properties in elements:
        if all(p[0] != "list" for p in properties):
            fmt = "<" + "".join(_PLY_TYPES[p[0]] for p in properties)
            size = struct.calcsize(fmt)
            rows = list(struct.iter_unpack(fmt, data[offset:offset + size * count]))
            offset += size * count
            if name == "vertex":
                for k, p in enumerate(properties):
                    out["vertex"][p[-1]] = [r[k] for r in rows]
        else:  # face: one list property (count type, index type)
            _, count_type, index_type, _ = properties[0]
            count_fmt, index_fmt = "<" + _PLY_TYPES[count_type], _PLY_TYPES[index_type]
            for _ in range(count):
                (n,) = struct.unpack_from(count_fmt, data, offset)
                offset += struct.calcsize(count_fmt)
                fmt = "<" + index_fmt * n
                out["faces"].append(list(struct.unpack_from(fmt, data, offset)))
                offset += struct.calcsize(fmt)
    return out


def numbered_files(run_dir, stem):
    """{frame: path} of run_dir/stem_NNNNNN.ply."""
    pattern = re.compile(re.escape(stem) + r"_([0-9]{6})\.ply$")
    found = {}
    for name in os.listdir(run_dir):
        m = pattern.match(name)
        if m:
            found[int(m.group(1))] = os.path.join(run_dir, name)
    return dict(sorted(found.items()))


def _material(name, colour, saturation_ramp=False):
    import bpy

    mat = bpy.data.materials.get(name) or bpy.data.materials.new(name)
    mat.use_nodes = True
    nodes, links = mat.node_tree.nodes, mat.node_tree.links
    bsdf = nodes.get("Principled BSDF")
    bsdf.inputs["Base Color"].default_value = colour
    bsdf.inputs["Roughness"].default_value = 0.35 if not saturation_ramp else 0.9
    if saturation_ramp:
        attribute = nodes.new("ShaderNodeAttribute")
        attribute.attribute_type = "GEOMETRY"
        attribute.attribute_name = "saturation"
        ramp = nodes.new("ShaderNodeValToRGB")
        ramp.color_ramp.elements[0].color = DRY_SAND
        ramp.color_ramp.elements[1].color = WET_SAND
        links.new(attribute.outputs["Fac"], ramp.inputs["Fac"])
        links.new(ramp.outputs["Color"], bsdf.inputs["Base Color"])
    mat.diffuse_color = colour
    return mat


def _wall_material():
    import bpy

    mat = bpy.data.materials.get("silt_wall") or bpy.data.materials.new("silt_wall")
    mat.use_nodes = True
    mat.node_tree.nodes.get("Principled BSDF").inputs["Base Color"].default_value = (0.55, 0.56, 0.58, 1.0)
    mat.diffuse_color = (0.55, 0.56, 0.58, 1.0)
    return mat


def _points_modifier(obj, radius, material):
    """Geometry nodes: the mesh's vertices as a point cloud of spheres, with the material."""
    import bpy

    group = bpy.data.node_groups.new(f"{obj.name}_points", "GeometryNodeTree")
    group.inputs.new("NodeSocketGeometry", "Geometry")
    group.outputs.new("NodeSocketGeometry", "Geometry")
    nodes, links = group.nodes, group.links
    inp, out = nodes.new("NodeGroupInput"), nodes.new("NodeGroupOutput")
    to_points = nodes.new("GeometryNodeMeshToPoints")
    to_points.inputs["Radius"].default_value = radius
    set_material = nodes.new("GeometryNodeSetMaterial")
    set_material.inputs["Material"].default_value = material
    links.new(inp.outputs["Geometry"], to_points.inputs["Mesh"])
    links.new(to_points.outputs["Points"], set_material.inputs["Geometry"])
    links.new(set_material.outputs["Geometry"], out.inputs["Geometry"])
    modifier = obj.modifiers.new("silt points", "NODES")
    modifier.node_group = group


def _show_only_at(obj, frame):
    """Keyframed visibility: the object is seen at Blender frame `frame` alone."""
    for f, hidden in ((frame - 1, True), (frame, False), (frame + 1, True)):
        obj.hide_render = obj.hide_viewport = hidden
        obj.keyframe_insert("hide_render", frame=f)
        obj.keyframe_insert("hide_viewport", frame=f)
    for curve in obj.animation_data.action.fcurves:
        for key in curve.keyframe_points:
            key.interpolation = "CONSTANT"


def _mesh_object(name, vertices, faces, parent, collection):
    import bpy

    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata(vertices, [], faces)
    mesh.update()
    obj = bpy.data.objects.new(name, mesh)
    obj.parent = parent
    collection.objects.link(obj)
    return obj


def _box_faces(lo, hi, faces):
    """The given faces ("-x", ..., "+z") of a box, normals pointing in (towards the fluid)."""
    v = [(x, y, z) for z in (lo[2], hi[2]) for y in (lo[1], hi[1]) for x in (lo[0], hi[0])]
    quads = {"-x": [0, 2, 6, 4], "+x": [1, 5, 7, 3], "-y": [0, 4, 5, 1], "+y": [2, 3, 7, 6],
             "-z": [0, 1, 3, 2], "+z": [4, 6, 7, 5]}
    return v, [q for face, q in quads.items() if face in faces]


def _frame_bounds(points):
    lo = [min(p[a] for p in points) for a in range(3)]
    hi = [max(p[a] for p in points) for a in range(3)]
    return lo, hi


def _camera(scene_json, bounds, parent, collection, aspect):
    """The scene's camera, or one that frames the particles as silt's preview does."""
    import bpy
    from mathutils import Vector

    fov = 40.0
    spec = scene_json.get("camera")
    if spec:
        position, look_at, fov = Vector(spec["position"]), Vector(spec["lookAt"]), spec.get("fov", 40.0)
    else:
        # As silt's preview frames (render/camera.cpp): from the front, right and above, as close as
        # the eight corners of the framed box allow with a 6 % margin.
        lo, hi = Vector(bounds[0]), Vector(bounds[1])
        look_at = (lo + hi) / 2
        towards_camera = Vector((0.45, 0.55, 1.0)).normalized()
        right = (-towards_camera).cross(Vector((0, 1, 0))).normalized()
        up = right.cross(-towards_camera)
        tan_v = 0.94 * math.tan(math.radians(fov) / 2)
        tan_h = tan_v * aspect
        distance = 1e-6
        for k in range(8):
            corner = Vector((hi[0] if k & 1 else lo[0], hi[1] if k & 2 else lo[1], hi[2] if k & 4 else lo[2]))
            r = corner - look_at
            along = r.dot(towards_camera)
            distance = max(distance, abs(r.dot(right)) / tan_h + along, abs(r.dot(up)) / tan_v + along)
        position = look_at + towards_camera * distance
    data = bpy.data.cameras.new("silt_camera")
    data.sensor_fit = "VERTICAL"
    data.angle_y = math.radians(fov)
    data.clip_end = 1000
    cam = bpy.data.objects.new("silt_camera", data)
    collection.objects.link(cam)
    # Placed in Blender's frame, (x, y, z) of silt -> (x, -z, y), looking down its -Z with its Y
    # towards Blender's +z (silt's +y).
    to_blender = parent.matrix_world.to_3x3()
    position, look_at = to_blender @ position, to_blender @ look_at
    cam.location = position
    cam.rotation_mode = "QUATERNION"
    cam.rotation_quaternion = (look_at - position).normalized().to_track_quat("-Z", "Y")
    return cam


def import_run(run_dir, frames=None, grain_radius=None):
    """Builds the scene of a silt run folder; returns {"frames": (first, last), "objects": {...}}.

    frames: the run's frame numbers to import (default: all). Blender frame k + 1 shows silt frame k.
    grain_radius: the radius of a drawn particle (default: half the particle spacing).
    """
    import bpy

    with open(os.path.join(run_dir, "run.json")) as f:
        run = json.load(f)
    scene_json = run["scene"]
    dx = scene_json["simulation"]["particleSpacing"]
    radius = grain_radius or 0.5 * dx
    materials = list(scene_json["materials"].items())
    sand_materials = {k for k, (_, m) in enumerate(materials) if m["type"] == "sand"}
    particle_files = numbered_files(run_dir, "particles")
    if not particle_files:
        raise ValueError(f"{run_dir}: no particles_NNNNNN.ply frames (run with output.formats [\"ply\"])")
    if frames is not None:
        particle_files = {k: p for k, p in particle_files.items() if k in set(frames)}
    water_surfaces = numbered_files(run_dir, "surface_water")

    collection = bpy.data.collections.new("silt " + os.path.basename(os.path.normpath(run_dir)))
    bpy.context.scene.collection.children.link(collection)
    root = bpy.data.objects.new("silt_run", None)
    root.rotation_euler = (math.pi / 2, 0, 0)  # silt's y-up to Blender's z-up
    collection.objects.link(root)
    bpy.context.view_layer.update()  # root.matrix_world, for the camera

    water_mat, sand_mat = _material("silt_water", WATER), _material("silt_sand", DRY_SAND, saturation_ramp=True)
    counts = {"water": 0, "water_surface": 0, "sand": 0, "boundary": 0}
    everything = []
    for k, path in particle_files.items():
        ply = read_ply(path)
        vx = ply["vertex"]
        positions = list(zip(vx["x"], vx["y"], vx["z"]))
        everything += [positions[0], positions[-1]] if positions else []
        material = vx.get("material", [0] * len(positions))
        saturation = vx.get("saturation", [0.0] * len(positions))
        sand = [i for i, m in enumerate(material) if m in sand_materials]
        water = [i for i, m in enumerate(material) if m not in sand_materials]
        if positions:
            lo, hi = _frame_bounds(positions)
            everything += [lo, hi]
        if sand:
            obj = _mesh_object(f"silt_sand_{k:06d}", [positions[i] for i in sand], [], root, collection)
            attribute = obj.data.attributes.new("saturation", "FLOAT", "POINT")
            attribute.data.foreach_set("value", [saturation[i] for i in sand])
            _points_modifier(obj, radius, sand_mat)
            _show_only_at(obj, k + 1)
            counts["sand"] += 1
        if k in water_surfaces:
            surface = read_ply(water_surfaces[k])
            sv = surface["vertex"]
            obj = _mesh_object(f"silt_water_surface_{k:06d}", list(zip(sv["x"], sv["y"], sv["z"])),
                               surface["faces"], root, collection)
            obj.data.materials.append(water_mat)
            _show_only_at(obj, k + 1)
            counts["water_surface"] += 1
        elif water:
            obj = _mesh_object(f"silt_water_{k:06d}", [positions[i] for i in water], [], root, collection)
            _points_modifier(obj, radius, water_mat)
            _show_only_at(obj, k + 1)
            counts["water"] += 1

    wall = _wall_material()
    for b, spec in enumerate(scene_json.get("boundaries", [])):
        if "box" in spec:
            # A container: its floor is rendered; its walls are drawn in the viewport as wires, and
            # left out of renders so that they do not hide what they hold.
            closed = {"-x", "+x", "-y", "+y", "-z", "+z"} - set(spec.get("open", []))
            lo, hi = spec["box"]["min"], spec["box"]["max"]
            walls = _mesh_object(f"silt_boundary_{b}_walls", *_box_faces(lo, hi, closed - {"-y"}), root, collection)
            walls.display_type = "WIRE"
            walls.hide_render = True
            if "-y" not in closed:
                continue
            obj = _mesh_object(f"silt_boundary_{b}", *_box_faces(lo, hi, {"-y"}), root, collection)
        elif "sphere" in spec:
            bpy.ops.mesh.primitive_uv_sphere_add(radius=spec["sphere"]["radius"], location=spec["sphere"]["center"])
            obj = bpy.context.active_object
            obj.name = f"silt_boundary_{b}"
            for c in obj.users_collection:
                c.objects.unlink(obj)
            collection.objects.link(obj)
            obj.parent = root
        elif "mesh" in spec:
            before = set(bpy.data.objects)
            path = spec["mesh"]
            if path.lower().endswith(".obj"):
                bpy.ops.wm.obj_import(filepath=path, forward_axis="Y", up_axis="Z")
            else:
                bpy.ops.import_mesh.ply(filepath=path)
            new = [o for o in bpy.data.objects if o not in before]
            if not new:
                continue
            obj = new[0]
            for c in obj.users_collection:
                c.objects.unlink(obj)
            collection.objects.link(obj)
            obj.name = f"silt_boundary_{b}"
            obj.parent = root
            obj.scale = spec.get("scale", [1, 1, 1])
            obj.rotation_mode = "XYZ"
            obj.rotation_euler = [math.radians(a) for a in spec.get("rotate", [0, 0, 0])]
            obj.location = spec.get("translate", [0, 0, 0])
        else:
            continue  # a plane: unbounded, left to the user's own ground
        obj.data.materials.append(wall)
        counts["boundary"] += 1

    scene = bpy.context.scene
    aspect = scene.render.resolution_x / scene.render.resolution_y
    bounds = _frame_bounds(everything) if everything else (scene_json["domain"]["min"], scene_json["domain"]["max"])
    camera = _camera(scene_json, bounds, root, collection, aspect)
    scene.camera = camera
    if scene.world is None:  # an empty file: a light grey sky, as silt's preview has
        scene.world = bpy.data.worlds.new("silt_sky")
        scene.world.use_nodes = True
        scene.world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.62, 0.68, 0.76, 1.0)
    sun = bpy.data.objects.new("silt_sun", bpy.data.lights.new("silt_sun", "SUN"))
    sun.data.energy = 4.0
    sun.rotation_euler = (math.radians(35), math.radians(10), math.radians(30))
    collection.objects.link(sun)
    first, last = min(particle_files), max(particle_files)
    scene.frame_start, scene.frame_end = first + 1, last + 1
    fps = scene_json["output"]["fps"]
    scene.render.fps, scene.render.fps_base = int(round(fps)), round(fps) / fps
    scene.frame_set(first + 1)
    return {"frames": (first + 1, last + 1), "objects": counts, "collection": collection.name}


# --- the add-on: File > Import > silt run (run.json) ---
try:
    import bpy
    from bpy_extras.io_utils import ImportHelper

    class SILT_OT_import_run(bpy.types.Operator, ImportHelper):
        """Import a silt run folder (pick its run.json)"""
        bl_idname = "import_scene.silt_run"
        bl_label = "Import silt run"
        filename_ext = ".json"
        filter_glob: bpy.props.StringProperty(default="run.json", options={"HIDDEN"})

        def execute(self, context):
            result = import_run(os.path.dirname(self.filepath))
            self.report({"INFO"}, f"silt: frames {result['frames']}, objects {result['objects']}")
            return {"FINISHED"}

    def _menu(self, context):
        self.layout.operator(SILT_OT_import_run.bl_idname, text="silt run (run.json)")

    def register():
        bpy.utils.register_class(SILT_OT_import_run)
        bpy.types.TOPBAR_MT_file_import.append(_menu)

    def unregister():
        bpy.types.TOPBAR_MT_file_import.remove(_menu)
        bpy.utils.unregister_class(SILT_OT_import_run)
except ImportError:  # outside Blender: read_ply and numbered_files still work
    pass
