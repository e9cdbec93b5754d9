"""The scenes of scripts/bench_mitsuba.py: a glTF 2.0 file (.gltf or binary .glb) read with json,
struct and numpy, and the same scene built for Mitsuba 3 with `mi.load_dict`.

Only what configs/scenes use: triangle lists without vertex normals, diffuse base colours,
emissive factors (with KHR_materials_emissive_strength), one perspective camera. mcrt-render
reads such a material as a Lambertian BSDF of the base colour that reflects on both sides and
emits on the side of the face normal; the scene below gives Mitsuba exactly that.
"""

import base64
import json
import math
import struct

import mitsuba as mi
import numpy as np

COMPONENTS = {5121: np.uint8, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
WIDTHS = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}
GLB_MAGIC, GLB_JSON, GLB_BIN = 0x46546C67, 0x4E4F534A, 0x004E4942


# ---------------------------------------------------------------- glTF (only what these scenes use)
def read_glb(path):
    """Returns (gltf JSON, BIN chunk or None) of a binary glTF: a 12-byte header, then chunks of
    (length, type, data), the JSON chunk first (glTF 2.0 spec, section 4.4)."""
    data = path.read_bytes()
    magic, version, length = struct.unpack_from("<III", data, 0)
    if magic != GLB_MAGIC or version != 2 or length > len(data):
        raise SystemExit(f"bench_mitsuba: {path} is not a binary glTF 2.0 file")
    gltf, binary, offset = None, None, 12
    while offset + 8 <= length:
        chunk_length, chunk_type = struct.unpack_from("<II", data, offset)
        chunk = data[offset + 8 : offset + 8 + chunk_length]
        if chunk_type == GLB_JSON:
            gltf = json.loads(chunk)
        elif chunk_type == GLB_BIN and binary is None:
            binary = chunk
        offset += 8 + chunk_length
    if gltf is None:
        raise SystemExit(f"bench_mitsuba: {path} has no JSON chunk")
    return gltf, binary


def load_buffers(gltf, directory, binary):
    buffers = []
    for buffer in gltf["buffers"]:
        uri = buffer.get("uri")
        if uri is None:  # a .glb's first buffer is its BIN chunk
            buffers.append(binary)
        elif uri.startswith("data:"):  # embedded: data:application/octet-stream;base64,...
            buffers.append(base64.b64decode(uri.split(",", 1)[1]))
        else:  # sidecar .bin next to the .gltf
            buffers.append((directory / uri).read_bytes())
    return buffers


def read_accessor(gltf, buffers, index):
    accessor = gltf["accessors"][index]
    view = gltf["bufferViews"][accessor["bufferView"]]
    dtype = np.dtype(COMPONENTS[accessor["componentType"]])
    width = WIDTHS[accessor["type"]]
    stride = view.get("byteStride", dtype.itemsize * width)
    start = view.get("byteOffset", 0) + accessor.get("byteOffset", 0)
    raw = np.frombuffer(
        buffers[view["buffer"]],
        np.uint8,
        stride * (accessor["count"] - 1) + dtype.itemsize * width,
        start,
    )
    # Rows of `stride` bytes, each starting with `width` components: handles interleaved views.
    rows = np.lib.stride_tricks.as_strided(
        raw, (accessor["count"], dtype.itemsize * width), (stride, 1)
    )
    return np.ascontiguousarray(rows).view(dtype).reshape(accessor["count"], width)


def node_matrix(node):
    if "matrix" in node:
        return np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T  # glTF is column-major
    x, y, z, w = node.get("rotation", [0.0, 0.0, 0.0, 1.0])
    rotation = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )
    m = np.eye(4)
    m[:3, :3] = rotation * np.array(node.get("scale", [1.0, 1.0, 1.0]))  # R * S (scales columns)
    m[:3, 3] = node.get("translation", [0.0, 0.0, 0.0])
    return m


def walk_nodes(gltf):
    """Yields (node, world matrix) for every node of the default scene, parents before children."""
    stack = [(i, np.eye(4)) for i in gltf["scenes"][gltf.get("scene", 0)]["nodes"]]
    while stack:
        index, parent = stack.pop()
        node = gltf["nodes"][index]
        world = parent @ node_matrix(node)
        yield node, world
        stack.extend((child, world) for child in node.get("children", []))


def read_primitive(gltf, buffers, primitive, world):
    """One triangle list in world space with its material's RGB reflectance and emitted radiance."""
    positions = read_accessor(gltf, buffers, primitive["attributes"]["POSITION"]).astype(np.float64)
    positions = positions @ world[:3, :3].T + world[:3, 3]
    if "indices" in primitive:
        faces = read_accessor(gltf, buffers, primitive["indices"]).reshape(-1, 3).astype(np.uint32)
    else:
        faces = np.arange(len(positions), dtype=np.uint32).reshape(-1, 3)
    if np.linalg.det(world[:3, :3]) < 0:  # a mirroring transform flips the winding
        faces = faces[:, ::-1].copy()
    material = gltf["materials"][primitive["material"]] if "material" in primitive else {}
    base = material.get("pbrMetallicRoughness", {}).get("baseColorFactor", [1.0, 1.0, 1.0, 1.0])
    strength = (
        material.get("extensions", {})
        .get("KHR_materials_emissive_strength", {})
        .get("emissiveStrength", 1.0)
    )
    emission = [c * strength for c in material.get("emissiveFactor", [0.0, 0.0, 0.0])]
    return {
        "positions": positions,
        "faces": faces,
        "reflectance": base[:3],
        "emission": emission,
        "double_sided": material.get("doubleSided", False),
    }


