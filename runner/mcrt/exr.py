"""Linear float EXR in and out as numpy arrays (height, width, 3), via the OpenEXR package;
single channels such as the renderer's emitter_fraction (docs/job.md) as (height, width)."""

import io
import os

import numpy as np
import OpenEXR

from .paths import UnreadableImage

# An EXR file: its path, or its bytes (as a worker hands them back).
ExrSource = str | os.PathLike[str] | bytes | bytearray


def _channels(source: ExrSource) -> dict[str, np.ndarray]:
    """Every channel of an EXR file (path or bytes) as float32; UnreadableImage, one line naming
    the file, when it cannot be decoded (OpenEXR raises whatever its parser met)."""
    stream = io.BytesIO(source) if isinstance(source, bytes | bytearray) else str(source)
    try:
        with OpenEXR.File(stream, separate_channels=True) as image:
            return {name: channel.pixels.astype(np.float32)
                    for name, channel in image.channels().items()}
    except Exception as error:
        where = "EXR bytes" if isinstance(source, bytes | bytearray) else str(source)
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise UnreadableImage(f"{where}: not a readable EXR ({reason})") from error


def read_rgb(source: ExrSource) -> np.ndarray:
    """R, G, B of an EXR file (path or bytes) as float32 (height, width, 3)."""
    channels = _channels(source)
    missing = [name for name in "RGB" if name not in channels]
    if missing:
        raise UnreadableImage(f"EXR has no channel(s) {', '.join(missing)}")
    return np.stack([channels[name] for name in "RGB"], axis=-1)


def read_channel(source: ExrSource, name: str) -> np.ndarray | None:
    """Channel `name` of an EXR file (path or bytes) as float32 (height, width); None if the
    file has no such channel."""
    return _channels(source).get(name)


def encode_rgb(rgb: np.ndarray, extra: dict[str, np.ndarray] | None = None) -> bytes:
    """An EXR file (ZIP-compressed float32 R, G, B, plus the (height, width) `extra` channels by
    name) as bytes, for an atomic write by the caller."""
    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    channels = {name: np.ascontiguousarray(rgb[..., index], dtype=np.float32)
                for index, name in enumerate("RGB")}
    channels.update({name: np.ascontiguousarray(values, dtype=np.float32)
                     for name, values in (extra or {}).items()})
    buffer = io.BytesIO()
    with OpenEXR.File(header, channels) as image:
        image.write(buffer)
    return buffer.getvalue()
