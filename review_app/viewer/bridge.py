"""The page bridge: events viser's widgets do not send (keys, clicks and drags on a plot, the
page's URL) and actions they cannot do (set the URL, copy text, show a tooltip or an
overlay, scroll an element into view).

viser 1.1 has no way to run JavaScript or to hear a key press, so each tab gets a small
script (``assets/bridge.js``, served inside the page: no extra route, works offline) and two
hidden widgets:

- a text input labelled ``review_app bridge``: the script writes each batch of events there
  as JSON ``{"seq": n, "events": [{"type": ...}, ...]}``; viser sends it like any other
  update and :class:`PageBridge` hands each event to the handlers registered for its type;
- an HTML element ``#review-app-state`` whose ``data-state`` attribute holds the state the
  server wants the page in (JSON, escaped); the script polls it and applies it.

Events (page -> server), each a dict with ``type``:

``key``    ``key`` (a ``KeyboardEvent.key`` from the keys pushed in ``keys``), ``shift``
``click``  ``plot`` (a name in ``plots``), ``t`` (x value under the pointer), ``row`` (0 top .. 1 bottom)
``drag``   ``plot``, ``t0`` <= ``t1``
``wheel``  ``plot``, ``t``, ``dy`` (positive: scrolled down)
``hover``  ``plot``, ``t`` and ``row`` (both None when the pointer left)

Pointer events also carry ``width``: the plot's drawing area in CSS px (for "within a few px").
``url``    ``origin``, ``path``, ``search``, ``hash`` of the page, once when it loads
``copied`` ``seq`` of the ``copy`` action done
``spoken`` ``id`` of a ``speech`` item the page has finished reading, ``ok`` (False: it could not play)
``speech`` ``action``: ``"stop"`` (the player's stop button)
``viewport`` ``width``, ``height`` of the 3D view and ``plots`` (``{name: drawing width}``), all in
           CSS px: once the page has drawn, then whenever they change by a few px

State (server -> page), keys of :meth:`PageBridge.push`:

``keys``    the ``KeyboardEvent.key`` values the page should send (and not act on itself)
``plots``   ``{name: {"title": uPlot title, "x0": .., "x1": ..}}``: the plots whose pointer events
            to send, with the x range each shows (set the uPlot's x scale to that range, with
            ``auto=False``, and drag zoom off, so the page's pixel-to-x mapping is exact)
``url``     the path, query and fragment the address bar should show (``history.replaceState``)
``tooltip`` text shown beside the pointer ("" hides it)
``overlay`` lines shown in a box over the page (None hides it)
``copy``    ``{"seq": n, "text": ..}``: copy the text to the clipboard (once per seq)
``scroll``  ``{"seq": n, "id": element id}``: scroll that element into view (once per seq)
``speech``  ``{"items": [{"id", "text", "src"}], "reading": [texts], "waiting": bool, "stop": n}``:
            the sentences to read, in order (``src`` a ``data:audio/wav`` URL), played one after
            another by one ``<audio>`` in a visible player; a new ``stop`` stops it at once
            (:mod:`review_app.viewer.speech`). Kept in an element of its own
            (``#review-app-state-speech``), so that the sound is not sent again with every
            other change of state.

The script shows every text with ``textContent``: nothing the server pushes becomes HTML.
"""

from __future__ import annotations

import html
import json
import logging
import math
from collections.abc import Callable
from importlib import resources
from typing import Any

import viser

__all__ = ["BRIDGE_LABEL", "PageBridge"]

BRIDGE_LABEL = "review_app bridge"
#: The most a batch of events may hold (characters); a larger one is dropped.
MAX_MESSAGE = 65_536
EVENT_TYPES = ("key", "click", "drag", "wheel", "hover", "url", "copied", "spoken", "speech", "viewport")
#: State keys kept in an element of their own (large and seldom changed).
SEPARATE_KEYS = ("speech",)

log = logging.getLogger(__name__)

Handler = Callable[[dict[str, Any]], None]


def _script() -> str:
    return resources.files("review_app.viewer").joinpath("assets/bridge.js").read_text(encoding="utf-8")


def _loader() -> str:
    """HTML that runs the bridge script once in the page.

    Markup inserted by React as ``innerHTML`` runs no ``<script>``; an image that fails
    to load runs its ``onerror``, which starts the script kept as text beside it.
    """
    code = _script().replace("</", "<\\/")
    start = (
        "if(!window.__reviewAppBridge){window.__reviewAppBridge=1;"
        "new Function(document.getElementById('review-app-bridge-js').textContent)();}"
    )
    return (
        f'<img data-review-app-bridge alt="" style="display:none" src="data:," onerror="{html.escape(start)}">'
        f'<script type="text/plain" id="review-app-bridge-js">{code}</script>'
    )


