# Imports a body motion with Blender's own importers (io_anim_bvh for .bvh,
# io_scene_gltf2 for .glb/.gltf) and prints the world position of every bone
# head at the given frames as one JSON line "JSON{...}" (Blender's Z-up frame,
# metres; the BVH is read with global_scale 0.01 for its centimetres).
#   blender -b --factory-startup -noaudio --python body_joint_positions.py -- FILE 0,10,20
import builtins
import json
import sys

import bpy
import numpy

# Workarounds for Debian's Blender 3.4 with Python 3.11 / numpy >= 1.24: the BVH importer
# opens files with mode 'rU' (removed from Python), the glTF importer uses numpy.bool.
_open = builtins.open
builtins.open = lambda f, mode='r', *a, **k: _open(f, mode.replace('U', ''), *a, **k)
if not hasattr(numpy, 'bool'):
    numpy.bool = bool

argv = sys.argv[sys.argv.index('--') + 1:]
path, frames = argv[0], [int(f) for f in argv[1].split(',')]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.context.scene.render.fps = 30
if path.endswith('.bvh'):
    bpy.ops.import_anim.bvh(filepath=path, global_scale=0.01, rotate_mode='NATIVE', axis_forward='-Z',
                            axis_up='Y', update_scene_fps=False, update_scene_duration=True)
    offset = 1  # the BVH importer puts frame 0 on Blender frame 1
else:
    bpy.ops.import_scene.gltf(filepath=path)
    offset = 0  # glTF key time 0 is Blender frame 0 at 30 fps
arm = [o for o in bpy.context.scene.objects if o.type == 'ARMATURE'][0]
out = {}
for f in frames:
    bpy.context.scene.frame_set(f + offset)
    out[f] = {b.name: list(arm.matrix_world @ b.head) for b in arm.pose.bones}
print('JSON' + json.dumps(out))
