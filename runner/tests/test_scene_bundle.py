"""SceneBundle: what a scene may name, what it writes, and what its digest covers."""

import json
import struct

import pytest
from mcrt.scene_bundle import SceneBundle, load_scene_bundle


def glb(document: dict) -> bytes:
    chunk = json.dumps(document).encode()
    chunk += b" " * (-len(chunk) % 4)
    return struct.pack("<4sIIII", b"glTF", 2, 20 + len(chunk), len(chunk), 0x4E4F534A) + chunk


def test_a_glb_external_buffer_is_read_into_the_bundle(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "b.bin").write_bytes(b"\1\2\3\4")
    (tmp_path / "s.glb").write_bytes(glb({"buffers": [{"uri": "./sub/b%2Ebin"}]}))
    bundle = load_scene_bundle(tmp_path / "s.glb")
    assert bundle.files["sub/b.bin"] == b"\1\2\3\4"


@pytest.mark.parametrize("name", ["../escape.bin", "/tmp/escape.bin", "a/../../escape.bin"])
def test_write_into_refuses_a_name_outside_the_folder(tmp_path, name):
    folder = tmp_path / "job" / "scene"
    folder.mkdir(parents=True)
    bundle = SceneBundle("s.gltf", {"s.gltf": b"{}", name: b"x"})
    with pytest.raises(ValueError, match="would be written outside"):
        bundle.write_into(folder)
    assert not (tmp_path / "job" / "escape.bin").exists()
    assert not (tmp_path / "escape.bin").exists()


def test_write_into_refuses_a_symbolic_link_out_of_the_folder(tmp_path):
    folder = tmp_path / "job"
    folder.mkdir()
    (folder / "link").symlink_to(tmp_path)
    bundle = SceneBundle("s.gltf", {"s.gltf": b"{}", "link/escape.bin": b"x"})
    with pytest.raises(ValueError, match="would be written outside"):
        bundle.write_into(folder)
    assert not (tmp_path / "escape.bin").exists()


def test_not_gltf_is_refused_naming_the_file(tmp_path):
    (tmp_path / "s.glb").write_bytes(b"glTF\2\0\0\0")
    with pytest.raises(ValueError, match="s.glb is not glTF: binary glTF shorter"):
        load_scene_bundle(tmp_path / "s.glb")
