"""Hostile scenes and jobs against the real `mcrt-render` alone (issue 11, the worker's side):
scene URIs that try to read files outside the scene's folder, outputs that would destroy an
input or a non-file, JSON nested deep enough to overflow a recursive parser, coordinates Embree
cannot trace, huge inputs quoted into messages, and jobs that need more memory than there is.
Each attack is refused before rendering: exit 2, one short line naming the key or the file,
nothing written, nothing read from outside the folder; each has a control that is accepted."""

import base64
import json
import os
import resource
import struct
import subprocess
from pathlib import Path

import pytest
from conftest import SCENES
from test_faults_storage import _mount, mount_point  # noqa: F401 (a fixture)

QUAD = [(-1, -1, -2), (1, -1, -2), (1, 1, -2), (-1, -1, -2), (1, 1, -2), (-1, 1, -2)]
QUAD_BYTES = b"".join(struct.pack("<3f", *p) for p in QUAD)  # 72 bytes, facing the camera


def scene_json(buffer_uri: str, byte_length: int | None = None, **extra) -> dict:
    """An emissive quad in front of a camera, its positions in one buffer at `buffer_uri`."""
    scene = {
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"mesh": 0}, {"camera": 0}],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 1.0, "znear": 0.01}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
        "materials": [{"emissiveFactor": [1, 1, 1]}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": len(QUAD),
                       "type": "VEC3", "min": [-1, -1, -2], "max": [1, 1, -2]}],
        "bufferViews": [{"buffer": 0, "byteLength": len(QUAD_BYTES)}],
        "buffers": [{"uri": buffer_uri, "byteLength": byte_length or len(QUAD_BYTES)}],
    }
    scene.update(extra)
    return scene


def glb(document: dict, binary_chunk: bytes = b"") -> bytes:
    """A binary glTF (glTF 2.0 spec 4.4): header, JSON chunk, optional BIN chunk."""
    text = json.dumps(document).encode()
    text += b" " * (-len(text) % 4)
    chunks = struct.pack("<I4s", len(text), b"JSON") + text
    if binary_chunk:
        chunks += struct.pack("<I4s", len(binary_chunk), b"BIN\0") + binary_chunk
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


@pytest.fixture
def folder(tmp_path) -> Path:
    """tmp_path/scene/ holds the scene; tmp_path/secret.bin lies outside it."""
    (tmp_path / "scene").mkdir()
    (tmp_path / "scene" / "mesh.bin").write_bytes(QUAD_BYTES)
    # The secret has exactly the size a buffer asks for, so that read it would render.
    (tmp_path / "secret.bin").write_bytes(QUAD_BYTES)
    return tmp_path / "scene"


def render(renderer, tmp_path, job: dict, preexec_fn=None, cwd=None) -> subprocess.CompletedProcess:
    path = tmp_path / "job.json"
    path.write_text(json.dumps(job))
    return subprocess.run([str(renderer), "render", str(path)], capture_output=True, text=True,
                          timeout=120, preexec_fn=preexec_fn, cwd=cwd, check=False)


def job_for(scene: Path, tmp_path: Path, **overrides) -> dict:
    job = {"scene": str(scene), "resolution": [4, 4], "spp": 1,
           "output": {"exr": str(tmp_path / "out.exr")}}
    job.update(overrides)
    return job


def assert_refused(completed, *parts: str):
    """Exit 2 with one short line on stderr naming every one of `parts`."""
    assert completed.returncode == 2, (completed.returncode, completed.stderr[-2000:])
    assert len(completed.stderr) < 1500, len(completed.stderr)
    for part in parts:
        assert part in completed.stderr, (part, completed.stderr)
    assert json.loads(completed.stdout)["status"] == "input_error"


def write_scene(folder: Path, name: str, document: dict | bytes) -> Path:
    path = folder / name
    if isinstance(document, bytes):
        path.write_bytes(document)
    else:
        path.write_text(json.dumps(document))
    return path


# ------------------------------------------------------------------------------------------
# Items 1 and 2: a scene reads only files inside its folder

