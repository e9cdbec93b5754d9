#!/usr/bin/env python3
"""Time Mitsuba 3 on our Cornell box, at the settings of `mcrt-render bench`.

The README compares our speed with Mitsuba 3; this script is how that number is measured on the
machine at hand instead of quoted. It reads configs/scenes/cornell-box.gltf itself (json + numpy),
builds the same scene with `mi.load_dict` and times `mi.render` for the `scalar_rgb` and
`llvm_ad_rgb` variants at 1 and 2 threads: 256x256, independent sampler, box filter, path tracer
with NEE + MIS, 5 bounces, throughput Russian roulette from the 4th surface hit.

Mitsuba is an optional, benchmark-only dependency: it is not in the project's venv. Install it
into a venv of its own (Python 3.11) and run the script from the repository root with it:

    python3 -m venv /tmp/mitsuba-venv
    /tmp/mitsuba-venv/bin/pip install mitsuba numpy
    /tmp/mitsuba-venv/bin/python scripts/bench_mitsuba.py --repeats 5
    /tmp/mitsuba-venv/bin/python scripts/bench_mitsuba.py --compare-mcrt build/bin/mcrt-render

The llvm variant JIT-compiles through the system's libLLVM, found at run time. Dr.Jit 1.5 emits
`llvm.minimum`, which the x86 backend of LLVM 14 and 15 (Debian 12's default) cannot select:
the process aborts with "LLVM ERROR: Cannot select ... fminimum". This script probes for that in
a subprocess and skips the variant with a message; point Dr.Jit at LLVM 19 to run it, e.g.
without installing anything system-wide:

    apt-get download libllvm19 && dpkg -x libllvm19_*.deb /tmp/llvm19
    export DRJIT_LIBLLVM_PATH=/tmp/llvm19/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1

`--compare-mcrt` also renders the scene with mcrt-render at the largest --spp and prints both
images' mean pixel value: the two renderers estimate the same integral, so the means must agree
within noise.
"""

import argparse
import base64
import json
import math
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

try:
    import drjit as dr
    import mitsuba as mi
    import numpy as np
except ImportError as error:
    print(f"bench_mitsuba: cannot import mitsuba or numpy ({error}); install them with `pip install mitsuba numpy` "
          "in a separate venv, see this script's docstring", file=sys.stderr)
    sys.exit(2)

RESOLUTION = 256
# Our max_depth 5 counts bounces after the camera ray; Mitsuba's max_depth counts the camera
# segment too (1 = emitters seen directly), so 6 is the same path length.
MAX_DEPTH = 6
# Our roulette (start_depth 3) decides at surface hit 3 (0 = first hit), after sampling that
# hit's BSDF, on the throughput including it. Mitsuba's path integrator increments `depth` right
# after sampling the BSDF at a hit (first hit: depth becomes 1) and then applies roulette if
# depth >= rr_depth ("if set to 1, path generation may cease after directly visible surfaces").
# So hit k is rouletted when k + 1 >= rr_depth: rr_depth 4 matches our hit 3. (Survival differs a
# little: Mitsuba uses min(max throughput, 0.95), we use clamp(max throughput, 0.05, 1).)
RR_DEPTH = 4

COMPONENTS = {5121: np.uint8, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
WIDTHS = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}


# ---------------------------------------------------------------- glTF (only what this scene uses)
def load_buffers(gltf, directory):
    buffers = []
    for buffer in gltf["buffers"]:
        uri = buffer["uri"]
        if uri.startswith("data:"):  # embedded: data:application/octet-stream;base64,...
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
    raw = np.frombuffer(buffers[view["buffer"]], np.uint8, stride * (accessor["count"] - 1) +
                        dtype.itemsize * width, start)
    # Rows of `stride` bytes, each starting with `width` components: handles interleaved views.
    rows = np.lib.stride_tricks.as_strided(raw, (accessor["count"], dtype.itemsize * width), (stride, 1))
    return np.ascontiguousarray(rows).view(dtype).reshape(accessor["count"], width)


def node_matrix(node):
    if "matrix" in node:
        return np.array(node["matrix"], dtype=np.float64).reshape(4, 4).T  # glTF is column-major
    x, y, z, w = node.get("rotation", [0.0, 0.0, 0.0, 1.0])
    rotation = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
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


