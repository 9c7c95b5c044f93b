"""Speech to text with whisper.cpp (``pywhispercpp``, imported only when a model is given)."""

from __future__ import annotations

import functools
import os
from pathlib import Path
from typing import Any

import numpy as np

from .errors import VoiceError
from .grammar import QuestionSet, normalize_words
from .wav import STT_SAMPLE_RATE, resample

#: Nothing public: :func:`review_app.voice.transcribe` chooses whisper.cpp when given a model.
__all__: list[str] = []


#: whisper.cpp model files start with GGML_FILE_MAGIC 0x67676d6c, little-endian.
_GGML_MAGIC = b"lmgg"


@functools.lru_cache(maxsize=2)
def _whisper_model(path: str) -> Any:
    try:
        from pywhispercpp.model import Model
    except ImportError as exc:
        raise VoiceError(
            "whisper.cpp speech recognition needs pywhispercpp: pip install pywhispercpp "
            "(or pip install review_app[whisper]; or leave out the Whisper model to use PocketSphinx)"
        ) from exc
    try:
        return Model(path, redirect_whispercpp_logs_to=None, print_progress=False, print_realtime=False)
    except Exception as exc:  # pywhispercpp raises RuntimeError and others
        raise VoiceError(f"cannot load Whisper model {path}: {exc}") from exc


def _whisper_transcribe(
    samples: np.ndarray, sample_rate: int, model: str | os.PathLike[str] | None, questions: QuestionSet
) -> tuple[str, float]:
    if model is None:
        raise VoiceError("the whisper recogniser needs a model: give --whisper-model PATH.bin")
    path = Path(model).expanduser()
    if not path.is_file():
        raise VoiceError(f"Whisper model not found: {path} (give the path of a whisper.cpp ggml .bin model)")
    with open(path, "rb") as fh:
        if fh.read(4) != _GGML_MAGIC:
            # whisper.cpp would load it and then crash the process in transcription
            raise VoiceError(
                f"{path} is not a whisper.cpp ggml model (a ggml-*.bin file such as ggml-base.en.bin)"
            )
    whisper = _whisper_model(str(path))
    audio = resample(samples, sample_rate, STT_SAMPLE_RATE).astype(np.float32) / 32768.0
    prompt = " ".join(questions.questions[:8])
    try:
        segments = whisper.transcribe(audio, initial_prompt=prompt, language="en", extract_probability=True)
    except Exception as exc:
        raise VoiceError(f"whisper.cpp failed on the audio: {exc}") from exc
    text = " ".join(normalize_words(" ".join(seg.text for seg in segments)))
    probs = [float(getattr(seg, "probability", 0.0) or 0.0) for seg in segments]
    return text, float(np.mean(probs)) if probs else 0.0
