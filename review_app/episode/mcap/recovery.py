"""Opening a recording cut off by a crash: no summary, no footer, a half-written last chunk.

Reading walks the file from the start, so such a file opens up to its last
complete message: the complete records at the start of a cut-off chunk are
decoded (:func:`_chunk_start`), joint states after the last base pose are
dropped (:func:`_trim_to_base_poses`), and :attr:`Episode.warnings` says how
much was recovered (:func:`_recovered`). A file cut off before it holds
anything to open is refused (:func:`_nothing_to_open`).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from review_app.errors import EpisodeFileError

from .format import _U32
from .units import _iso

__all__: list[str] = []


def _chunk_start(buf: Any, body: int, n: int) -> bytes | None:
    """The decompressed bytes at the start of a half-written chunk (None: nothing to recover).

    Args:
        buf: the file's bytes.
        body: where the chunk record's body starts.
        n: where the file ends.
    """
    try:
        p = body + 28
        (clen,) = _U32.unpack_from(buf, p)
        compression = bytes(buf[p + 4 : p + 4 + clen]).decode()
        p += 4 + clen + 8
        if p >= n:
            return None
        raw = bytes(buf[p:n])
        if compression == "":
            return raw
        if compression == "zstd":
            import zstandard

            return bytes(zstandard.ZstdDecompressor().decompressobj().decompress(raw))
        if compression == "lz4":
            import lz4.frame

            return bytes(lz4.frame.LZ4FrameDecompressor().decompress(raw))
        return None
    except Exception:  # whatever a cut-off chunk holds, recover what decodes
        return None


def _nothing_to_open(name: str, truncation: str, before: str) -> EpisodeFileError:
    """The error for a file cut off ``before`` anything that makes an episode."""
    return EpisodeFileError(f"{name} is truncated ({truncation}) before {before}: nothing to open")


def _trim_to_base_poses(
    name: str, truncation: str, js_ns: np.ndarray, positions: np.ndarray, tf_ns: np.ndarray
) -> tuple[np.ndarray, np.ndarray, int]:
    """Joint states up to the last base pose, and how many later ones were dropped."""
    if js_ns[-1] <= tf_ns[-1]:
        return js_ns, positions, 0
    keep = int(np.searchsorted(js_ns, tf_ns[-1], side="right"))
    if keep == 0:
        raise _nothing_to_open(name, truncation, "a joint state with a base pose")
    return js_ns[:keep], positions[:keep], js_ns.shape[0] - keep


def _recovered(
    name: str, truncation: str, n_msgs: int, js_ns: np.ndarray, t_last: float, timezone: str, dropped: int
) -> str:
    """The warning saying how much of a truncated file was recovered."""
    duration = (int(js_ns[-1]) - int(js_ns[0])) / 1e9
    text = (
        f"{name} is truncated ({truncation}); recovered {n_msgs:,} complete messages: "
        f"{js_ns.shape[0]:,} joint-state samples, {duration:.2f} s, up to {_iso(t_last, timezone)}"
    )
    if dropped:
        text += f" ({dropped} last joint state{'s' if dropped > 1 else ''} without a base pose dropped)"
    return text
