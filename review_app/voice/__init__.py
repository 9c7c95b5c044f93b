"""Speech: text to speech and speech to text, devices, voice activity, grammars."""

from __future__ import annotations

from .speech import DEFAULT_VOICE_PACKAGE as DEFAULT_VOICE_PACKAGE
from .speech import STT_SAMPLE_RATE as STT_SAMPLE_RATE
from .speech import AudioDevice as AudioDevice
from .speech import EnergyVad as EnergyVad
from .speech import QuestionSet as QuestionSet
from .speech import Recording as Recording
from .speech import SpeakResult as SpeakResult
from .speech import Transcript as Transcript
from .speech import Voice as Voice
from .speech import VoiceError as VoiceError
from .speech import add_audio_arguments as add_audio_arguments
from .speech import add_speak_argument as add_speak_argument
from .speech import build_jsgf as build_jsgf
from .speech import default_voice_path as default_voice_path
from .speech import find_speech as find_speech
from .speech import input_device as input_device
from .speech import listen as listen
from .speech import load_question_set as load_question_set
from .speech import match_question as match_question
from .speech import normalize_words as normalize_words
from .speech import output_device as output_device
from .speech import play as play
from .speech import question_from_args as question_from_args
from .speech import read_wav as read_wav
from .speech import resample as resample
from .speech import resolve_voice as resolve_voice
from .speech import speak as speak
from .speech import speak_from_args as speak_from_args
from .speech import speech_data_url as speech_data_url
from .speech import synthesize as synthesize
from .speech import synthesize_wav_bytes as synthesize_wav_bytes
from .speech import transcribe as transcribe
from .speech import transcribe_samples as transcribe_samples
from .speech import wav_bytes as wav_bytes
from .speech import word_error_rate as word_error_rate
from .speech import write_wav as write_wav

__all__ = [
    "AudioDevice",
    "DEFAULT_VOICE_PACKAGE",
    "EnergyVad",
    "QuestionSet",
    "Recording",
    "STT_SAMPLE_RATE",
    "SpeakResult",
    "Transcript",
    "Voice",
    "VoiceError",
    "add_audio_arguments",
    "add_speak_argument",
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
    "question_from_args",
    "read_wav",
    "resample",
    "resolve_voice",
    "speak",
    "speak_from_args",
    "speech_data_url",
    "synthesize",
    "synthesize_wav_bytes",
    "transcribe",
    "transcribe_samples",
    "wav_bytes",
    "word_error_rate",
    "write_wav",
]