def read_scene(path):
    """Returns (primitives, camera): primitives as dicts of world-space positions, triangle
    indices, RGB reflectance and RGB emitted radiance; camera as (world matrix, yfov, znear)."""
    gltf = json.loads(path.read_text())
    buffers = load_buffers(gltf, path.parent)
    primitives, camera = [], None
    for node, world in walk_nodes(gltf):
        if "camera" in node and camera is None:  # job default: camera 0 in node order
            perspective = gltf["cameras"][node["camera"]]["perspective"]
            camera = (world, perspective["yfov"], perspective.get("znear", 1e-2))
        for primitive in gltf["meshes"][node["mesh"]]["primitives"] if "mesh" in node else []:
            if primitive.get("mode", 4) != 4:
                raise SystemExit(f"bench_mitsuba: only triangle lists are supported ({path})")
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
            strength = material.get("extensions", {}).get("KHR_materials_emissive_strength", {}) \
                               .get("emissiveStrength", 1.0)
            emission = [c * strength for c in material.get("emissiveFactor", [0.0, 0.0, 0.0])]
            primitives.append({"name": f"{node.get('name', 'node')}_{len(primitives)}", "positions": positions,
                               "faces": faces, "reflectance": base[:3], "emission": emission,
                               "double_sided": material.get("doubleSided", False)})
    if camera is None:
        raise SystemExit(f"bench_mitsuba: {path} has no camera node")
    return primitives, camera


# ---------------------------------------------------------------- Mitsuba scene
def make_mesh(primitive):
    # Our renderer reflects on whichever side is seen; Mitsuba's `diffuse` is one-sided (black
    # from the back), hence `twosided`.
    props = mi.Properties()
    props["bsdf"] = mi.load_dict({"type": "twosided", "material": {
        "type": "diffuse", "reflectance": {"type": "rgb", "value": primitive["reflectance"]}}})
    if any(c > 0.0 for c in primitive["emission"]):
        if primitive["double_sided"]:
            raise SystemExit("bench_mitsuba: double-sided emitters are not supported (Mitsuba's are one-sided)")
        # Both renderers emit on the side of the face normal cross(p1 - p0, p2 - p0), i.e. the face
        # whose counter-clockwise winding faces the viewer; a mesh without vertex normals uses
        # exactly that normal in Mitsuba, so no flip_normals is needed.
        props["emitter"] = mi.load_dict({"type": "area", "radiance": {"type": "rgb", "value": primitive["emission"]}})
    mesh = mi.Mesh(primitive["name"], len(primitive["positions"]), len(primitive["faces"]), props=props,
                   has_vertex_normals=False)
    params = mi.traverse(mesh)
    # The buffers' own array types: dynamic CPU arrays in scalar variants, JIT arrays in llvm ones.
    for key, values in (("vertex_positions", primitive["positions"].astype(np.float32)), ("faces", primitive["faces"])):
        params[key] = type(params[key])(values.ravel())
    params.update()
    return mesh


def make_scene(primitives, camera):
    world, yfov, znear = camera
    origin = world[:3, 3]
    forward = world[:3, :3] @ np.array([0.0, 0.0, -1.0])  # glTF cameras look down -Z, +Y up
    up = world[:3, :3] @ np.array([0.0, 1.0, 0.0])
    scene = {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": MAX_DEPTH, "rr_depth": RR_DEPTH},
        "sensor": {
            "type": "perspective", "fov_axis": "y", "fov": math.degrees(yfov), "near_clip": znear,
            # look_at gives the same image orientation as the glTF camera (camera +X = image right).
            "to_world": mi.ScalarTransform4f().look_at(origin=origin.tolist(), target=(origin + forward).tolist(),
                                                       up=up.tolist()),
            "film": {"type": "hdrfilm", "width": RESOLUTION, "height": RESOLUTION, "pixel_format": "rgb",
                     "rfilter": {"type": "box"}},
            "sampler": {"type": "independent", "sample_count": 4},
        },
        # No environment emitter: rays that leave the box see black, like our background [0, 0, 0].
    }
    for primitive in primitives:
        scene[primitive["name"]] = make_mesh(primitive)
    return mi.load_dict(scene)


