"""Voice: Piper's real-time factor, PocketSphinx latency on a 3-second question, word error rates.

The spoken test questions are ``data/voice_questions.txt`` (the CORTEX paper's three
questions, paraphrases and kitchen questions) and the held-out ``eval`` questions of
``data/questions/events.toml``, none of which the recogniser's grammar was built
from except where a question is also a training example. They are spoken by
espeak-ng (Debian) when it is installed and by Piper's own voice, so the figures
cover two synthetic voices; a human voice will differ.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import review_app.voice as voice
from review_app.paths import data_dir
from review_app.voice import grammar, stt

__all__ = ["run"]

_SENTENCES = (
    "I moved from the sideboard to the control table. It took four seconds.",
    "I grasped the vitalis cereal with my right hand.",
    "I stopped following you because the path was unsafe and my battery is low.",
    "Then I put the cereal down on the control table, two hundred millimetres from its corner.",
    "Why did you stop following me?",
)


def _espeak(text: str, folder: Path, index: int) -> tuple[np.ndarray, int] | None:
    exe = shutil.which("espeak-ng")
    if exe is None:
        return None
    path = folder / f"q{index}.wav"
    subprocess.run([exe, "-v", "en-us", "-w", str(path), text], check=True, capture_output=True)
    return voice.read_wav(path)


def _event_of() -> object:
    try:
        from review_app.ask import event_classifier
    except ImportError:
        return None
    return event_classifier()


def _slots_named(text: str) -> list[object]:
    slots = stt._slot_values()
    return [t for t in grammar._templatize(voice.normalize_words(text), slots) if not isinstance(t, str)]


def _score(
    items: list[tuple[str, str, np.ndarray, int]], *, bias: str, classifier: object
) -> tuple[float, float, float, float | None]:
    """(WER, intent agreement, mean latency, slot accuracy) over spoken (text, intent, samples, rate).

    Slot accuracy: of the questions naming an object, place or hand, the share heard
    naming exactly the same ones.
    """
    errors = words = agree = 0.0
    latencies = []
    slot_right = slot_total = 0
    for text, intent, samples, rate in items:
        tr = voice.transcribe_samples(samples, rate, bias=bias)
        named = _slots_named(text)
        if named:
            slot_total += 1
            slot_right += _slots_named(tr.text) == named
        n = len(voice.normalize_words(text))
        errors += voice.word_error_rate(text, tr.text) * n
        words += n
        latencies.append(tr.latency_s)
        if classifier is not None:
            typed = classifier.predict(text)[0]  # type: ignore[attr-defined]
            heard = classifier.predict(tr.text)[0] if tr.text else ""  # type: ignore[attr-defined]
            agree += typed == heard
        else:
            agree += tr.matched_intent == intent
    slot_accuracy = slot_right / slot_total if slot_total else None
    return errors / max(words, 1.0), agree / max(len(items), 1), float(np.mean(latencies)), slot_accuracy


def run(*, quick: bool) -> dict[str, float | str]:
    out: dict[str, float | str] = {}
    # --- text to speech
    t0 = time.perf_counter()
    voice.synthesize("Hello.")
    out["tts_first_call_s"] = time.perf_counter() - t0
    sentences = _SENTENCES[:1] if quick else _SENTENCES
    synth_s = audio_s = 0.0
    for s in sentences:
        t0 = time.perf_counter()
        samples, rate = voice.synthesize(s)
        synth_s += time.perf_counter() - t0
        audio_s += samples.size / rate
    out["tts_real_time_factor"] = synth_s / audio_s
    out["tts_audio_s"] = audio_s

    # --- speech to text
    qs = voice.load_question_set()
    t0 = time.perf_counter()
    stt._recognizer(qs)
    out["stt_grammar_load_s"] = time.perf_counter() - t0
    out["stt_grammar_questions"] = float(len(qs.questions))
    test = voice.load_question_set(data_dir("data") / "voice_questions.txt")
    pairs = list(zip(test.questions, test.intents, strict=True))
    if quick:
        pairs = pairs[:1]
    classifier = _event_of()
    with tempfile.TemporaryDirectory(prefix="voice-bench-") as tmp:
        folder = Path(tmp)
        piper_items = []
        for q, i in pairs:
            samples, rate = voice.synthesize(q)
            piper_items.append((q, i, samples, rate))
        # a 3-second question: the paper's first, padded with room noise to 3 s
        q0, _, s0, r0 = piper_items[0]
        pad = max(0, int(3.0 * r0) - s0.size)
        noise = np.random.default_rng(0).normal(0.0, 40.0, pad)
        three = np.concatenate([noise[: pad // 2], s0, noise[pad // 2 :]]).astype(np.int16)
        voice.transcribe_samples(three, r0)  # warm
        t0 = time.perf_counter()
        tr = voice.transcribe_samples(three, r0)
        out["stt_latency_3s_question_s"] = time.perf_counter() - t0
        out["stt_3s_question_heard"] = tr.text
        wer, agree, lat, _slots = _score(piper_items, bias="grammar", classifier=classifier)
        out["piper_voice_wer"] = wer
        out["piper_voice_intent_agreement"] = agree
        espeak_items = []
        for k, (q, i) in enumerate(pairs):
            spoken = _espeak(q, folder, k)
            if spoken is None:
                break
            espeak_items.append((q, i, spoken[0], spoken[1]))
        if not espeak_items:
            out["espeak_note"] = "espeak-ng is not installed: no espeak figures (apt-get install espeak-ng)"
            return out
        wer, agree, lat, slots = _score(espeak_items, bias="grammar", classifier=classifier)
        out["espeak_wer"] = wer
        if slots is not None:
            out["espeak_slot_accuracy"] = slots
        out["espeak_intent_agreement"] = agree
        out["espeak_mean_latency_s"] = lat
        if quick:
            return out
        wer, agree, lat, slots = _score(espeak_items, bias="none", classifier=classifier)
        out["espeak_wer_general_lm"] = wer
        if slots is not None:
            out["espeak_slot_accuracy_general_lm"] = slots
        out["espeak_intent_agreement_general_lm"] = agree
        out["espeak_mean_latency_general_lm_s"] = lat
        held = voice.load_question_set(include_eval=True)
        trained = set(qs.questions)
        held_items = []
        for k, (q, i) in enumerate(zip(held.questions, held.intents, strict=True)):
            if q in trained:
                continue
            spoken = _espeak(q, folder, 1000 + k)
            if spoken is not None:
                held_items.append((q, i, spoken[0], spoken[1]))
        if held_items:
            wer, agree, lat, slots = _score(held_items, bias="grammar", classifier=classifier)
            out["heldout_questions"] = float(len(held_items))
            if slots is not None:
                out["espeak_heldout_slot_accuracy"] = slots
            out["espeak_heldout_wer"] = wer
            out["espeak_heldout_intent_agreement"] = agree
            out["espeak_heldout_mean_latency_s"] = lat
    return out