def read_scene(path):
    """Returns (primitives, camera): primitives as dicts of world-space positions, triangle
    indices, RGB reflectance and RGB emitted radiance; camera as (world matrix, yfov, znear)."""
    if path.suffix.lower() == ".glb":
        gltf, binary = read_glb(path)
    else:
        gltf, binary = json.loads(path.read_text()), None
    buffers = load_buffers(gltf, path.parent, binary)
    primitives, camera = [], None
    for node, world in walk_nodes(gltf):
        if "camera" in node and camera is None:  # job default: camera 0 in node order
            perspective = gltf["cameras"][node["camera"]]["perspective"]
            camera = (world, perspective["yfov"], perspective.get("znear", 1e-2))
        for primitive in gltf["meshes"][node["mesh"]]["primitives"] if "mesh" in node else []:
            if primitive.get("mode", 4) != 4:
                raise SystemExit(f"bench_mitsuba: only triangle lists are supported ({path})")
            primitives.append(
                {
                    "name": f"{node.get('name', 'node')}_{len(primitives)}",
                    **read_primitive(gltf, buffers, primitive, world),
                }
            )
    if camera is None:
        raise SystemExit(f"bench_mitsuba: {path} has no camera node")
    return primitives, camera


# ---------------------------------------------------------------- Mitsuba scene
def make_mesh(primitive):
    # Our renderer reflects on whichever side is seen; Mitsuba's `diffuse` is one-sided (black
    # from the back), hence `twosided`.
    props = mi.Properties()
    props["bsdf"] = mi.load_dict(
        {
            "type": "twosided",
            "material": {
                "type": "diffuse",
                "reflectance": {"type": "rgb", "value": primitive["reflectance"]},
            },
        }
    )
    if any(c > 0.0 for c in primitive["emission"]):
        if primitive["double_sided"]:
            raise SystemExit(
                "bench_mitsuba: double-sided emitters are not supported (Mitsuba's are one-sided)"
            )
        # Both renderers emit on the side of the face normal cross(p1 - p0, p2 - p0), i.e. the face
        # whose counter-clockwise winding faces the viewer; a mesh without vertex normals uses
        # exactly that normal in Mitsuba, so no flip_normals is needed.
        props["emitter"] = mi.load_dict(
            {"type": "area", "radiance": {"type": "rgb", "value": primitive["emission"]}}
        )
    mesh = mi.Mesh(
        primitive["name"],
        len(primitive["positions"]),
        len(primitive["faces"]),
        props=props,
        has_vertex_normals=False,
    )
    params = mi.traverse(mesh)
    # The buffers' own array types: dynamic CPU arrays in scalar variants, JIT arrays in llvm ones.
    for key, values in (
        ("vertex_positions", primitive["positions"].astype(np.float32)),
        ("faces", primitive["faces"]),
    ):
        params[key] = type(params[key])(values.ravel())
    params.update()
    return mesh


def make_scene(primitives, camera, *, resolution, max_depth, sampler, spp):
    """The scene with Mitsuba's path tracer (NEE + MIS) at `max_depth` without roulette, a box
    filter and the given sampler type; the meshes are built anew (they belong to one variant)."""
    world, yfov, znear = camera
    origin = world[:3, 3]
    forward = world[:3, :3] @ np.array([0.0, 0.0, -1.0])  # glTF cameras look down -Z, +Y up
    up = world[:3, :3] @ np.array([0.0, 1.0, 0.0])
    scene = {
        "type": "scene",
        # Roulette applies once depth >= rr_depth, and depth never exceeds max_depth.
        "integrator": {"type": "path", "max_depth": max_depth, "rr_depth": max_depth + 1},
        "sensor": {
            "type": "perspective",
            "fov_axis": "y",
            "fov": math.degrees(yfov),
            "near_clip": znear,
            # look_at gives the same image orientation as the glTF camera (camera +X = image right).
            "to_world": mi.ScalarTransform4f().look_at(
                origin=origin.tolist(), target=(origin + forward).tolist(), up=up.tolist()
            ),
            "film": {
                "type": "hdrfilm",
                "width": resolution,
                "height": resolution,
                "pixel_format": "rgb",
                "rfilter": {"type": "box"},
            },
            "sampler": {"type": sampler, "sample_count": spp},
        },
        # No environment emitter: rays that leave the box see black, like our background [0, 0, 0].
    }
    for primitive in primitives:
        scene[primitive["name"]] = make_mesh(primitive)
    return mi.load_dict(scene)
