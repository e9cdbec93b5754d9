"""A scene as bytes: the glTF file and the buffers/images it names, so that a worker on another
machine can render it without a shared file system, and so that identity follows content.

Scenes are untrusted (docs/robustness.md): every external URI of a buffer or image, in a .gltf
and in a .glb alike, must be a relative path that stays inside the scene file's folder, also
after symlinks are resolved; a `data:` URI must be one the glTF library decodes in memory (it
reads any other `data:` text as a file path). Nothing else is opened, and a bundle writes only
below the folder it is unpacked into."""

import base64
import binascii
import hashlib
import json
import posixpath
import re
import struct
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from urllib.parse import unquote

from .canonical import Json, JsonObject
from .json_depth import nesting_depth_error
from .quoting import quote, short

GLB_MAGIC = b"glTF"   # glTF 2.0 spec 4.4.2; the renderer tells the formats apart the same way
GLB_JSON_CHUNK = 0x4E4F534A
# The data: URI headers tinygltf decodes (IsDataURI); any other `data:` URI it opens as a path.
DATA_URI_HEADERS = ("data:application/octet-stream;base64,", "data:application/gltf-buffer;base64,",
                    "data:image/jpeg;base64,", "data:image/png;base64,", "data:image/bmp;base64,",
                    "data:image/gif;base64,", "data:text/plain;base64,")
_SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:")
# The most bytes a scene file or a file it names may have, as the renderer's SceneFolder: every
# file is sized before it is read (a sparse 2 GiB file behind byteLength 12 is refused at once).
MAX_FILE_BYTES = 1 << 31
# A buffer's file may be its byteLength and up to 3 bytes of padding long (glTF 2.0, 3.6.1.2).
BUFFER_PADDING_BYTES = 3


@dataclass(frozen=True)
class SceneBundle:
    main_name: str              # file name of the .gltf/.glb inside the bundle
    files: dict[str, bytes]     # relative name -> bytes, the main file included

    @property
    def digest(self) -> str:
        """Every byte the renderer reads, and the names the scene uses for its external files;
        not the scene file's own name, so renaming or moving a scene reruns nothing."""
        sha = hashlib.sha256(b"main\0" + hashlib.sha256(self.files[self.main_name]).digest())
        for name in sorted(set(self.files) - {self.main_name}):
            sha.update(name.encode() + b"\0" + hashlib.sha256(self.files[name]).digest())
        return sha.hexdigest()[:32]

    def write_into(self, folder: Path) -> Path:
        """Writes the files below `folder`; refuses (ValueError) any that would land outside."""
        root = Path(folder).resolve()
        for name, data in self.files.items():
            target = root / name
            if not target.resolve().is_relative_to(root):
                raise ValueError(f"scene file {quote(name)} would be written outside {root}")
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        return root / self.main_name


def _glb_json(data: bytes) -> bytes:
    """The JSON chunk of a binary glTF (header: magic, version, length; then chunks)."""
    if len(data) < 20:
        raise ValueError("binary glTF shorter than its 20-byte header")
    chunk_length, chunk_type = struct.unpack_from("<II", data, 12)
    if chunk_type != GLB_JSON_CHUNK or 20 + chunk_length > len(data):
        raise ValueError("binary glTF without a JSON first chunk")
    return data[20:20 + chunk_length]


def _document(data: bytes) -> JsonObject:
    text = (_glb_json(data) if data[:4] == GLB_MAGIC else data).decode("utf-8")
    problem = nesting_depth_error(text)
    if problem:
        raise ValueError(f"the glTF JSON is {problem}")
    document = json.loads(text)
    if not isinstance(document, dict):
        raise ValueError("the glTF JSON is not an object")
    return document