def _escaping_scenes(folder: Path) -> dict[str, tuple[Path, str]]:
    """Scenes whose buffer or image points outside `folder`, and the URI each error quotes."""
    secret = folder.parent / "secret.bin"
    (folder / "link.bin").symlink_to(secret)
    (folder / "sub").mkdir()
    (folder / "sub" / "up").symlink_to(folder.parent)
    (folder / "data:").mkdir()  # so that data:/../ walks out (the kernel needs it to exist)
    image = {"images": [{"uri": "../secret.bin"}], "textures": [{"source": 0}]}
    return {
        "dot-dot": (write_scene(folder, "a.gltf", scene_json("../secret.bin")), "../secret.bin"),
        "absolute": (write_scene(folder, "b.gltf", scene_json(str(secret))), str(secret)[:40]),
        "data-path": (write_scene(folder, "c.gltf", scene_json("data:/../../secret.bin")),
                      "data:/../../secret.bin"),
        "percent-encoded": (write_scene(folder, "d.gltf", scene_json("%2e%2e/secret.bin")),
                            "../secret.bin"),
        "symlink-file": (write_scene(folder, "e.gltf", scene_json("link.bin")), "link.bin"),
        "symlink-folder": (write_scene(folder, "f.gltf", scene_json("sub/up/secret.bin")),
                           "sub/up/secret.bin"),
        "glb-external": (write_scene(folder, "g.glb", glb(scene_json("../secret.bin"))),
                         "../secret.bin"),
        "json-named-glb": (write_scene(folder, "h.glb", scene_json("../secret.bin")),
                           "../secret.bin"),
        "image": (write_scene(folder, "i.gltf", scene_json("mesh.bin", **image)),
                  "../secret.bin"),
        "file-scheme": (write_scene(folder, "j.gltf", scene_json(f"file://{secret}")), "file:"),
    }


def test_scene_uris_outside_the_folder_are_refused_and_nothing_is_read(renderer, folder,
                                                                      tmp_path):
    for attack, (scene, quoted) in _escaping_scenes(folder).items():
        # From /, as a daemon runs: tinygltf also looked a URI up in the working directory.
        completed = render(renderer, tmp_path, job_for(scene, tmp_path), cwd="/")
        assert_refused(completed, scene.name, f'uri "{quoted}')
        assert not (tmp_path / "out.exr").exists(), attack


def test_scene_uris_inside_the_folder_and_data_uris_are_read(renderer, folder, tmp_path):
    """The controls: the same scenes pointing inside the folder render."""
    (folder / "sub").mkdir()
    (folder / "inner-link.bin").symlink_to(folder / "mesh.bin")
    (folder / "texture.png").write_bytes(b"not decoded")
    embedded = "data:application/octet-stream;base64," + base64.b64encode(QUAD_BYTES).decode()
    image = {"images": [{"uri": "texture.png"}], "textures": [{"source": 0}]}
    accepted = [write_scene(folder, "a.gltf", scene_json("mesh.bin")),
                write_scene(folder, "b.gltf", scene_json("sub/../mesh.bin")),
                write_scene(folder, "c.gltf", scene_json("inner-link.bin")),
                write_scene(folder, "d.gltf", scene_json(embedded)),
                write_scene(folder, "e.glb", glb(scene_json("mesh.bin"))),
                write_scene(folder, "f.gltf", scene_json("mesh.bin", **image)),
                write_scene(folder / "sub", "g.gltf", scene_json("../mesh.bin"))]
    for scene in accepted[:-1]:
        completed = render(renderer, tmp_path, job_for(scene, tmp_path))
        assert completed.returncode == 0, (scene.name, completed.stderr)
    # The folder is the scene file's own: from sub/, ../mesh.bin is outside.
    assert_refused(render(renderer, tmp_path, job_for(accepted[-1], tmp_path)), "outside")


def test_refusals_leak_nothing_about_files_outside(renderer, folder, tmp_path):
    """No size, content or existence of an outside file in any message (was: "File size
    mismatch : /etc/shadow, requestedBytes 1221, but got 631")."""
    (tmp_path / "secret.bin").write_bytes(b"S3CR3T" * 105 + b"x")  # 631 bytes
    # %C0%80 and %ff decode to bytes that are not UTF-8: the result line must still be JSON.
    for uri in ["../secret.bin", "../no-such-file.bin", "data:/../../secret.bin",
                "%C0%80%ff/../../secret.bin"]:
        scene = write_scene(folder, "s.gltf", scene_json(uri, byte_length=1221))
        completed = render(renderer, tmp_path, job_for(scene, tmp_path))
        assert_refused(completed, "outside" if "data" not in uri else "data:")
        printed = (completed.stderr + completed.stdout).replace(str(tmp_path), "TMP")
        for leak in ["631", "1221", "S3CR3T", "size", "not found"]:
            assert leak not in printed, (uri, leak, completed.stderr)


