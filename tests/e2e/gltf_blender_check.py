# Plays a .glb from `speechface export gltf` in Blender and checks Blender's evaluated
# meshes at one frame against the glTF evaluated here by its definition: base + sum of
# morph weight * target delta, then linear-blend skinning with the joints at that key.
#   blender -b --factory-startup --python-exit-code 1 --python gltf_blender_check.py -- FILE.glb FRAME FPS
# Raises (exit code 1) when a mesh differs by more than 1e-6 m or nothing moved; prints
# "skipped" when Blender's Python lacks NumPy (its glTF importer needs it).
import json
import struct
import sys

import bpy

try:
    import numpy as np
    np.bool = bool  # Debian 12's Blender 3.4 glTF add-on still uses this alias, gone from NumPy 1.24
except ImportError:  # Blender's glTF importer needs NumPy too (Debian: python3-numpy)
    np = None

glb_path, frame, fps = sys.argv[sys.argv.index("--") + 1:][:3]
frame, fps = int(frame), int(fps)
raw = open(glb_path, "rb").read()
json_length = struct.unpack("<I", raw[12:16])[0]
gltf = json.loads(raw[20:20 + json_length])
binary = raw[20 + json_length + 8:]
COMPONENTS = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT4": 16}
DTYPES = {5126: np.float32, 5121: np.uint8, 5123: np.uint16, 5125: np.uint32}


def accessor(index):
    """An accessor's values as float64 rows: zeros, the dense data, then the sparse values."""
    a = gltf["accessors"][index]
    n = COMPONENTS[a["type"]]
    out = np.zeros((a["count"], n))
    if "bufferView" in a:
        offset = gltf["bufferViews"][a["bufferView"]].get("byteOffset", 0) + a.get("byteOffset", 0)
        out[:] = np.frombuffer(binary, DTYPES[a["componentType"]], a["count"] * n, offset).reshape(-1, n)
    if "sparse" in a:
        s = a["sparse"]
        indices = np.frombuffer(binary, DTYPES[s["indices"]["componentType"]], s["count"],
                                gltf["bufferViews"][s["indices"]["bufferView"]].get("byteOffset", 0)
                                + s["indices"].get("byteOffset", 0))
        out[indices] = np.frombuffer(binary, DTYPES[a["componentType"]], s["count"] * n,
                                     gltf["bufferViews"][s["values"]["bufferView"]].get("byteOffset", 0)
                                     + s["values"].get("byteOffset", 0)).reshape(-1, n)
    return out


def key(node, path):
    """The animation's output for (node, path) at key `frame`, or None."""
    animation = gltf["animations"][0]
    for c in animation["channels"]:
        if c["target"]["node"] == node and c["target"]["path"] == path:
            sampler = animation["samplers"][c["sampler"]]
            keys = gltf["accessors"][sampler["input"]]["count"]
            return accessor(sampler["output"]).ravel().reshape(keys, -1)[frame]
    return None


def local_matrix(node_index):
    node = gltf["nodes"][node_index]
    x, y, z, w = key(node_index, "rotation") if key(node_index, "rotation") is not None else node.get("rotation", [0, 0, 0, 1])
    m = np.eye(4)
    m[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                 [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                 [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    m[:3, 3] = node.get("translation", [0, 0, 0])
    return m


def world_matrix(node_index):
    for parent, node in enumerate(gltf["nodes"]):
        if node_index in node.get("children", []):
            return world_matrix(parent) @ local_matrix(node_index)
    return local_matrix(node_index)


def check():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.context.scene.render.fps = fps
    bpy.ops.import_scene.gltf(filepath=glb_path)
    bpy.context.scene.frame_set(frame)
    depsgraph = bpy.context.evaluated_depsgraph_get()

    checked = 0
    for node_index, node in enumerate(gltf["nodes"]):
        if "mesh" not in node:
            continue
        mesh = gltf["meshes"][node["mesh"]]
        skin = gltf["skins"][node["skin"]]
        inverse_bind = accessor(skin["inverseBindMatrices"]).reshape(-1, 4, 4).transpose(0, 2, 1)  # column-major
        joints = [world_matrix(j) @ inverse_bind[k] for k, j in enumerate(skin["joints"])]
        weights = key(node_index, "weights")
        expected, rest = [], []
        for p in mesh["primitives"]:
            position = accessor(p["attributes"]["POSITION"])
            rest.append(position)
            for t, target in enumerate(p.get("targets", [])):
                position = position + weights[t] * accessor(target["POSITION"])
            joint, weight = accessor(p["attributes"]["JOINTS_0"]).astype(int), accessor(p["attributes"]["WEIGHTS_0"])
            homogeneous = np.c_[position, np.ones(len(position))]
            skinned = np.zeros_like(position)
            for k in range(4):
                for j, matrix in enumerate(joints):
                    rows = (joint[:, k] == j) & (weight[:, k] != 0)
                    skinned[rows] += weight[rows, k:k + 1] * (homogeneous[rows] @ matrix.T)[:, :3]
            expected.append(skinned)
        expected, rest = np.vstack(expected), np.vstack(rest)
        obj = next(o for o in bpy.data.objects if o.type == 'MESH' and o.data.name == mesh["name"])
        evaluated = obj.evaluated_get(depsgraph).to_mesh()
        got = np.array([(obj.matrix_world @ v.co)[:] for v in evaluated.vertices])
        got = np.c_[got[:, 0], got[:, 2], -got[:, 1]]  # Blender's Z up back to glTF's Y up
        if got.shape != expected.shape:
            raise RuntimeError("%s: Blender has %d vertices, the glTF %d" % (mesh["name"], len(got), len(expected)))
        error = np.linalg.norm(got - expected, axis=1).max()
        motion = np.linalg.norm(expected - rest, axis=1).max()
        print("blender-check: %s frame %d: %d vertices, max |Blender - glTF| %.3g m, largest motion %.3g m"
              % (mesh["name"], frame, len(got), error, motion))
        if error > 1e-6 or motion < 1e-4:
            raise RuntimeError("%s: Blender does not play the export as glTF defines it" % mesh["name"])
        checked += 1
    if checked == 0:
        raise RuntimeError("no skinned mesh in " + glb_path)


if np is None:
    print("blender-check: skipped, Blender's Python has no NumPy")
else:
    check()