def llvm_works(variant):
    """Whether the JIT variant compiles a kernel with a float minimum (as the path integrator's
    roulette does), tried in a subprocess because an unsupported LLVM aborts the process."""
    probe = (f"import drjit as dr, mitsuba as mi; mi.set_variant('{variant}'); "
             "print(dr.minimum(mi.Float(1, 2) * 2, 0.95))")
    result = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True)
    if result.returncode != 0:
        print(f"{variant:<12} skipped: its kernels do not compile with this libLLVM ({result.stderr.splitlines()[0]}); "
              "set DRJIT_LIBLLVM_PATH to LLVM 19, see this script's docstring")
    return result.returncode == 0


def render(scene, spp, seed):
    image = mi.render(scene, spp=spp, seed=seed)
    return np.array(image)  # forces evaluation of the (lazy, in JIT variants) image


# ---------------------------------------------------------------- mcrt-render, for the mean pixel
def mcrt_mean(binary, scene_path, spp):
    with tempfile.TemporaryDirectory() as directory:
        exr = Path(directory) / "mcrt.exr"
        # The bench's settings; roulette mode throughput / start_depth 3 are the job defaults.
        job = {"scene": str(scene_path), "resolution": [RESOLUTION, RESOLUTION], "spp": spp,
               "sampler": {"type": "independent"}, "integrator": {"max_depth": MAX_DEPTH - 1, "nee": True},
               "output": {"exr": str(exr)}}
        subprocess.run([binary, "render", "-"], input=json.dumps(job), text=True, check=True,
                       stdout=subprocess.DEVNULL)
        # Mitsuba reads EXR too; keep R, G, B only.
        return float(np.array(mi.Bitmap(str(exr))).reshape(RESOLUTION, RESOLUTION, -1)[..., :3].mean())


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scene", default="configs/scenes/cornell-box.gltf", type=Path)
    parser.add_argument("--spp", type=int, nargs="+", default=[4, 64], help="4 = our bench; "
                        "larger spp amortizes the llvm variant's per-launch overhead")
    parser.add_argument("--repeats", type=int, default=5, help="timed renders; the median is reported")
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--variants", nargs="+", default=["scalar_rgb", "llvm_ad_rgb"])
    parser.add_argument("--compare-mcrt", metavar="MCRT_RENDER", help="also render with this mcrt-render")
    args = parser.parse_args()

    primitives, camera = read_scene(args.scene)
    print(f"Mitsuba {mi.__version__} (Dr.Jit {dr.__version__}), {args.scene}: "
          f"{sum(len(p['faces']) for p in primitives)} triangles, {RESOLUTION}x{RESOLUTION}, "
          f"path max_depth {MAX_DEPTH} rr_depth {RR_DEPTH}, independent, box filter, median of {args.repeats}")
    print(f"{'variant':<12} {'threads':>7} {'spp':>5} {'seconds':>9} {'paths/s':>9} {'mean pixel':>10}")
    means = {}
    for variant in args.variants:
        if variant not in mi.variants():
            print(f"{variant:<12} not available in this Mitsuba build")
            continue
        if variant.startswith("llvm") and not llvm_works(variant):
            continue
        mi.set_variant(variant)
        scene = make_scene(primitives, camera)
        for threads in args.threads:
            # Dr.Jit's thread pool runs both the scalar variant's render blocks and the llvm
            # variant's kernels (default: all cores).
            dr.set_thread_count(threads)
            for spp in args.spp:
                render(scene, spp, seed=0)  # warm-up: JIT compilation, kernel cache, scene build
                times = []
                for repeat in range(args.repeats):
                    start = time.perf_counter()
                    image = render(scene, spp, seed=repeat + 1)
                    times.append(time.perf_counter() - start)
                seconds = statistics.median(times)
                mean = float(image[..., :3].mean())  # of the last timed render
                means[(variant, spp)] = mean
                print(f"{variant:<12} {threads:>7} {spp:>5} {seconds:>9.4f} "
                      f"{RESOLUTION * RESOLUTION * spp / seconds / 1e6:>8.2f}M {mean:>10.5f}")

    if args.compare_mcrt:
        spp = max(args.spp)
        mean = mcrt_mean(args.compare_mcrt, args.scene, spp)
        print(f"\nmcrt-render at {spp} spp: mean pixel {mean:.5f}")
        for (variant, s), m in means.items():
            if s == spp:
                print(f"  {variant}: {m:.5f} ({100 * (m / mean - 1):+.2f} % against mcrt-render)")


if __name__ == "__main__":
    main()