def test_a_buffer_shorter_than_its_byte_length_or_accessor_is_refused(renderer, folder,
                                                                      tmp_path):
    """No accessor reads past the bytes its buffer really has (the byte oracle)."""
    (folder / "short.bin").write_bytes(QUAD_BYTES[:40])
    short = write_scene(folder, "a.gltf", scene_json("short.bin"))
    assert_refused(render(renderer, tmp_path, job_for(short, tmp_path)), "a.gltf")
    long_accessor = scene_json("mesh.bin")
    long_accessor["accessors"][0]["count"] = len(QUAD) + 1
    scene = write_scene(folder, "b.gltf", long_accessor)
    assert_refused(render(renderer, tmp_path, job_for(scene, tmp_path)), "b.gltf", "accessors[0]")
    assert not (tmp_path / "out.exr").exists()


def test_unsupported_data_uris_are_refused(renderer, folder, tmp_path):
    quad = base64.b64encode(QUAD_BYTES).decode()
    for uri in [f"data:text/plain;base64,{quad}", f"data:application/octet-stream,{quad}"]:
        scene = write_scene(folder, "t.gltf", scene_json(uri))
        assert_refused(render(renderer, tmp_path, job_for(scene, tmp_path)), "t.gltf", "data:")


# ------------------------------------------------------------------------------------------
# Item 7: nesting depth is limited before parsing

def test_deeply_nested_job_and_gltf_are_refused_not_crashed(renderer, folder, tmp_path):
    scene = write_scene(folder, "a.gltf", scene_json("mesh.bin"))
    job_path = tmp_path / "deep-job.json"
    depth = 1_000_000  # 300,000 already overflowed the 8 MB stack (SIGSEGV)
    job_path.write_text('{"scene": ' + json.dumps(str(scene)) + ', "sampler": ' + "[" * depth
                        + "]" * depth + "}")
    completed = subprocess.run([str(renderer), "render", str(job_path)], capture_output=True,
                               text=True, timeout=60, check=False)
    assert_refused(completed, str(job_path), "1000001 levels", "at most 64")

    deep = scene_json("mesh.bin")
    text = json.dumps(deep)[:-1] + ', "extras": ' + '{"a":' * 50_000 + "1" + "}" * 50_000 + "}"
    (folder / "deep.gltf").write_text(text)
    completed = render(renderer, tmp_path, job_for(folder / "deep.gltf", tmp_path))
    assert_refused(completed, "deep.gltf", "50001 levels", "at most 128")
    # Brackets inside strings do not count: a control at the limit's edge still renders.
    shallow = scene_json("mesh.bin", extras={"note": "[" * 1000, "nested": [[[[[[1]]]]]]})
    scene = write_scene(folder, "shallow.gltf", shallow)
    assert render(renderer, tmp_path, job_for(scene, tmp_path)).returncode == 0


# ------------------------------------------------------------------------------------------
# Item 4: outputs never replace an input or a non-file

def test_outputs_that_would_destroy_an_input_are_refused_before_rendering(renderer, folder,
                                                                          tmp_path):
    scene = write_scene(folder, "a.gltf", scene_json("mesh.bin"))
    reference = tmp_path / "reference.exr"
    assert render(renderer, tmp_path, job_for(scene, tmp_path, output={"exr": str(reference)})
                  ).returncode == 0
    (tmp_path / "via-link.exr").symlink_to(reference)
    inputs = {path: path.read_bytes() for path in [scene, reference, folder / "mesh.bin"]}
    attacks = [
        ({"exr": str(reference)}, "output.exr", "reference"),
        ({"exr": str(tmp_path / "via-link.exr")}, "output.exr", "reference"),
        ({"exr": str(scene)}, "output.exr", "scene"),
        ({"png": str(folder / "sub" / ".." / "mesh.bin")}, "output.png", "the scene reads"),
        ({"exr": str(tmp_path / "x.img"), "png": str(tmp_path / "x.img")}, "output.png",
         "output.exr"),
    ]
    (folder / "sub").mkdir()
    for output, key, named in attacks:
        completed = render(renderer, tmp_path, job_for(scene, tmp_path, output=output,
                                                       reference=str(reference)))
        assert_refused(completed, f"{key}: ", named)
        assert {path: path.read_bytes() for path in inputs} == inputs, output
        assert not (tmp_path / "x.img").exists()


def test_outputs_on_non_regular_files_are_refused_before_rendering(renderer, folder, tmp_path):
    scene = write_scene(folder, "a.gltf", scene_json("mesh.bin"))
    os.mkfifo(tmp_path / "fifo")
    (tmp_path / "folder.exr").mkdir()
    # A link to a device: had the check been missing, the rename would replace the link only.
    (tmp_path / "full.png").symlink_to("/dev/full")
    for key, target, kind in [("exr", "folder.exr", "a directory"), ("exr", "fifo", "a fifo"),
                              ("png", "full.png", "a character device")]:
        completed = render(renderer, tmp_path,
                           job_for(scene, tmp_path, output={key: str(tmp_path / target)}))
        assert_refused(completed, f"output.{key}: ", kind)
    assert (tmp_path / "full.png").is_symlink() and (tmp_path / "folder.exr").is_dir()
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "fifo", "folder.exr", "full.png", "job.json", "scene", "secret.bin"]


