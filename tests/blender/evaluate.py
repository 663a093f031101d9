# Imports a glTF file in Blender (headless) and writes the evaluated meshes
# (shape keys + armature, through the depsgraph) at the given frames, in the
# file's own frame (glTF Y-up), for tests/test_gltf_blender.cpp.
#
# usage: blender -b --factory-startup --python evaluate.py -- IN.glb OUT.txt FPS K1,K2,...
# Scene fps is set to FPS before the import, so glTF time k / FPS is frame k.
# OUT.txt: "mesh NAME VERTICES" blocks, each followed by "frame K" (K = -1:
# the rest mesh) and VERTICES lines "x y z"; then "shape_keys N MIN MAX" (the
# smallest slider_min and largest slider_max of all shape keys) and
# "actions A" (how many objects and shape-key sets play an action).
import sys

import numpy

# Debian 12 ships numpy 1.24, which removed numpy.bool that Blender 3.4's glTF
# importer still uses; a test-only workaround for Blender's bug.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

import bpy

argv = sys.argv[sys.argv.index("--") + 1:]
path, out_path, fps, frames = argv[0], argv[1], float(argv[2]), [int(k) for k in argv[3].split(",")]

bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = int(round(fps))
scene.render.fps_base = round(fps) / fps
result = bpy.ops.import_scene.gltf(filepath=path)
if result != {"FINISHED"}:
    raise SystemExit("import failed: %s" % result)

meshes = sorted((o for o in scene.objects if o.type == "MESH"), key=lambda o: o.name)


def to_gltf(points, matrix):
    # World (Blender Z-up) -> glTF Y-up: the importer maps glTF (x, y, z) to (x, -z, y).
    m = numpy.array(matrix, dtype=numpy.float64)
    world = points @ m[:3, :3].T + m[:3, 3]
    return numpy.stack([world[:, 0], world[:, 2], -world[:, 1]], axis=1)


def coords(mesh):
    co = numpy.empty(len(mesh.vertices) * 3, dtype=numpy.float32)
    mesh.vertices.foreach_get("co", co)
    return co.reshape(-1, 3).astype(numpy.float64)


blocks = {o.name: [] for o in meshes}
for o in meshes:
    blocks[o.name].append((-1, to_gltf(coords(o.data), o.matrix_world)))
for k in frames:
    scene.frame_set(k)
    depsgraph = bpy.context.evaluated_depsgraph_get()
    for o in meshes:
        ev = o.evaluated_get(depsgraph)
        mesh = ev.to_mesh()
        blocks[o.name].append((k, to_gltf(coords(mesh), ev.matrix_world)))
        ev.to_mesh_clear()

lo, hi, keys, actions = 0.0, 1.0, 0, 0
for o in scene.objects:
    if o.animation_data and o.animation_data.action:
        actions += 1
    if o.type == "MESH" and o.data.shape_keys:
        sk = o.data.shape_keys
        if sk.animation_data and sk.animation_data.action:
            actions += 1
        for kb in sk.key_blocks[1:]:
            keys += 1
            lo = min(lo, kb.slider_min)
            hi = max(hi, kb.slider_max)

with open(out_path, "w") as out:
    for name, frames_of in blocks.items():
        out.write("mesh %s %d\n" % (name, len(frames_of[0][1])))
        for k, p in frames_of:
            out.write("frame %d\n" % k)
            numpy.savetxt(out, p, fmt="%.9g")
    out.write("shape_keys %d %.9g %.9g\n" % (keys, lo, hi))
    out.write("actions %d\n" % actions)
