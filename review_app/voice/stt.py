"""Speech to text: PocketSphinx biased to the known questions, or whisper.cpp.

PocketSphinx uses the acoustic model and dictionary its PyPI package ships, biased
to the questions the robot understands (:mod:`review_app.voice.grammar`): a JSGF
grammar of the example questions, with the corpus' own n-gram model and then the
general English model as fallbacks when the grammar finds no complete question.
whisper.cpp (:mod:`review_app.voice.whisper`) is used when the user gives a Whisper
model path. Either way the recogniser reports the known question the words match
best, so callers can act on intent rather than exact words. PocketSphinx is
imported inside the functions that need it.
"""

from __future__ import annotations

import functools
import io
import os
import re
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from review_app.errors import ReviewAppError

from .errors import VoiceError
from .grammar import (
    STT_BIASES,
    QuestionSet,
    _in_vocabulary,
    _template_key,
    _templatize,
    _Token,
    build_jsgf,
    load_question_set,
    match_question,
    normalize_words,
)
from .wav import STT_SAMPLE_RATE, read_wav, resample
from .whisper import _whisper_transcribe

__all__ = ["STT_BIASES", "Transcript", "transcribe", "transcribe_samples"]


_ENGINES = ("pocketsphinx", "whisper")


@dataclass(frozen=True)
class Transcript:
    """What the recogniser heard.

    Attributes:
        text: the words heard (lower case, no punctuation); empty when nothing was heard.
        confidence: 0..1; the decoder's posterior for PocketSphinx grammar hits, the mean
            token probability for Whisper, else the similarity to the best-matching known
            question scaled down (by 0.8 for the questions' n-gram model, 0.6 for general English).
        latency_s: recognition time (audio decoding and resampling included).
        engine: "pocketsphinx" or "whisper".
        search: which search produced the text: "grammar", "lm" (the questions' n-gram
            model), "general" (PocketSphinx's English model) or "whisper".
        matched_question: the known question the words match best (None below 0.5 similarity).
        matched_intent: that question's intent.
        audio_duration_s: length of the audio.
    """

    text: str
    confidence: float
    latency_s: float
    engine: str = "pocketsphinx"
    search: str = ""
    matched_question: str | None = None
    matched_intent: str | None = None
    audio_duration_s: float = 0.0


def _pocketsphinx() -> Any:
    try:
        import pocketsphinx
    except ImportError as exc:  # pragma: no cover - dependency of the package
        raise VoiceError("pocketsphinx is not installed: pip install pocketsphinx") from exc
    return pocketsphinx


@functools.lru_cache(maxsize=1)
def _cmudict() -> dict[str, tuple[str, ...]]:
    """PocketSphinx's bundled pronunciation dictionary: word -> its dictionary lines."""
    path = Path(_pocketsphinx().get_model_path("en-us/cmudict-en-us.dict"))
    entries: dict[str, list[str]] = {}
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            head = line.split(" ", 1)[0]
            entries.setdefault(head.split("(", 1)[0], []).append(line if line.endswith("\n") else line + "\n")
    return {w: tuple(lines) for w, lines in entries.items()}


@functools.lru_cache(maxsize=1)
def _general_decoder() -> Any:
    """PocketSphinx with its full dictionary and general English language model (slow to load)."""
    return _pocketsphinx().Decoder(loglevel="FATAL", dither=False)


def _slot_values() -> dict[str, tuple[tuple[str, ...], ...]]:
    """Words for the things questions name: the bundled kitchen's objects and places, the hands."""
    cmudict = _cmudict()
    objects: set[tuple[str, ...]] = set()
    places: set[tuple[str, ...]] = set()
    try:
        from review_app.world import load_kitchen

        kitchen = load_kitchen("armar3")
    except (ReviewAppError, OSError):
        kitchen = None
    if kitchen is not None:
        for obj_name, obj in kitchen.objects.items():
            for phrase in (obj_name, obj.kind, *(f"{w} {obj.kind}" for w in obj.characteristic.split())):
                words = _in_vocabulary(normalize_words(phrase), cmudict.__contains__) if phrase else None
                if words:
                    objects.add(tuple(words))
        for place in kitchen.facilities:
            for phrase in kitchen.names.spoken(place, "en"):  # its id, the kitchen's names, its words
                words = _in_vocabulary(normalize_words(phrase), cmudict.__contains__)
                if words:
                    places.add(tuple(words))
    slots: dict[str, tuple[tuple[str, ...], ...]] = {"hand": (("left",), ("right",))}
    if objects:
        slots["object"] = tuple(sorted(objects))
    if places:
        slots["place"] = tuple(sorted(places - objects))
    return slots