def _uris(document: JsonObject) -> Iterator[tuple[str, Json, int]]:
    """(where, uri, most bytes its file may have) of every buffer and image that has a uri
    (glTF 2.0 §3.6.1, §3.8.4): a buffer's byteLength and padding, else MAX_FILE_BYTES."""
    for section in ("buffers", "images"):
        entries = document.get(section, [])
        for index, entry in enumerate(entries if isinstance(entries, list) else []):
            uri = entry.get("uri") if isinstance(entry, dict) else None
            if uri is None:
                continue
            length = entry.get("byteLength") if section == "buffers" else None
            limit = MAX_FILE_BYTES
            if isinstance(length, int) and not isinstance(length, bool) and length >= 0:
                limit = min(limit, length + BUFFER_PADDING_BYTES)
            yield f"{section}[{index}].uri", uri, limit


def _size_problem(path: Path, limit: int) -> str | None:
    """Why the file at `path` is too large to read (sized, not read), or None."""
    size = path.stat().st_size
    if size <= limit:
        return None
    what = "the 2 GiB a scene file may have" if limit == MAX_FILE_BYTES else \
        f"its byteLength and {BUFFER_PADDING_BYTES} bytes of padding ({limit})"
    return f"is {size} bytes, more than {what}; refused before reading"


def _check_data_uri(uri: str) -> str | None:
    """None for a data: URI the glTF library decodes in memory, else what is wrong with it."""
    header = next((h for h in DATA_URI_HEADERS if uri.startswith(h)), None)
    if header is None:
        return (f"expected a data: URI starting with one of {', '.join(DATA_URI_HEADERS)} "
                f"(the glTF library reads any other as a file path)")
    try:
        base64.b64decode(uri[len(header):], validate=True)
    except binascii.Error:
        return "expected base64 data after the data: URI's header"
    return None


def _relative_file(uri: str, folder: Path) -> tuple[str | None, str | None]:
    """(name inside the bundle, None), or (None, what is wrong) for a file URI."""
    relative = unquote(uri)
    if not relative or "\0" in relative or "\\" in relative or _SCHEME.match(relative) \
            or relative.startswith("/"):
        return None, "expected a relative path inside the scene's folder"
    if ".." in relative.split("/"):
        return None, "points outside the scene's folder (no '..' in a scene's URIs)"
    external = (folder / relative).resolve()
    if not external.is_relative_to(folder):
        return None, "points outside the scene's folder (through a symbolic link)"
    if not external.exists():
        return None, "does not exist"
    if not external.is_file():
        return None, "is not a regular file"
    return posixpath.normpath(relative), None


def load_scene_bundle(path: Path) -> SceneBundle:
    """Reads the scene and its external files. Raises ValueError naming the scene file and the
    URI that is refused; whether the scene is valid glTF beyond that is the renderer's to say.
    A path the system cannot open (a 5000-character name, a loop of links) is a ValueError
    too, the path quoted short."""
    try:
        return _load_scene_bundle(Path(path))
    except OSError as error:
        raise ValueError(f"scene file {short(str(path))} cannot be opened: "
                         f"{error.strerror or error}") from error


def _load_scene_bundle(path: Path) -> SceneBundle:
    if not path.is_file():
        raise ValueError(f"scene file {path} does not exist")
    problem = _size_problem(path, MAX_FILE_BYTES)
    if problem:
        raise ValueError(f"scene file {path} {problem}")
    main = path.read_bytes()
    try:
        document = _document(main)
    except (ValueError, UnicodeDecodeError, struct.error) as error:
        raise ValueError(f"scene file {path} is not glTF: {error}") from error
    folder = path.resolve().parent
    files = {path.name: main}
    for where, uri, limit in _uris(document):
        if not isinstance(uri, str):
            raise ValueError(f"scene file {path}: {where}: expected a string, got {quote(uri)}")
        if uri.startswith("data:"):
            name, problem = None, _check_data_uri(uri)
        else:
            name, problem = _relative_file(uri, folder)
        if name is not None and not problem:
            problem = _size_problem(folder / name, limit)
        if problem:
            raise ValueError(f"scene file {path}: {where} {quote(uri)}: {problem}")
        if name is not None:
            files[name] = (folder / name).read_bytes()
    return SceneBundle(path.name, files)
