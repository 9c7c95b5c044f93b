"""Audio devices: the output the robot speaks on and the input it listens on.

``sounddevice`` is imported inside the functions that need it; a missing PortAudio
library reads as "no device". Without an output device, speech is written to a WAV
file and the result says that nothing was played. Set ``REVIEW_APP_AUDIO=none`` to
act as if no audio device existed (CI, servers).
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .tts import Voice, synthesize
from .wav import _to_int16, write_wav

__all__ = ["AudioDevice", "SpeakResult", "input_device", "output_device", "play", "speak"]


_AUDIO_ENV = "REVIEW_APP_AUDIO"


@dataclass(frozen=True)
class AudioDevice:
    """Whether an audio device is usable; ``reason`` says why not."""

    available: bool
    name: str = ""
    reason: str = ""


def _sounddevice() -> tuple[Any, str]:
    """Import sounddevice, or say why it cannot be used."""
    if os.environ.get(_AUDIO_ENV, "").strip().lower() in ("none", "off", "0", "false"):
        return None, f"audio devices disabled by {_AUDIO_ENV}={os.environ[_AUDIO_ENV]}"
    try:
        import sounddevice
    except OSError as exc:  # PortAudio library missing
        return None, f"PortAudio is not installed ({exc}); on Debian: apt-get install libportaudio2"
    except ImportError:
        return None, "sounddevice is not installed (pip install sounddevice)"
    return sounddevice, ""


def _device(kind: str) -> AudioDevice:
    sd, reason = _sounddevice()
    if sd is None:
        return AudioDevice(False, reason=reason)
    try:
        info = sd.query_devices(kind=kind)
    except Exception as exc:  # sounddevice.PortAudioError, ValueError
        return AudioDevice(False, reason=f"no audio {kind} device ({exc})")
    if not info or int(info.get(f"max_{kind}_channels", 0)) < 1:
        return AudioDevice(False, reason=f"no audio {kind} device")
    return AudioDevice(True, name=str(info.get("name", kind)))


def output_device() -> AudioDevice:
    """The default audio output device, if any (never raises)."""
    return _device("output")


def input_device() -> AudioDevice:
    """The default audio input device (microphone), if any (never raises)."""
    return _device("input")


def play(samples: np.ndarray, sample_rate: int) -> AudioDevice:
    """Play audio on the default output device and wait until it ends.

    Returns:
        The device used, or one with ``available=False`` and the reason nothing was played.
    """
    device = output_device()
    if not device.available:
        return device
    sd, _ = _sounddevice()
    try:
        sd.play(_to_int16(samples), samplerate=int(sample_rate), blocking=True)
    except Exception as exc:  # PortAudioError from a device that vanished or is busy
        return AudioDevice(False, name=device.name, reason=f"playback failed on {device.name}: {exc}")
    return device


@dataclass(frozen=True)
class SpeakResult:
    """What :func:`speak` did."""

    wav_path: Path | None
    played: bool
    sample_rate: int
    duration_s: float
    device: str = ""
    reason: str = ""

    @property
    def message(self) -> str:
        """One line for the user: what was played or written, and why nothing was played."""
        parts = []
        if self.played:
            parts.append(f"played {self.duration_s:.1f} s of speech on {self.device}")
        else:
            parts.append(f"nothing was played: {self.reason}")
        if self.wav_path is not None:
            parts.append(f"wrote {self.duration_s:.1f} s of speech to {self.wav_path}")
        return "; ".join(parts)


def speak(
    text: str,
    *,
    out: str | os.PathLike[str] | None = None,
    voice: str | os.PathLike[str] | Voice | None = None,
    play_audio: bool = True,
) -> SpeakResult:
    """Say ``text`` aloud on the output device, or write it to a WAV file when there is none.

    Args:
        text: what to say.
        out: WAV file to write in any case; without it, a WAV is written (to a temporary
            file) only when nothing could be played.
        voice: Piper voice path or :class:`Voice`; None for the default voice.
        play_audio: False to only write the WAV.
    """
    samples, rate = synthesize(text, voice)
    duration_s = samples.size / rate
    if play_audio:
        device = play(samples, rate)
    else:
        device = AudioDevice(False, reason="playback not asked for")
    path: Path | None = None
    if out is not None:
        path = write_wav(out, samples, rate)
    elif not device.available:
        fd, name = tempfile.mkstemp(prefix="review-app-speech-", suffix=".wav")
        os.close(fd)
        path = write_wav(name, samples, rate)
    return SpeakResult(
        wav_path=path,
        played=device.available,
        sample_rate=rate,
        duration_s=duration_s,
        device=device.name,
        reason=device.reason,
    )