def _expand_slots(
    templates: Sequence[Sequence[_Token]], slots: dict[str, tuple[tuple[str, ...], ...]]
) -> list[list[str]]:
    """Sentences for the n-gram model: each question as asked, and with every other value of each slot."""
    out: list[list[str]] = []
    for tokens in templates:
        out.append([w for t in tokens for w in ((t,) if isinstance(t, str) else t[1])])
        for slot in {t[0] for t in tokens if not isinstance(t, str)}:
            for value in slots[slot]:
                out.append(
                    [
                        w
                        for t in tokens
                        for w in ((t,) if isinstance(t, str) else value if t[0] == slot else t[1])
                    ]
                )
    return out


class _Recognizer:
    """A PocketSphinx decoder over the known questions' vocabulary: their grammar and n-gram model.

    Only the questions' words are in its dictionary, which makes it load in a fraction
    of a second; the general English model is loaded only when it is needed.
    """

    def __init__(self, questions: QuestionSet) -> None:
        ps = _pocketsphinx()
        self.questions = questions
        cmudict = _cmudict()
        self.slots = _slot_values()
        templates: list[list[_Token]] = []
        self.template_index: dict[str, int] = {}
        skipped: list[str] = []
        for i, q in enumerate(questions.questions):
            words = _in_vocabulary(normalize_words(q), cmudict.__contains__)
            if words:
                tokens = _templatize(words, self.slots)
                templates.append(tokens)
                self.template_index.setdefault(_template_key(tokens), i)
            else:
                skipped.append(q)
        if not templates:
            raise VoiceError(f"none of the questions in {questions.source} uses only known words")
        self.skipped = tuple(skipped)
        self.n_grammar_sentences = len(self.template_index)
        sentences = _expand_slots(templates, self.slots)
        vocabulary = sorted({w for s in sentences for w in s})
        fd, dict_path = tempfile.mkstemp(prefix="review-app-questions-", suffix=".dict")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.writelines(line for w in vocabulary for line in cmudict[w])
            self.decoder = ps.Decoder(loglevel="FATAL", dither=False, lm=None, dict=dict_path, maxhmmpf=3000)
        finally:
            os.unlink(dict_path)
        grammar = [_template_key(t).split() for t in templates]
        self.decoder.add_jsgf_string("grammar", build_jsgf(grammar, slots=self.slots))
        self._add_corpus_lm(sentences)

    def is_known(self, text: str) -> bool:
        """Whether ``text`` is one of the known questions, with any slot value."""
        return _template_key(_templatize(text.split(), self.slots)) in self.template_index

    def _add_corpus_lm(self, sentences: list[list[str]]) -> None:
        from pocketsphinx.lm import ArpaBoLM

        lm = ArpaBoLM(text="\n".join(" ".join(s) for s in sentences), add_start=True)
        lm.compute()
        buf = io.StringIO()
        lm.write(buf)
        fd, name = tempfile.mkstemp(prefix="review-app-questions-", suffix=".arpa")
        try:
            with os.fdopen(fd, "w", encoding="utf-8") as fh:
                fh.write(buf.getvalue())
            self.decoder.add_lm_file("lm", name)
        finally:
            os.unlink(name)

    def decode(self, audio16: np.ndarray, search: str) -> tuple[str, float]:
        if search == "general":
            d = _general_decoder()
        else:
            d = self.decoder
            d.activate_search(search)
        d.start_utt()
        d.process_raw(audio16.tobytes(), full_utt=True)
        d.end_utt()
        hyp = d.hyp()
        if hyp is None or not hyp.hypstr.strip():
            return "", 0.0
        words = [w for w in hyp.hypstr.split() if not w.startswith(("<", "[", "++"))]
        return " ".join(re.sub(r"\(\d+\)$", "", w) for w in words), float(hyp.prob)


@functools.lru_cache(maxsize=4)
def _recognizer(questions: QuestionSet) -> _Recognizer:
    return _Recognizer(questions)


