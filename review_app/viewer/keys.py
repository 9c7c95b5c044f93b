"""A tab's keyboard shortcuts and the help overlay that lists them ("?").

The page bridge (:mod:`review_app.viewer.bridge`) sends the keys this map pushes, and
none while the reviewer types in a text box. :func:`session_keys` binds the review page's
shortcuts; another feature adds its own with :meth:`KeyMap.bind`, and the help lists it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

__all__ = ["Binding", "KeyMap", "session_keys"]

HELP_TITLE = "Keyboard shortcuts"


@dataclass(frozen=True)
class Binding:
    """Keys (``KeyboardEvent.key`` values) that do one thing; ``shift`` None: either way."""

    keys: tuple[str, ...]
    shown: str
    does: str
    action: Callable[[], object]
    shift: bool | None = None

    def matches(self, key: str, shift: bool) -> bool:
        return key in self.keys and (self.shift is None or self.shift == shift)


class Bridge(Protocol):
    def push(self, **state: Any) -> None: ...


class KeyMap:
    """What each key does in one tab, and the help overlay."""

    def __init__(self, bridge: Bridge) -> None:
        self.bridge = bridge
        self.bindings: list[Binding] = []
        self.help_shown = False
        #: Keys pressed, oldest first (the last 100), for tests and diagnosis.
        self.pressed_keys: list[str] = []

    def bind(
        self,
        keys: tuple[str, ...],
        shown: str,
        does: str,
        action: Callable[[], object],
        *,
        shift: bool | None = None,
    ) -> None:
        """``action()`` on any of ``keys`` (with shift when ``shift``, without when False); listed in the help."""
        self.bindings.append(Binding(tuple(keys), shown, does, action, shift))
        self.bridge.push(keys=sorted({k for b in self.bindings for k in b.keys}))

    def pressed(self, event: dict) -> None:
        """A key event from the page: do what its binding does (the first that matches)."""
        key, shift = str(event.get("key", "")), bool(event.get("shift", False))
        self.pressed_keys = [*self.pressed_keys[-99:], key]
        for binding in self.bindings:
            if binding.matches(key, shift):
                binding.action()
                return

    def help_lines(self) -> list[str]:
        width = max((len(b.shown) for b in self.bindings), default=0)
        return [HELP_TITLE, ""] + [f"{b.shown.ljust(width)}   {b.does}" for b in self.bindings]

    def toggle_help(self, shown: bool | None = None) -> None:
        self.help_shown = (not self.help_shown) if shown is None else shown
        self.bridge.push(overlay=self.help_lines() if self.help_shown else None)


class KeySession(Protocol):
    """What the shortcuts drive (:class:`~review_app.viewer.session.Session`)."""

    bridge: Any
    timeline: Any
    replay: Any
    speed: float
    chosen: int | None

    def toggle_play(self, playing: bool | None = None) -> None: ...

    def request_seek(
        self, t: float | None = None, *, delta: float = 0.0, from_slider: bool = False
    ) -> None: ...

    def step_event(self, direction: int) -> None: ...

    def _step_segment(self, direction: int) -> None: ...


def session_keys(session: KeySession) -> KeyMap:
    """The review page's shortcuts, bound to ``session``."""
    s = session
    keys = KeyMap(s.bridge)

    def step(direction: int) -> Callable[[], None]:
        return lambda: s.request_seek(delta=direction * 0.1 * s.speed)

    def to(end: str) -> Callable[[], None]:
        def seek() -> None:
            s.chosen = None
            s.request_seek(s.replay.t_start if end == "start" else s.replay.t_stop)

        return seek

    keys.bind((" ",), "Space", "play / pause", lambda: s.toggle_play())
    keys.bind(("ArrowLeft",), "←", "step back (0.1 s × speed)", step(-1), shift=False)
    keys.bind(("ArrowRight",), "→", "step forward (0.1 s × speed)", step(1), shift=False)
    keys.bind(
        ("ArrowLeft",), "Shift+←", "previous narration segment", lambda: s._step_segment(-1), shift=True
    )
    keys.bind(("ArrowRight",), "Shift+→", "next narration segment", lambda: s._step_segment(1), shift=True)
    keys.bind((",",), ",", "previous event", lambda: s.step_event(-1))
    keys.bind((".",), ".", "next event", lambda: s.step_event(1))
    keys.bind(("Home",), "Home", "start of the episode", to("start"))
    keys.bind(("End",), "End", "end of the episode", to("end"))
    keys.bind(("+", "="), "+", "zoom the timeline in", lambda: s.timeline.zoom_in())
    keys.bind(("-", "_"), "-", "zoom the timeline out", lambda: s.timeline.zoom_out())
    keys.bind(("[",), "[", "pan the timeline earlier", lambda: s.timeline.pan(-1))
    keys.bind(("]",), "]", "pan the timeline later", lambda: s.timeline.pan(1))
    keys.bind(("0",), "0", "the whole episode on the timeline", lambda: s.timeline.whole())
    keys.bind(("?",), "?", "show / hide this help", lambda: keys.toggle_help())
    keys.bind(("Escape",), "Esc", "hide this help", lambda: keys.toggle_help(False))
    s.timeline.controls.help.on_click(lambda _: keys.toggle_help())
    return keys