def _finite(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _valid(event: Any) -> bool:
    """Whether an event from the page has the fields its type needs (anything else is dropped)."""
    if not isinstance(event, dict) or event.get("type") not in EVENT_TYPES:
        return False
    kind = event["type"]
    if kind == "key":
        return isinstance(event.get("key"), str) and len(event["key"]) <= 32
    if kind in ("click", "wheel"):
        return isinstance(event.get("plot"), str) and _finite(event.get("t"))
    if kind == "drag":
        return isinstance(event.get("plot"), str) and _finite(event.get("t0")) and _finite(event.get("t1"))
    if kind == "hover":
        return isinstance(event.get("plot"), str) and (event.get("t") is None or _finite(event.get("t")))
    if kind == "url":
        return all(isinstance(event.get(k, ""), str) for k in ("origin", "path", "search", "hash"))
    if kind == "spoken":
        return isinstance(event.get("id"), int) and not isinstance(event["id"], bool)
    if kind == "speech":
        return event.get("action") in ("stop",)
    if kind == "viewport":
        plots = event.get("plots", {})
        return (
            all(_finite(event.get(k)) and event[k] > 0 for k in ("width", "height"))
            and isinstance(plots, dict)
            and all(isinstance(k, str) and _finite(v) for k, v in plots.items())
        )
    return True


class PageBridge:
    """One tab's bridge: register handlers with :meth:`on`, set the page's state with :meth:`push`."""

    def __init__(self, gui: viser.GuiApi) -> None:
        self._handlers: dict[str, list[Handler]] = {}
        self._state: dict[str, Any] = {}
        self._seq = 0
        self._last_batch = 0
        #: Events received, oldest first (the last 200), for tests and diagnosis.
        self.received: list[dict[str, Any]] = []
        # The input sits in a panel of its own: viser's page sends each container's updates
        # through one throttle that keeps only the latest message of any 50 ms, so a bridge
        # message beside a reviewer's typing or click could drop theirs (or they ours).
        add_panel = getattr(gui, "add_panel", None)
        self._panel = add_panel() if add_panel is not None else None
        if self._panel is not None:
            with self._panel.add_tab(BRIDGE_LABEL):
                self._input = gui.add_text(BRIDGE_LABEL, "")
            self._panel.float(x=-1, y=-1, width=120, height=60)
        else:  # a stand-in GUI without panels (tests)
            self._input = gui.add_text(BRIDGE_LABEL, "", order=1e9)
        self._input.on_update(lambda _: self._arrived(self._input.value))
        self._state_html = gui.add_html(self._state_markup(), order=1e9 + 1)
        gui.add_html(_loader(), order=1e9 + 2)
        self._separate_html = {
            key: gui.add_html(self._state_markup(key), order=1e9 + 3 + k)
            for k, key in enumerate(SEPARATE_KEYS)
        }

    # ----------------------------------------------------------- page -> server
    def on(self, kind: str, handler: Handler) -> None:
        """Call ``handler(event)`` for each event of type ``kind`` from the page."""
        if kind not in EVENT_TYPES:
            raise ValueError(f"unknown bridge event type {kind!r}; valid: {', '.join(EVENT_TYPES)}")
        self._handlers.setdefault(kind, []).append(handler)

    def _arrived(self, text: str) -> None:
        if not text or len(text) > MAX_MESSAGE:
            return
        try:
            batch = json.loads(text)
        except ValueError:
            log.warning("page bridge: a message that is not JSON was dropped")
            return
        if not isinstance(batch, dict) or not isinstance(batch.get("seq"), int):
            return
        if batch["seq"] <= self._last_batch:
            return  # a batch seen already
        self._last_batch = batch["seq"]
        for event in batch.get("events") or ():
            if not _valid(event):
                continue
            self.received = [*self.received[-199:], event]
            for handler in self._handlers.get(event["type"], ()):
                handler(event)

    # ----------------------------------------------------------- server -> page
    def push(self, **state: Any) -> None:
        """Merge ``state`` into what the page shows and send it (see the module's keys)."""
        changed = set()
        for key, value in state.items():
            if key in ("copy", "scroll"):
                self._seq += 1
                value = {**value, "seq": self._seq}
            if self._state.get(key) != value:
                self._state[key] = value
                changed.add(key if key in SEPARATE_KEYS else "")
        for key in changed:
            if key:
                self._separate_html[key].content = self._state_markup(key)
            else:
                self._state_html.content = self._state_markup()

    def copy(self, text: str) -> None:
        """Copy ``text`` to the page's clipboard."""
        self.push(copy={"text": text})

    def scroll_into_view(self, element_id: str) -> None:
        """Scroll the element with this id into view."""
        self.push(scroll={"id": element_id})

    @property
    def state(self) -> dict[str, Any]:
        """The state last pushed (a copy)."""
        return dict(self._state)

    def _state_markup(self, key: str = "") -> str:
        """The hidden element holding the state (``key``: the one separate key it holds)."""
        if key:
            payload = json.dumps({key: self._state.get(key)}, separators=(",", ":"), allow_nan=False)
            element = f"review-app-state-{key}"
        else:
            shared = {k: v for k, v in self._state.items() if k not in SEPARATE_KEYS}
            payload = json.dumps(shared, separators=(",", ":"), allow_nan=False)
            element = "review-app-state"
        return f'<div id="{element}" hidden data-state="{html.escape(payload, quote=True)}"></div>'