def _prepare_for_sphinx(samples: np.ndarray, sample_rate: int) -> np.ndarray:
    """16 kHz int16 with 0.3 s of faint noise either side and a deterministic dither.

    PocketSphinx's feature extraction takes the log of frame energy, so digital silence
    (synthetic speech, trimmed recordings) and abrupt starts confuse it.
    """
    x = resample(samples, sample_rate, STT_SAMPLE_RATE).astype(np.float64)
    rng = np.random.default_rng(12345)
    pad = int(0.3 * STT_SAMPLE_RATE)
    x = np.concatenate([rng.normal(0.0, 30.0, pad), x, rng.normal(0.0, 30.0, pad)])
    x += rng.uniform(-2.0, 2.0, x.size)
    return np.clip(np.round(x), -32768, 32767).astype(np.int16)


def _finish(
    text: str,
    confidence: float,
    *,
    started: float,
    engine: str,
    search: str,
    questions: QuestionSet,
    duration_s: float,
) -> Transcript:
    matched_q = matched_i = None
    if text:
        index, similarity = match_question(text, questions)
        if index >= 0 and similarity >= 0.5:
            matched_q, matched_i = questions.questions[index], questions.intents[index]
        if search in ("lm", "general"):
            confidence = similarity * (0.8 if search == "lm" else 0.6)
    return Transcript(
        text=text,
        confidence=float(max(0.0, min(1.0, confidence))),
        latency_s=time.perf_counter() - started,
        engine=engine,
        search=search,
        matched_question=matched_q,
        matched_intent=matched_i,
        audio_duration_s=duration_s,
    )


def transcribe_samples(
    samples: np.ndarray,
    sample_rate: int,
    *,
    engine: str = "pocketsphinx",
    model: str | os.PathLike[str] | None = None,
    bias: str = "grammar",
    questions: QuestionSet | None = None,
) -> Transcript:
    """Recognise speech in mono int16 ``samples`` (see :func:`transcribe`)."""
    started = time.perf_counter()
    if engine not in _ENGINES:
        raise VoiceError(f"unknown speech recogniser {engine!r}; choose one of {', '.join(_ENGINES)}")
    if bias not in STT_BIASES:
        raise VoiceError(f"unknown recognition bias {bias!r}; choose one of {', '.join(STT_BIASES)}")
    qs = questions if questions is not None else load_question_set()
    duration_s = np.asarray(samples).size / float(sample_rate)
    if engine == "whisper" or model is not None:
        text, confidence = _whisper_transcribe(samples, sample_rate, model, qs)
        return _finish(
            text,
            confidence,
            started=started,
            engine="whisper",
            search="whisper",
            questions=qs,
            duration_s=duration_s,
        )
    rec = _recognizer(qs)
    audio16 = _prepare_for_sphinx(samples, sample_rate)
    order = {"grammar": ("grammar", "lm", "general"), "lm": ("lm", "general"), "none": ("general",)}[bias]
    text, confidence, used = "", 0.0, order[-1]
    heard: tuple[str, float, str] | None = None  # the questions' LM's words, if the general LM hears none
    for search in order:
        text, confidence = rec.decode(audio16, search)
        used = search
        if text and search == "lm":
            heard = (text, confidence, search)
        if search == "grammar" and not rec.is_known(text):
            continue  # no complete known question: let a freer model say what it heard
        if search == "lm" and match_question(text, qs)[1] < 0.5:
            continue  # the questions' words do not make a known question: maybe it is none
        if text:
            break
    if not text and heard is not None:
        text, confidence, used = heard
    return _finish(
        text,
        confidence,
        started=started,
        engine="pocketsphinx",
        search=used,
        questions=qs,
        duration_s=duration_s,
    )


def transcribe(
    wav_path: str | os.PathLike[str],
    *,
    engine: str = "pocketsphinx",
    model: str | os.PathLike[str] | None = None,
    bias: str = "grammar",
    questions: QuestionSet | None = None,
) -> Transcript:
    """Recognise a spoken question in a WAV file, offline.

    Args:
        wav_path: PCM WAV, any sample rate, mono or stereo.
        engine: "pocketsphinx" (default) or "whisper" (needs ``model``).
        model: path of a whisper.cpp (ggml) model; giving one selects whisper.
        bias: PocketSphinx only: "grammar" (the known questions, with fallbacks), "lm"
            (an n-gram model of the known questions) or "none" (general English).
        questions: the questions to bias to; default :func:`load_question_set`.

    Raises:
        VoiceError: unreadable audio, unknown engine, missing model or pywhispercpp.
    """
    samples, rate = read_wav(wav_path)
    return transcribe_samples(samples, rate, engine=engine, model=model, bias=bias, questions=questions)
