"""Speech: the robot speaks (Piper) and hears spoken questions (PocketSphinx, whisper.cpp).

Text to speech (:mod:`.tts`), audio devices (:mod:`.devices`), WAV files (:mod:`.wav`),
voice activity (:mod:`.vad`), the known questions and their grammar (:mod:`.grammar`),
speech to text (:mod:`.stt`, :mod:`.whisper`). Importing the package touches no audio
device and loads no model: ``sounddevice``, Piper, PocketSphinx and ``pywhispercpp``
are imported inside the functions that need them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from review_app.faces import lazy_face

if TYPE_CHECKING:
    from .devices import AudioDevice as AudioDevice
    from .devices import SpeakResult as SpeakResult
    from .devices import input_device as input_device
    from .devices import output_device as output_device
    from .devices import play as play
    from .devices import speak as speak
    from .errors import VoiceError as VoiceError
    from .grammar import STT_BIASES as STT_BIASES
    from .grammar import QuestionSet as QuestionSet
    from .grammar import build_jsgf as build_jsgf
    from .grammar import load_question_set as load_question_set
    from .grammar import match_question as match_question
    from .grammar import normalize_words as normalize_words
    from .grammar import word_error_rate as word_error_rate
    from .stt import Transcript as Transcript
    from .stt import transcribe as transcribe
    from .stt import transcribe_samples as transcribe_samples
    from .tts import DEFAULT_VOICE_PACKAGE as DEFAULT_VOICE_PACKAGE
    from .tts import Voice as Voice
    from .tts import default_voice_path as default_voice_path
    from .tts import resolve_voice as resolve_voice
    from .tts import speech_data_url as speech_data_url
    from .tts import synthesize as synthesize
    from .tts import synthesize_wav_bytes as synthesize_wav_bytes
    from .vad import EnergyVad as EnergyVad
    from .vad import Recording as Recording
    from .vad import find_speech as find_speech
    from .vad import listen as listen
    from .wav import STT_SAMPLE_RATE as STT_SAMPLE_RATE
    from .wav import read_wav as read_wav
    from .wav import resample as resample
    from .wav import wav_bytes as wav_bytes
    from .wav import write_wav as write_wav

__all__ = [
    "AudioDevice",
    "DEFAULT_VOICE_PACKAGE",
    "EnergyVad",
    "QuestionSet",
    "Recording",
    "STT_BIASES",
    "STT_SAMPLE_RATE",
    "SpeakResult",
    "Transcript",
    "Voice",
    "VoiceError",
    "build_jsgf",
    "default_voice_path",
    "find_speech",
    "input_device",
    "listen",
    "load_question_set",
    "match_question",
    "normalize_words",
    "output_device",
    "play",
    "read_wav",
    "resample",
    "resolve_voice",
    "speak",
    "speech_data_url",
    "synthesize",
    "synthesize_wav_bytes",
    "transcribe",
    "transcribe_samples",
    "wav_bytes",
    "word_error_rate",
    "write_wav",
]

# Each name is imported from its module on first use (PEP 562), so importing the
# package costs nothing until a name is used.
__getattr__, __dir__ = lazy_face(
    __name__,
    {
        ".devices": ("AudioDevice", "SpeakResult", "input_device", "output_device", "play", "speak"),
        ".errors": ("VoiceError",),
        ".grammar": (
            "STT_BIASES",
            "QuestionSet",
            "build_jsgf",
            "load_question_set",
            "match_question",
            "normalize_words",
            "word_error_rate",
        ),
        ".stt": ("Transcript", "transcribe", "transcribe_samples"),
        ".tts": (
            "DEFAULT_VOICE_PACKAGE",
            "Voice",
            "default_voice_path",
            "resolve_voice",
            "speech_data_url",
            "synthesize",
            "synthesize_wav_bytes",
        ),
        ".vad": ("EnergyVad", "Recording", "find_speech", "listen"),
        ".wav": ("STT_SAMPLE_RATE", "read_wav", "resample", "wav_bytes", "write_wav"),
    },
    __all__,
)
