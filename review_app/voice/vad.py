"""Listening: energy-based voice-activity detection, in a file or live from the microphone."""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

import numpy as np

from .devices import _sounddevice, input_device
from .errors import VoiceError
from .wav import STT_SAMPLE_RATE, write_wav

__all__ = ["EnergyVad", "Recording", "find_speech", "listen"]


@dataclass(frozen=True)
class EnergyVad:
    """Energy-based voice-activity detection parameters.

    A 30 ms frame is voiced when its level is ``threshold_db`` above the noise floor and
    above ``min_level_dbfs``. The floor is learnt from the quiet frames: live, from the
    first ``calibrate_s`` (keep quiet for a moment) and then the unvoiced frames; in a
    file, from its quietest tenth. Speech starts after ``min_speech_s`` of voiced frames
    and ends after ``end_silence_s`` without any; ``pre_roll_s`` is kept either side.
    """

    frame_s: float = 0.03
    threshold_db: float = 12.0
    min_level_dbfs: float = -50.0
    calibrate_s: float = 0.3
    min_speech_s: float = 0.15
    end_silence_s: float = 0.8
    pre_roll_s: float = 0.3


class _VadState:
    """Incremental detector over frame levels: learns where speech starts and stops."""

    def __init__(self, vad: EnergyVad, *, floor_dbfs: float | None = None) -> None:
        self.vad = vad
        self.fixed_floor = floor_dbfs is not None
        self.floor = -120.0 if floor_dbfs is None else floor_dbfs
        self.calibrate = 0 if self.fixed_floor else max(1, int(round(vad.calibrate_s / vad.frame_s)))
        self.need = max(1, int(round(vad.min_speech_s / vad.frame_s)))
        self.end = max(1, int(round(vad.end_silence_s / vad.frame_s)))
        self.run = 0
        self.silence = 0
        self.start: int | None = None
        self.stop: int | None = None
        self.index = 0
        self._quiet: list[float] = []

    def _learn(self, level_dbfs: float) -> None:
        if self.fixed_floor:
            return
        self._quiet = (self._quiet + [level_dbfs])[-100:]
        self.floor = float(np.percentile(self._quiet, 50))

    def feed(self, level_dbfs: float) -> None:
        v = self.vad
        if self.index < self.calibrate:
            self._learn(level_dbfs)
            self.index += 1
            return
        voiced = level_dbfs > max(self.floor + v.threshold_db, v.min_level_dbfs)
        if self.start is None:
            if voiced:
                self.run += 1
                if self.run >= self.need:
                    self.start = self.index - self.need + 1
            else:
                self.run = 0
                self._learn(level_dbfs)
        elif self.stop is None:
            self.silence = 0 if voiced else self.silence + 1
            if self.silence >= self.end:
                self.stop = self.index - self.end + 1
        self.index += 1


def _frame_levels(samples: np.ndarray, frame: int) -> np.ndarray:
    x = np.asarray(samples, dtype=np.float64) / 32768.0
    n = x.size // frame
    if n == 0:
        return np.zeros(0)
    rms = np.sqrt(np.mean(x[: n * frame].reshape(n, frame) ** 2, axis=1))
    return 20.0 * np.log10(np.maximum(rms, 1e-6))


def find_speech(
    samples: np.ndarray, sample_rate: int, vad: EnergyVad | None = None
) -> tuple[int, int] | None:
    """Sample span (start, stop) of the first utterance in ``samples``, or None if none is found."""
    v = vad or EnergyVad()
    frame = max(1, int(round(v.frame_s * sample_rate)))
    levels = _frame_levels(samples, frame)
    if levels.size == 0:
        return None
    state = _VadState(v, floor_dbfs=float(np.percentile(levels, 10)))
    for level in levels:
        state.feed(float(level))
        if state.stop is not None:
            break
    if state.start is None:
        return None
    size = np.asarray(samples).size
    pre = int(round(v.pre_roll_s * sample_rate))
    start = max(0, state.start * frame - pre)
    stop = size if state.stop is None else min(size, state.stop * frame + pre)
    return start, stop


@dataclass(frozen=True)
class Recording:
    """An utterance captured by :func:`listen`."""

    samples: np.ndarray
    sample_rate: int
    wav_path: Path | None

    @property
    def duration_s(self) -> float:
        return self.samples.size / self.sample_rate


def listen(
    *,
    max_s: float = 10.0,
    timeout_s: float = 8.0,
    out: str | os.PathLike[str] | None = None,
    vad: EnergyVad | None = None,
    sample_rate: int = STT_SAMPLE_RATE,
    stream: TextIO | None = None,
) -> Recording:
    """Record one spoken question from the microphone, found by voice-activity detection.

    Args:
        max_s: longest utterance kept.
        timeout_s: give up if no speech starts within this time.
        out: also write the utterance to this WAV file.
        vad: detection parameters.
        sample_rate: capture rate.
        stream: where to print "listening..." (None: stderr).

    Raises:
        VoiceError: no input device (the message says why), or no speech before the timeout.
    """
    device = input_device()
    if not device.available:
        raise VoiceError(f"cannot listen: {device.reason}; give a recorded question with --audio FILE.wav")
    sd, _ = _sounddevice()
    v = vad or EnergyVad()
    frame = max(1, int(round(v.frame_s * sample_rate)))
    state = _VadState(v)
    frames: list[np.ndarray] = []
    print(f"listening on {device.name} ... (speak now)", file=stream or sys.stderr)
    try:
        with sd.InputStream(samplerate=sample_rate, channels=1, dtype="int16", blocksize=frame) as mic:
            while True:
                block, _overflowed = mic.read(frame)
                block = np.asarray(block, dtype=np.int16).reshape(-1)
                frames.append(block)
                state.feed(float(_frame_levels(block, block.size)[0]) if block.size else -120.0)
                elapsed = len(frames) * v.frame_s
                if state.start is None and elapsed > timeout_s:
                    raise VoiceError(f"heard no speech within {timeout_s:g} s on {device.name}")
                if state.stop is not None:
                    break
                if state.start is not None and (len(frames) - state.start) * v.frame_s > max_s:
                    break
    except VoiceError:
        raise
    except Exception as exc:  # PortAudioError
        raise VoiceError(f"recording from {device.name} failed: {exc}") from exc
    audio = np.concatenate(frames)
    span = find_speech(audio, sample_rate, v)
    start, stop = span if span is not None else (0, audio.size)
    utterance = np.array(audio[start:stop], dtype=np.int16)
    utterance.setflags(write=False)
    path = write_wav(out, utterance, sample_rate) if out is not None else None
    return Recording(samples=utterance, sample_rate=sample_rate, wav_path=path)
