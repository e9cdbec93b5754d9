#!/usr/bin/env python3
"""Writes the glTF 2.0 scenes of configs/scenes/, byte for byte the same on every run.

    python3 scripts/generate_scenes.py            # all committed scenes
    python3 scripts/generate_scenes.py --heavy    # also heavy-1m.glb (gitignored)
    python3 scripts/generate_scenes.py --check    # exit 1 if a committed file differs

Standard library only. Every scene is one self-contained file: .gltf files carry their buffer as a
base64 data URI, the heavy scene is binary glTF (.glb). Geometry is baked into world space (nodes
carry no transforms) so that float precision of the vertices is what the scaled scenes test.
Materials follow the mapping in docs/scenes.md (Lambertian = metallic 0, mirror = metallic 1 with
roughness 0, glass = KHR_materials_transmission + KHR_materials_ior); emitters emit from their
front face, the counter-clockwise side, which every builder here orients explicitly.
"""

import argparse
import array
import base64
import json
import math
import struct
import sys
import zlib
from pathlib import Path

SCENES_DIR = Path(__file__).resolve().parent.parent / "configs" / "scenes"
HEAVY_SCENE = "heavy-1m.glb"

# ---------------------------------------------------------------------------------------------
# Vector helpers (tuples of floats)


def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(a, s):
    return (a[0] * s, a[1] * s, a[2] * s)


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normalize(a):
    return scale(a, 1.0 / math.sqrt(dot(a, a)))


def centroid(points):
    return scale((sum(p[0] for p in points), sum(p[1] for p in points),
                  sum(p[2] for p in points)), 1.0 / len(points))


# ---------------------------------------------------------------------------------------------
# Meshes: positions plus counter-clockwise (front-facing) index triples


class Mesh:
    def __init__(self, name, material):
        self.name = name
        self.material = material
        self.positions = []
        self.triangles = []

    def add_convex_polygon(self, corners, facing):
        """Fan-triangulates a planar convex polygon, wound so its front normal has a positive
        component along `facing` (glTF's front face is the counter-clockwise one)."""
        normal = cross(sub(corners[1], corners[0]), sub(corners[2], corners[0]))
        if dot(normal, facing) < 0:
            corners = corners[::-1]
        base = len(self.positions)
        self.positions.extend(corners)
        for i in range(1, len(corners) - 1):
            self.triangles.append((base, base + i, base + i + 1))

    def add_rectangle_y(self, x0, x1, z0, z1, y, facing):
        """An axis-aligned rectangle in the plane y = const."""
        self.add_convex_polygon([(x0, y, z0), (x1, y, z0), (x1, y, z1), (x0, y, z1)], facing)

    def add_mesh_part(self, positions, triangles):
        base = len(self.positions)
        self.positions.extend(positions)
        self.triangles.extend((a + base, b + base, c + base) for a, b, c in triangles)


def icosphere(center, radius, subdivisions, outward=True):
    """Loop-style midpoint subdivision of an icosahedron projected onto the sphere: near-uniform
    flat facets (20 * 4^subdivisions triangles), wound to face outward or inward."""
    phi = (1.0 + math.sqrt(5.0)) / 2.0
    vertices = [normalize(v) for v in [
        (-1, phi, 0), (1, phi, 0), (-1, -phi, 0), (1, -phi, 0),
        (0, -1, phi), (0, 1, phi), (0, -1, -phi), (0, 1, -phi),
        (phi, 0, -1), (phi, 0, 1), (-phi, 0, -1), (-phi, 0, 1)]]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    midpoint_of = {}  # edge -> its midpoint's vertex, shared by the edge's two faces

    def midpoint(a, b):
        key = (a, b) if a < b else (b, a)
        if key not in midpoint_of:
            midpoint_of[key] = len(vertices)
            vertices.append(normalize(scale(add(vertices[a], vertices[b]), 0.5)))
        return midpoint_of[key]

    for _ in range(subdivisions):
        midpoint_of.clear()  # this level's edges only
        refined = []
        for a, b, c in faces:
            ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
            refined += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = refined
    if not outward:
        faces = [(a, c, b) for a, b, c in faces]
    return [add(center, scale(v, radius)) for v in vertices], faces