def test_a_failed_write_keeps_the_previous_image(renderer, folder, tmp_path,
                                                 mount_point):  # noqa: F811 (the fixture)
    """Outputs go to a temporary file beside the target, renamed into place when complete: a
    full disk (a real 64 KiB tmpfs) costs the new image only."""
    scene = write_scene(folder, "a.gltf", scene_json("mesh.bin"))
    full = mount_point("full")
    _mount("-t", "tmpfs", "-o", "size=64k", "tmpfs", full)
    for key in ["exr", "png"]:
        previous = full / f"image.{key}"
        small = job_for(scene, tmp_path, output={key: str(previous)})
        assert render(renderer, tmp_path, small).returncode == 0
        before = previous.read_bytes()
        large = job_for(SCENES / "cornell-box.gltf", tmp_path, resolution=[256, 256],
                        output={key: str(previous), "aovs": True})  # at 1 spp, noise
        completed = render(renderer, tmp_path, large)
        assert completed.returncode == 1 and "cannot write" in completed.stderr, completed.stderr
        assert previous.read_bytes() == before
    assert sorted(p.name for p in full.iterdir()) == ["image.exr", "image.png"]


# ------------------------------------------------------------------------------------------
# Item 8: coordinates Embree cannot trace

def test_nodes_placed_beyond_the_traceable_range_are_refused(renderer, folder, tmp_path):
    for node, translation in [(1, [1.9e18, 0, 0]), (0, [0, -3e16, 0])]:
        document = scene_json("mesh.bin")
        document["nodes"][node]["translation"] = translation
        scene = write_scene(folder, "far.gltf", document)
        completed = render(renderer, tmp_path, job_for(scene, tmp_path))
        assert_refused(completed, "far.gltf", f"nodes[{node}]", "1e+15")
    # The control: far from the origin but inside the range, camera and quad together.
    document = scene_json("mesh.bin")
    for node in document["nodes"]:
        node["translation"] = [0, 0, 1e14]
    document["nodes"][0]["scale"] = [1e9, 1e9, 1e9]  # wider than float spacing there (8e6)
    assert render(renderer, tmp_path,
                  job_for(write_scene(folder, "near.gltf", document), tmp_path)).returncode == 0


# ------------------------------------------------------------------------------------------
# Item 12: messages quote at most a short prefix of any input

def test_a_huge_input_costs_one_short_line(renderer, folder, tmp_path):
    payload = base64.b64encode(os.urandom(3 << 20)).decode()  # a 4 MB data URI
    scene = write_scene(folder, "big.gltf",
                        scene_json("data:application/octet-stream;base64," + payload))
    completed = render(renderer, tmp_path, job_for(scene, tmp_path))
    assert_refused(completed, "big.gltf")
    assert len(completed.stdout) < 1500
    job = job_for(scene, tmp_path, resolution=[1] * (1 << 20))
    completed = render(renderer, tmp_path, job)
    assert_refused(completed, "resolution", "…")
    job = job_for(scene, tmp_path, sampler={"type": "x" * (1 << 20)})
    assert_refused(render(renderer, tmp_path, job), "sampler")


# ------------------------------------------------------------------------------------------
# Item 11: a job needing more memory than the machine gives is refused before allocating

def _limit_address_space(gib: int):
    return lambda: resource.setrlimit(resource.RLIMIT_AS, (gib << 30, gib << 30))


def test_a_job_larger_than_the_memory_available_is_refused(renderer, folder, tmp_path):
    scene = write_scene(folder, "a.gltf", scene_json("mesh.bin"))
    huge = job_for(scene, tmp_path, resolution=[16384, 16384], spp=1048576)
    # A 4 GiB address-space limit, as a container or `ulimit -v` sets: the film alone needs 14.
    completed = render(renderer, tmp_path, huge, preexec_fn=_limit_address_space(4))
    assert_refused(completed, "resolution", "16384x16384", "GiB")
    assert not (tmp_path / "out.exr").exists()
    # The control: a small job renders under the same limit.
    small = job_for(scene, tmp_path, resolution=[64, 64])
    assert render(renderer, tmp_path, small, preexec_fn=_limit_address_space(4)).returncode == 0
