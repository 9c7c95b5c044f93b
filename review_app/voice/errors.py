"""The voice's one error: a voice, audio file, recogniser or audio device problem the user can fix."""

from __future__ import annotations

from review_app.errors import ReviewAppError

__all__ = ["VoiceError"]


class VoiceError(ReviewAppError):
    """A voice, audio file, recogniser or audio device problem the user can fix."""