def box_faces(lo, hi):
    """The six faces of an axis-aligned box as (corners, outward normal)."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    return [
        ([(x0, y0, z0), (x0, y1, z0), (x0, y1, z1), (x0, y0, z1)], (-1, 0, 0)),
        ([(x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1)], (1, 0, 0)),
        ([(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)], (0, -1, 0)),
        ([(x0, y1, z0), (x1, y1, z0), (x1, y1, z1), (x0, y1, z1)], (0, 1, 0)),
        ([(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0)], (0, 0, -1)),
        ([(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)], (0, 0, 1)),
    ]


# ---------------------------------------------------------------------------------------------
# Materials in glTF terms (glTF defaults metallicFactor and roughnessFactor to 1: always set)


def lambertian(name, albedo, emission=None):
    material = {"name": name, "pbrMetallicRoughness": {
        "baseColorFactor": [*albedo, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0}}
    if emission is not None:
        # emissiveFactor is limited to [0, 1]; KHR_materials_emissive_strength scales it.
        strength = max(emission)
        material["emissiveFactor"] = [c / strength for c in emission]
        if strength != 1.0:
            material["extensions"] = {
                "KHR_materials_emissive_strength": {"emissiveStrength": strength}}
    return material


def mirror(name, tint=(1.0, 1.0, 1.0)):
    return {"name": name, "pbrMetallicRoughness": {
        "baseColorFactor": [*tint, 1.0], "metallicFactor": 1.0, "roughnessFactor": 0.0}}


def glass(name, ior=1.5):
    return {"name": name,
            "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0],
                                     "metallicFactor": 0.0, "roughnessFactor": 0.0},
            "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1.0},
                           "KHR_materials_ior": {"ior": ior}}}


# ---------------------------------------------------------------------------------------------
# Cameras


def look_at_rotation(eye, target, up=(0.0, 1.0, 0.0)):
    """Unit quaternion [x, y, z, w] turning glTF's camera frame (looking down -Z, up +Y) to look
    from `eye` at `target`."""
    z_axis = normalize(sub(eye, target))
    x_axis = normalize(cross(up, z_axis))
    y_axis = cross(z_axis, x_axis)
    m = [[x_axis[r], y_axis[r], z_axis[r]] for r in range(3)]  # columns are the camera axes
    # Shepperd's method: pick the largest of w, x, y, z to divide by (numerically stable).
    trace = m[0][0] + m[1][1] + m[2][2]
    if trace > 0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = [(m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, s / 4]
    elif m[0][0] > m[1][1] and m[0][0] > m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[0][0] - m[1][1] - m[2][2])
        q = [s / 4, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s, (m[2][1] - m[1][2]) / s]
    elif m[1][1] > m[2][2]:
        s = 2.0 * math.sqrt(1.0 + m[1][1] - m[0][0] - m[2][2])
        q = [(m[0][1] + m[1][0]) / s, s / 4, (m[1][2] + m[2][1]) / s, (m[0][2] - m[2][0]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m[2][2] - m[0][0] - m[1][1])
        q = [(m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, s / 4, (m[1][0] - m[0][1]) / s]
    return [c + 0.0 for c in q]  # +0.0 turns -0.0 into 0.0 for stable output


class Camera:
    def __init__(self, name, eye, target, yfov, znear):
        self.name, self.eye, self.target, self.yfov, self.znear = name, eye, target, yfov, znear


# ---------------------------------------------------------------------------------------------
# The glTF writer


def packed_floats(values):
    data = array.array("f", values)
    if sys.byteorder != "little":
        data.byteswap()
    return data.tobytes()


def packed_uints(values):
    data = array.array("I", values)
    assert data.itemsize == 4
    if sys.byteorder != "little":
        data.byteswap()
    return data.tobytes()


class Scene:
    """Meshes, materials and cameras; `place` maps every position and camera eye (a uniform
    scale then an offset) so that variants of one scene bake their transform into the data."""

    def __init__(self, extras=None, place_scale=1.0, place_offset=(0.0, 0.0, 0.0)):
        self.meshes, self.materials, self.cameras = [], [], []
        self.extras = extras
        self.place_scale, self.place_offset = place_scale, place_offset
        self.images = []  # (mime type, bytes): only the broken-geometry test scene has one
        self.normals = {}  # mesh index -> per-vertex NORMAL list: only for loader tests

    def material(self, material):
        self.materials.append(material)
        return len(self.materials) - 1

    def mesh(self, name, material):
        self.meshes.append(Mesh(name, material))
        return self.meshes[-1]

    def place(self, p):
        return add(scale(p, self.place_scale), self.place_offset)

    def to_gltf(self, binary):
        buffer = bytearray()
        views, accessors = [], []

        def add_view(data, target=None):
            while len(buffer) % 4:
                buffer.append(0)
            view = {"buffer": 0, "byteOffset": len(buffer), "byteLength": len(data)}
            if target is not None:
                view["target"] = target
            buffer.extend(data)
            views.append(view)
            return len(views) - 1

        def add_vec3_accessor(points):
            flat = [c for p in points for c in p]
            data = packed_floats(flat)
            rounded = array.array("f", flat)  # min/max must be the stored float32 values
            accessor = {"bufferView": add_view(data, 34962), "componentType": 5126,
                        "count": len(points), "type": "VEC3"}
            columns = [[v for v in rounded[axis::3] if math.isfinite(v)] for axis in range(3)]
            if all(columns):
                accessor["min"] = [min(column) for column in columns]
                accessor["max"] = [max(column) for column in columns]
            accessors.append(accessor)
            return len(accessors) - 1

        nodes, meshes = [], []
        for index, mesh in enumerate(self.meshes):
            attributes = {"POSITION": add_vec3_accessor([self.place(p) for p in mesh.positions])}
            if index in self.normals:
                attributes["NORMAL"] = add_vec3_accessor(self.normals[index])
            indices = [i for triangle in mesh.triangles for i in triangle]
            accessors.append({"bufferView": add_view(packed_uints(indices), 34963),
                              "componentType": 5125, "count": len(indices), "type": "SCALAR"})
            meshes.append({"name": mesh.name, "primitives": [
                {"attributes": attributes, "indices": len(accessors) - 1, "mode": 4,
                 "material": mesh.material}]})
            nodes.append({"name": mesh.name, "mesh": index})
        cameras = []
        for camera in self.cameras:
            cameras.append({"name": camera.name, "type": "perspective", "perspective": {
                "yfov": camera.yfov, "aspectRatio": 1.0,
                "znear": camera.znear * self.place_scale}})
            nodes.append({"name": camera.name, "camera": len(cameras) - 1,
                          "translation": list(self.place(camera.eye)),
                          "rotation": look_at_rotation(camera.eye, camera.target)})

        gltf = {"asset": {"version": "2.0", "generator": "mcrt scripts/generate_scenes.py"},
                "scene": 0, "scenes": [{"nodes": list(range(len(nodes)))}], "nodes": nodes,
                "meshes": meshes, "materials": self.materials}
        if cameras:
            gltf["cameras"] = cameras
        if self.images:
            gltf["images"] = [{"mimeType": mime, "bufferView": add_view(data)}
                              for mime, data in self.images]
            gltf["textures"] = [{"source": i} for i in range(len(self.images))]
        gltf["accessors"] = accessors
        gltf["bufferViews"] = views
        used = sorted({name for m in self.materials for name in m.get("extensions", {})})
        if used:
            gltf["extensionsUsed"] = used
        if self.extras is not None:
            gltf["extras"] = self.extras
        if binary:
            gltf["buffers"] = [{"byteLength": len(buffer)}]
            return glb_container(json.dumps(gltf, separators=(",", ":")).encode(), bytes(buffer))
        encoded = base64.b64encode(bytes(buffer)).decode("ascii")
        gltf["buffers"] = [
            {"byteLength": len(buffer), "uri": "data:application/octet-stream;base64," + encoded}
        ]
        return (json.dumps(gltf, indent=1) + "\n").encode()


def glb_container(json_bytes, binary_bytes):
    """Binary glTF: 12-byte header, a JSON chunk padded with spaces, a BIN chunk padded with
    zeros (glTF 2.0 specification, section 4.4)."""
    json_bytes += b" " * (-len(json_bytes) % 4)
    binary_bytes += b"\0" * (-len(binary_bytes) % 4)
    length = 12 + 8 + len(json_bytes) + 8 + len(binary_bytes)
    return (struct.pack("<4sII", b"glTF", 2, length)
            + struct.pack("<I4s", len(json_bytes), b"JSON") + json_bytes
            + struct.pack("<I4s", len(binary_bytes), b"BIN\0") + binary_bytes)


# ---------------------------------------------------------------------------------------------
# The Cornell box, from the Cornell University Program of Computer Graphics' "Cornell Box Data"
# page (millimetres; x from the green wall at 0 to the red wall at ~556, y up, z from the open
# front at 0 to the back wall at 559.2).

CORNELL_WHITE = (0.73, 0.73, 0.73)
CORNELL_RED = (0.63, 0.065, 0.05)
CORNELL_GREEN = (0.14, 0.45, 0.091)
CORNELL_LIGHT_RADIANCE = (17.0, 12.0, 4.0)
CORNELL_CEILING_Y = 548.8
CORNELL_LIGHT = (213.0, 343.0, 227.0, 332.0)  # x0, x1, z0, z1 of the light (and ceiling hole)
CORNELL_INSIDE = (278.0, 274.4, 279.6)  # a point inside the box: the walls face it
CORNELL_CAMERA_EYE = (278.0, 273.0, -800.0)
# Focal length 35 mm on a 25 mm x 25 mm film: yfov = 2 atan(12.5 / 35).
CORNELL_YFOV = 2.0 * math.atan(12.5 / 35.0)

CORNELL_FLOOR = [(552.8, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 559.2), (549.6, 0.0, 559.2)]
CORNELL_BACK_WALL = [(549.6, 0.0, 559.2), (0.0, 0.0, 559.2), (0.0, 548.8, 559.2),
                     (556.0, 548.8, 559.2)]
CORNELL_RIGHT_WALL = [(0.0, 0.0, 559.2), (0.0, 0.0, 0.0), (0.0, 548.8, 0.0), (0.0, 548.8, 559.2)]
CORNELL_LEFT_WALL = [(552.8, 0.0, 0.0), (549.6, 0.0, 559.2), (556.0, 548.8, 559.2),
                     (556.0, 548.8, 0.0)]
CORNELL_CEILING = (0.0, 556.0, 0.0, 559.2)  # x0, x1, z0, z1 at y = 548.8
CORNELL_SHORT_BLOCK = [
    [(130.0, 165.0, 65.0), (82.0, 165.0, 225.0), (240.0, 165.0, 272.0), (290.0, 165.0, 114.0)],
    [(290.0, 0.0, 114.0), (290.0, 165.0, 114.0), (240.0, 165.0, 272.0), (240.0, 0.0, 272.0)],
    [(130.0, 0.0, 65.0), (130.0, 165.0, 65.0), (290.0, 165.0, 114.0), (290.0, 0.0, 114.0)],
    [(82.0, 0.0, 225.0), (82.0, 165.0, 225.0), (130.0, 165.0, 65.0), (130.0, 0.0, 65.0)],
    [(240.0, 0.0, 272.0), (240.0, 165.0, 272.0), (82.0, 165.0, 225.0), (82.0, 0.0, 225.0)],
]
CORNELL_TALL_BLOCK = [
    [(423.0, 330.0, 247.0), (265.0, 330.0, 296.0), (314.0, 330.0, 456.0), (472.0, 330.0, 406.0)],
    [(423.0, 0.0, 247.0), (423.0, 330.0, 247.0), (472.0, 330.0, 406.0), (472.0, 0.0, 406.0)],
    [(472.0, 0.0, 406.0), (472.0, 330.0, 406.0), (314.0, 330.0, 456.0), (314.0, 0.0, 456.0)],
    [(314.0, 0.0, 456.0), (314.0, 330.0, 456.0), (265.0, 330.0, 296.0), (265.0, 0.0, 296.0)],
    [(265.0, 0.0, 296.0), (265.0, 330.0, 296.0), (423.0, 330.0, 247.0), (423.0, 0.0, 247.0)],
]


def cornell_shell(scene, light_area_scale=1.0, camera_eye=CORNELL_CAMERA_EYE):
    """Floor, walls, the ceiling with a hole exactly where the light is, the light (emitting
    downward), and the camera. The light keeps its power when shrunk: radiance / area scale."""
    white = scene.material(lambertian("white", CORNELL_WHITE))
    red = scene.material(lambertian("red", CORNELL_RED))
    green = scene.material(lambertian("green", CORNELL_GREEN))
    light = scene.material(lambertian(
        "light", CORNELL_WHITE, [c / light_area_scale for c in CORNELL_LIGHT_RADIANCE]))

    for name, corners, material in [("floor", CORNELL_FLOOR, white),
                                    ("back_wall", CORNELL_BACK_WALL, white),
                                    ("right_wall_green", CORNELL_RIGHT_WALL, green),
                                    ("left_wall_red", CORNELL_LEFT_WALL, red)]:
        scene.mesh(name, material).add_convex_polygon(
            corners, sub(CORNELL_INSIDE, centroid(corners)))

    lx0, lx1, lz0, lz1 = CORNELL_LIGHT
    half = math.sqrt(light_area_scale) / 2.0
    cx, cz = (lx0 + lx1) / 2.0, (lz0 + lz1) / 2.0
    hx0, hx1 = cx - (lx1 - lx0) * half, cx + (lx1 - lx0) * half
    hz0, hz1 = cz - (lz1 - lz0) * half, cz + (lz1 - lz0) * half
    x0, x1, z0, z1 = CORNELL_CEILING
    down = (0.0, -1.0, 0.0)
    ceiling = scene.mesh("ceiling", white)
    for rx0, rx1, rz0, rz1 in [(x0, x1, z0, hz0), (x0, x1, hz1, z1),
                               (x0, hx0, hz0, hz1), (hx1, x1, hz0, hz1)]:
        ceiling.add_rectangle_y(rx0, rx1, rz0, rz1, CORNELL_CEILING_Y, down)
    scene.mesh("light", light).add_rectangle_y(hx0, hx1, hz0, hz1, CORNELL_CEILING_Y, down)

    target = add(camera_eye, (0.0, 0.0, 1.0))  # looking along +z, up +y
    scene.cameras.append(Camera("camera", camera_eye, target, CORNELL_YFOV, znear=10.0))
    return white


def add_block(scene, name, faces, material):
    block = scene.mesh(name, material)
    middle = centroid([p for face in faces for p in face])
    for corners in faces:
        block.add_convex_polygon(corners, sub(centroid(corners), middle))


# Moved 500 units forward, into the box's open front: the light's far edge is 23.6 degrees above
# the view axis (275.8 up, 632 ahead), the frame's top edge 19.65, so no camera ray, nor a pixel's
# filter footprint (0.6 degrees at 64x64), reaches the light; the floor fills the frame's bottom
# and the back of the ceiling its top.
CORNELL_LIGHT_UNSEEN_EYE = (278.0, 273.0, -300.0)


def cornell_box(place_scale=1.0, place_offset=(0.0, 0.0, 0.0), light_area_scale=1.0,
                camera_eye=CORNELL_CAMERA_EYE):
    scene = Scene(place_scale=place_scale, place_offset=place_offset)
    white = cornell_shell(scene, light_area_scale, camera_eye)
    add_block(scene, "short_block", CORNELL_SHORT_BLOCK, white)
    add_block(scene, "tall_block", CORNELL_TALL_BLOCK, white)
    return scene


def cornell_spheres():
    scene = Scene()
    cornell_shell(scene)
    radius = 100.0
    # Subdivision 5: 20480 flat facets per sphere (the renderer shades with geometric normals).
    for name, material, center in [("mirror_sphere", mirror("mirror"), (380.0, radius, 380.0)),
                                   ("glass_sphere", glass("glass"), (170.0, radius, 170.0))]:
        scene.mesh(name, scene.material(material)).add_mesh_part(
            *icosphere(center, radius, subdivisions=5))
    return scene


# ---------------------------------------------------------------------------------------------
# Furnace and closed-enclosure scenes: analytic answers (see docs/scenes.md)


def furnace_sphere(albedo, material=None):
    """A convex sphere under the job's constant background L. Lambertian of albedo a, it reflects
    a L everywhere (a convex surface never sees itself); a mirror tinted c reflects c L; smooth
    glass loses nothing, so every path leaves it carrying exactly L."""
    scene = Scene(extras={"albedo": albedo})
    if material is None:
        material = lambertian(f"albedo_{albedo}", (albedo,) * 3)
    sphere = icosphere((0.0, 0.0, 0.0), 1.0, 5)
    scene.mesh("sphere", scene.material(material)).add_mesh_part(*sphere)
    distance = 4.0
    # The sphere subtends 2 asin(1/d); twice that as the field of view fills about half the frame.
    yfov = 4.0 * math.asin(1.0 / distance)
    scene.cameras.append(Camera("camera", (0.0, 0.0, distance), (0.0, 0.0, 0.0), yfov, 0.1))
    return scene


def furnace_cube(albedo=0.8):
    scene = Scene(extras={"albedo": albedo})
    cube = scene.mesh("cube", scene.material(lambertian(f"albedo_{albedo}", (albedo,) * 3)))
    for corners, outward in box_faces((-1.0, -1.0, -1.0), (1.0, 1.0, 1.0)):
        cube.add_convex_polygon(corners, outward)
    eye = (2.5, 2.0, 3.5)
    yfov = 4.0 * math.asin(1.0 / math.sqrt(dot(eye, eye)))
    scene.cameras.append(Camera("camera", eye, (0.0, 0.0, 0.0), yfov, 0.1))
    return scene


def closed_enclosure(name, albedo, emitted, add_surface):
    """Every inward face emits Le and reflects with albedo a, so the radiance everywhere inside
    is the geometric series Le (1 + a + a^2 + ...) = Le / (1 - a) (chapter, Eq. 15.3's setting)."""
    scene = Scene(extras={"albedo": albedo, "emitted_radiance": emitted,
                          "expected_radiance": emitted / (1.0 - albedo)})
    material = scene.material(lambertian(name, (albedo,) * 3, (emitted,) * 3))
    add_surface(scene.mesh(name, material))
    scene.cameras.append(Camera("camera", (0.0, 0.0, 0.0), (0.0, 0.0, -1.0),
                                math.radians(90.0), 0.01))
    return scene


def closed_sphere():
    return closed_enclosure("inward_sphere", 0.5, 1.0, lambda mesh: mesh.add_mesh_part(
        *icosphere((0.0, 0.0, 0.0), 1.0, subdivisions=3, outward=False)))


def closed_box():
    def inward_cube(mesh):
        for corners, outward in box_faces((-1.0, -1.0, -1.0), (1.0, 1.0, 1.0)):
            mesh.add_convex_polygon(corners, scale(outward, -1.0))
    return closed_enclosure("inward_box", 0.99, 0.01, inward_cube)


# ---------------------------------------------------------------------------------------------
# The disk light over a floor: irradiance known in closed form


def polygon_irradiance(point, normal, corners, radiance):
    """Irradiance at `point` from a uniformly emitting planar polygon: Lambert's formula
    E = Le/2 * sum_i Theta_i (n . Gamma_i), Theta_i the angle each edge subtends and Gamma_i
    the unit normal of the plane through the point and that edge (Arvo 1995, Eq. 1)."""
    directions = [normalize(sub(c, point)) for c in corners]
    total = 0.0
    for i, u in enumerate(directions):
        v = directions[(i + 1) % len(directions)]
        angle = math.acos(max(-1.0, min(1.0, dot(u, v))))
        total += angle * dot(normal, normalize(cross(u, v)))
    return radiance * abs(total) / 2.0


def disk_light():
    radius, height, radiance, albedo, sides = 0.1, 1.0, 10.0, 0.5, 256
    # Circumradius giving the polygon the disk's area pi r^2: area = n/2 R^2 sin(2 pi / n).
    circumradius = radius * math.sqrt(2.0 * math.pi / (sides * math.sin(2.0 * math.pi / sides)))
    corners = [(circumradius * math.cos(2.0 * math.pi * k / sides), height,
                circumradius * math.sin(2.0 * math.pi * k / sides)) for k in range(sides)]
    disk_formula = radiance * math.pi * radius**2 / (radius**2 + height**2)
    polygon_exact = polygon_irradiance((0.0, 0.0, 0.0), (0.0, 1.0, 0.0), corners, radiance)
    assert abs(polygon_exact / disk_formula - 1.0) < 1e-4, (polygon_exact, disk_formula)
    eye, target, yfov = (0.0, 0.5, 1.5), (0.0, 0.0, 0.0), math.radians(20.0)
    scene = Scene(extras={
        "disk_radius": radius, "disk_height": height, "disk_radiance": radiance,
        "floor_albedo": albedo, "polygon_sides": sides, "polygon_circumradius": circumradius,
        "irradiance_disk_formula": disk_formula, "irradiance_polygon_exact": polygon_exact,
        "expected_radiance_at_origin": albedo * polygon_exact / math.pi,
        "camera": {"index": 0, "eye": list(eye), "target": list(target), "yfov_radians": yfov,
                   "centre_pixel_sees": [0.0, 0.0, 0.0]}})
    floor = scene.mesh("floor", scene.material(lambertian("floor", (albedo,) * 3)))
    floor.add_rectangle_y(-10.0, 10.0, -10.0, 10.0, 0.0, (0.0, 1.0, 0.0))
    # Black, so light the floor sends back up is not reflected a second time: E stays exact.
    disk = scene.mesh("disk_light", scene.material(
        lambertian("disk_light", (0.0, 0.0, 0.0), (radiance,) * 3)))
    disk.positions.append((0.0, height, 0.0))
    disk.positions.extend(corners)
    for k in range(sides):  # a centre fan: no slivers; wound to face down (-y)
        disk.triangles.append((0, 1 + k, 1 + (k + 1) % sides))
    assert cross(sub(corners[0], disk.positions[0]), sub(corners[1], disk.positions[0]))[1] < 0
    scene.cameras.append(Camera("camera", eye, target, yfov, 0.01))
    return scene


def multi_light():
    """A floor under three one-sided lights of unequal power per area at y = 1, facing down: a
    small bright square, a large dim rectangle and an irregular pentagon (its fan triangles differ
    in area). Light picking by power matters here, unlike in scenes with one light of equal-area
    triangles; from any point below y = 1 no light hides another."""
    scene = Scene(extras={"light_height": 1.0, "floor_albedo": 0.5})
    floor = scene.mesh("floor", scene.material(lambertian("floor", (0.5, 0.5, 0.5))))
    floor.add_rectangle_y(-3.0, 3.0, -3.0, 3.0, 0.0, (0.0, 1.0, 0.0))
    down = (0.0, -1.0, 0.0)
    for name, radiance, corners in [
            ("small_bright", (20.0, 16.0, 12.0),
             [(-1.2, 1.0, -0.2), (-0.8, 1.0, -0.2), (-0.8, 1.0, 0.2), (-1.2, 1.0, 0.2)]),
            ("large_dim", (1.0, 2.0, 3.0),
             [(-0.4, 1.0, -0.5), (0.4, 1.0, -0.5), (0.4, 1.0, 0.3), (-0.4, 1.0, 0.3)]),
            ("pentagon", (6.0, 6.0, 6.0),
             [(0.7, 1.0, 0.0), (1.1, 1.0, -0.3), (1.45, 1.0, 0.1), (1.3, 1.0, 0.5),
              (0.8, 1.0, 0.45)])]:
        light = scene.mesh(name, scene.material(lambertian(name, (0.0, 0.0, 0.0), radiance)))
        light.add_convex_polygon(corners, down)
    scene.cameras.append(Camera("camera", (0.0, 0.8, 3.0), (0.0, 0.2, 0.0), math.radians(45.0),
                                0.01))
    return scene


# ---------------------------------------------------------------------------------------------
# Test data for the loader: what a careless exporter writes


def tiny_png():
    """A valid 1x1 grey PNG (the loader must ignore it, not decode it)."""
    def chunk(kind, data):
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))
    header = struct.pack(">IIBBBBB", 1, 1, 8, 0, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header)
            + chunk(b"IDAT", zlib.compress(b"\x00\x80")) + chunk(b"IEND", b""))


