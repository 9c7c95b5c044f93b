"""WAV files and sample rates: 16-bit PCM in and out, resampling."""

from __future__ import annotations

import io
import os
import wave
from pathlib import Path
from typing import Any

import numpy as np

from .errors import VoiceError

__all__ = ["STT_SAMPLE_RATE", "read_wav", "resample", "wav_bytes", "write_wav"]


#: PocketSphinx's (and Whisper's) sample rate.
STT_SAMPLE_RATE = 16000


def wav_bytes(samples: np.ndarray, sample_rate: int) -> bytes:
    """A mono 16-bit PCM WAV file, in memory."""
    buf = io.BytesIO()
    _write_wave(buf, samples, sample_rate)
    return buf.getvalue()


def write_wav(path: str | os.PathLike[str], samples: np.ndarray, sample_rate: int) -> Path:
    """Write mono 16-bit PCM WAV; returns the path."""
    out = Path(path)
    try:
        if out.parent and not out.parent.exists():
            out.parent.mkdir(parents=True, exist_ok=True)
        with open(out, "wb") as fh:
            _write_wave(fh, samples, sample_rate)
    except OSError as exc:
        raise VoiceError(f"cannot write WAV file {out}: {exc.strerror or exc}") from exc
    return out


def _write_wave(fh: Any, samples: np.ndarray, sample_rate: int) -> None:
    data = _to_int16(samples)
    with wave.open(fh, "wb") as w:
        w.setnchannels(1)
        w.setsampwidth(2)
        w.setframerate(int(sample_rate))
        w.writeframes(data.tobytes())


def _to_int16(samples: np.ndarray) -> np.ndarray:
    x = np.asarray(samples)
    if x.dtype == np.int16:
        return x
    if np.issubdtype(x.dtype, np.floating):
        return np.clip(np.round(x * 32767.0), -32768, 32767).astype(np.int16)
    return np.clip(x, -32768, 32767).astype(np.int16)


def read_wav(path: str | os.PathLike[str]) -> tuple[np.ndarray, int]:
    """Read a PCM WAV file as mono int16 (channels averaged).

    Raises:
        VoiceError: naming the file when it is missing or not 8/16/24/32-bit PCM WAV.
    """
    p = Path(path)
    try:
        with wave.open(str(p), "rb") as w:
            channels, width, rate = w.getnchannels(), w.getsampwidth(), w.getframerate()
            raw = w.readframes(w.getnframes())
    except FileNotFoundError as exc:
        raise VoiceError(f"audio file not found: {p}") from exc
    except (wave.Error, EOFError, OSError) as exc:
        raise VoiceError(f"{p} is not a readable PCM WAV file: {exc}") from exc
    if width == 1:
        x = (np.frombuffer(raw, dtype=np.uint8).astype(np.int32) - 128) * 256
    elif width == 2:
        x = np.frombuffer(raw, dtype="<i2").astype(np.int32)
    elif width == 3:
        b = np.frombuffer(raw, dtype=np.uint8).reshape(-1, 3).astype(np.int32)
        x = (b[:, 0] | (b[:, 1] << 8) | (b[:, 2] << 16)) << 8 >> 16
    elif width == 4:
        x = np.frombuffer(raw, dtype="<i4").astype(np.int64) >> 16
    else:
        raise VoiceError(f"{p}: unsupported sample width of {width} bytes")
    if channels > 1:
        x = x.reshape(-1, channels).mean(axis=1)
    out = np.clip(np.asarray(x), -32768, 32767).astype(np.int16)
    out.setflags(write=False)
    return out, rate


def resample(samples: np.ndarray, rate_in: int, rate_out: int) -> np.ndarray:
    """Polyphase resampling of mono audio to ``rate_out`` (int16 in, int16 out)."""
    if rate_in == rate_out:
        return np.asarray(samples, dtype=np.int16)
    from math import gcd

    from scipy.signal import resample_poly

    g = gcd(int(rate_in), int(rate_out))
    y = resample_poly(np.asarray(samples, dtype=np.float64), rate_out // g, rate_in // g)
    return np.clip(np.round(y), -32768, 32767).astype(np.int16)