def broken_geometry():
    """2 good triangles, 2 degenerate ones (a repeated vertex, three collinear vertices), one with
    a NaN vertex, one with a 1e30 vertex; zero-length NORMALs, a texture on the material, and the
    unsupported extension KHR_materials_clearcoat."""
    nan = float("nan")
    scene = Scene(extras={"good_triangles": 2, "degenerate_triangles": 2,
                          "non_finite_or_huge_triangles": 2})
    material = lambertian("textured_clearcoat", (0.5, 0.5, 0.5))
    material["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
    material["extensions"] = {"KHR_materials_clearcoat": {"clearcoatFactor": 1.0}}
    mesh = scene.mesh("broken", scene.material(material))
    mesh.add_convex_polygon([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, 0.0), (0.0, 1.0, 0.0)],
                            (0.0, 0.0, 1.0))
    mesh.add_mesh_part([(2.0, 0.0, 0.0), (3.0, 0.0, 0.0), (2.0, 0.0, 0.0),
                        (0.0, 2.0, 0.0), (1.0, 3.0, 0.0), (2.0, 4.0, 0.0),
                        (0.0, 0.0, 1.0), (nan, 0.0, 1.0), (0.0, 1.0, 1.0),
                        (0.0, 0.0, 2.0), (1e30, 0.0, 2.0), (0.0, 1.0, 2.0)],
                       [(0, 1, 2), (3, 4, 5), (6, 7, 8), (9, 10, 11)])
    scene.normals[0] = [(0.0, 0.0, 1.0), (0.0, 0.0, 0.0)] * (len(mesh.positions) // 2)
    scene.images.append(("image/png", tiny_png()))
    # A camera so the renderer can be shown to render what survives, finite, under a white sky.
    camera = Camera("camera", (0.5, 0.5, 3.0), (0.5, 0.5, 0.0), math.radians(40.0), 0.1)
    scene.cameras.append(camera)
    return scene


# ---------------------------------------------------------------------------------------------
# Heavy scene: traversal cost


def heavy_scene(rings=512, segments=1000):
    """The Cornell box with a displaced lat-long sphere of 2 * segments * (rings - 1) triangles
    (1,022,000 by default): radius 150 mm modulated by a few deterministic sine waves."""
    scene = cornell_box()
    mesh = scene.mesh("displaced_sphere", scene.material(lambertian("clay", (0.6, 0.55, 0.5))))
    center, radius = (278.0, 175.0, 280.0), 150.0
    positions = [add(center, (0.0, -radius, 0.0))]
    for i in range(1, rings):
        theta = math.pi * i / rings  # from the south pole up
        for j in range(segments):
            phi = 2.0 * math.pi * j / segments
            bump = 1.0 + 0.06 * math.sin(7 * theta) * math.sin(9 * phi) \
                + 0.02 * math.sin(23 * theta + 1.0) * math.sin(31 * phi)
            r = radius * bump
            positions.append((center[0] + r * math.sin(theta) * math.cos(phi),
                              center[1] - r * math.cos(theta),
                              center[2] + r * math.sin(theta) * math.sin(phi)))
    positions.append(add(center, (0.0, radius, 0.0)))
    north = len(positions) - 1

    def ring_vertex(i, j):  # ring i in 1..rings-1
        return 1 + (i - 1) * segments + j % segments

    triangles = []  # outward: counter-clockwise seen from outside
    for j in range(segments):
        triangles.append((0, ring_vertex(1, j), ring_vertex(1, j + 1)))
        triangles.append((north, ring_vertex(rings - 1, j + 1), ring_vertex(rings - 1, j)))
    for i in range(1, rings - 1):
        for j in range(segments):
            a, b = ring_vertex(i, j), ring_vertex(i, j + 1)
            c, d = ring_vertex(i + 1, j + 1), ring_vertex(i + 1, j)
            triangles.append((a, d, c))
            triangles.append((a, c, b))
    p0, p1, p2 = (positions[k] for k in triangles[-1])
    assert dot(cross(sub(p1, p0), sub(p2, p0)), sub(p0, center)) > 0, "sphere must face out"
    mesh.positions, mesh.triangles = positions, triangles
    return scene


# ---------------------------------------------------------------------------------------------


def committed_scenes():
    """File name -> builder, for every committed scene."""
    return {
        "cornell-box.gltf": cornell_box,
        "cornell-spheres.gltf": cornell_spheres,
        "furnace.gltf": lambda: furnace_sphere(0.8),
        "furnace-albedo-0.5.gltf": lambda: furnace_sphere(0.5),
        "furnace-cube.gltf": furnace_cube,
        "furnace-mirror.gltf": lambda: furnace_sphere(0.9, mirror("mirror", (0.9, 0.9, 0.9))),
        "furnace-glass.gltf": lambda: furnace_sphere(1.0, glass("glass")),
        "closed-sphere-albedo-0.5.gltf": closed_sphere,
        "closed-box-albedo-0.99.gltf": closed_box,
        # The scale studies' boxes, 1e-12 to 1e12: float's range for ray tracing (ray_offset.h).
        "cornell-box-scale-1e-12.gltf": lambda: cornell_box(place_scale=1e-12),
        "cornell-box-scale-1e-8.gltf": lambda: cornell_box(place_scale=1e-8),
        "cornell-box-scale-1e-4.gltf": lambda: cornell_box(place_scale=1e-4),
        "cornell-box-scale-1e4.gltf": lambda: cornell_box(place_scale=1e4),
        "cornell-box-scale-1e8.gltf": lambda: cornell_box(place_scale=1e8),
        "cornell-box-scale-1e12.gltf": lambda: cornell_box(place_scale=1e12),
        "cornell-box-offset-1e5.gltf": lambda: cornell_box(place_offset=(1e5, 1e5, 1e5)),
        "cornell-box-tiny-light.gltf": lambda: cornell_box(light_area_scale=1e-6),
        "cornell-box-light-unseen.gltf": lambda: cornell_box(camera_eye=CORNELL_LIGHT_UNSEEN_EYE),
        "disk-light.gltf": disk_light,
        "multi-light.gltf": multi_light,
        "broken-geometry.gltf": broken_geometry,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--heavy", action="store_true", help=f"also write {HEAVY_SCENE}")
    parser.add_argument("--check", action="store_true",
                        help="compare with the files in configs/scenes instead of writing")
    parser.add_argument("--out", type=Path, default=SCENES_DIR, help="output folder")
    args = parser.parse_args()

    builders = committed_scenes()
    if args.heavy:
        builders[HEAVY_SCENE] = heavy_scene
    args.out.mkdir(parents=True, exist_ok=True)
    differing = []
    for name, build in builders.items():
        data = build().to_gltf(binary=name.endswith(".glb"))
        path = args.out / name
        if args.check:
            if not path.exists() or path.read_bytes() != data:
                differing.append(name)
        else:
            path.write_bytes(data)
    if differing:
        print("generate_scenes: differs from the generator's output (rerun "
              "scripts/generate_scenes.py): " + ", ".join(differing), file=sys.stderr)
        return 1
    print(f"generate_scenes: {len(builders)} scenes {'checked' if args.check else 'written'} "
          f"in {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
