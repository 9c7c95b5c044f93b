"""The page bridge's server side: what it accepts from a page and what it sends back.

The page half (assets/bridge.js) is driven in chromium by tests/test_app_bridge.py.
"""

from __future__ import annotations

import html
import json
import re

import pytest

from review_app.viewer.bridge import BRIDGE_LABEL, PageBridge


class _Handle:
    def __init__(self, value: str = "") -> None:
        self.value = value
        self.content = value
        self.callbacks: list = []

    def on_update(self, callback) -> None:
        self.callbacks.append(callback)


class _Gui:
    """The two widget kinds the bridge adds, as plain objects."""

    def __init__(self) -> None:
        self.texts: dict[str, _Handle] = {}
        self.htmls: list[_Handle] = []

    def add_text(self, label: str, initial_value: str, **_) -> _Handle:
        self.texts[label] = _Handle(initial_value)
        return self.texts[label]

    def add_html(self, content: str, **_) -> _Handle:
        self.htmls.append(_Handle(content))
        return self.htmls[-1]


def _page_sends(gui: _Gui, text: str) -> None:
    box = gui.texts[BRIDGE_LABEL]
    box.value = text
    for callback in box.callbacks:
        callback(None)


def _state(gui: _Gui) -> dict:
    (attr,) = re.findall(r'data-state="([^"]*)"', gui.htmls[0].content)
    return json.loads(html.unescape(attr))


@pytest.fixture
def bridge():
    gui = _Gui()
    return gui, PageBridge(gui)  # type: ignore[arg-type]


def test_events_reach_their_handlers_once_and_in_order(bridge):
    gui, b = bridge
    keys, clicks = [], []
    b.on("key", keys.append)
    b.on("click", clicks.append)
    batch = {"seq": 1, "events": [{"type": "key", "key": " "}, {"type": "click", "plot": "lanes", "t": 3.5}]}
    _page_sends(gui, json.dumps(batch))
    _page_sends(gui, json.dumps(batch))  # the same batch again (an echo) is not handled twice
    _page_sends(gui, json.dumps({"seq": 2, "events": [{"type": "key", "key": "End", "shift": True}]}))
    assert [k["key"] for k in keys] == [" ", "End"]
    assert clicks == [{"type": "click", "plot": "lanes", "t": 3.5}]


@pytest.mark.parametrize(
    "text",
    [
        "not json",
        json.dumps([1, 2]),
        json.dumps({"events": [{"type": "key", "key": " "}]}),  # no seq
        json.dumps({"seq": 1, "events": [{"type": "launch"}]}),  # unknown type
        json.dumps({"seq": 1, "events": [{"type": "click", "plot": "lanes", "t": "NaN"}]}),
        json.dumps({"seq": 1, "events": [{"type": "drag", "plot": "lanes", "t0": 1}]}),  # no t1
        json.dumps({"seq": 1, "events": [{"type": "key", "key": "x" * 100}]}),
        "{" + " " * 70_000 + "}",
    ],
)
def test_a_malformed_message_from_the_page_is_dropped_without_an_error(bridge, text):
    gui, b = bridge
    seen = []
    for kind in ("key", "click", "drag"):
        b.on(kind, seen.append)
    _page_sends(gui, text)
    assert seen == []


def test_an_unknown_event_type_is_refused_by_name(bridge):
    _, b = bridge
    with pytest.raises(ValueError, match="unknown bridge event type 'tap'; valid: key, click"):
        b.on("tap", print)


def test_state_reaches_the_page_escaped_and_one_shot_actions_count_up(bridge):
    gui, b = bridge
    b.push(keys=[" "], tooltip='<img src=x onerror="alert(1)"> & "quotes"')
    assert "<img" not in gui.htmls[0].content  # only inside the escaped attribute
    assert _state(gui)["tooltip"] == '<img src=x onerror="alert(1)"> & "quotes"'
    b.copy("a link")
    b.copy("a link")
    assert _state(gui)["copy"]["text"] == "a link"
    assert _state(gui)["copy"]["seq"] == 2  # copied again: a new action
    b.scroll_into_view("segment-3")
    assert _state(gui)["scroll"] == {"id": "segment-3", "seq": 3}
    assert b.state["keys"] == [" "]


def test_the_script_is_started_from_text_not_from_a_script_tag(bridge):
    gui, _ = bridge
    loader = gui.htmls[1].content
    assert '<script type="text/plain" id="review-app-bridge-js">' in loader
    code = loader.split('id="review-app-bridge-js">', 1)[1].rsplit("</script>", 1)[0]
    assert "</" not in code  # nothing in the script can end its element early
    assert "textContent" in code and "innerHTML" not in code


def test_speech_events_are_checked_and_speech_state_has_an_element_of_its_own(bridge):
    gui, b = bridge
    spoken, actions = [], []
    b.on("spoken", spoken.append)
    b.on("speech", actions.append)
    events = [
        {"type": "spoken", "id": 2, "ok": True},
        {"type": "spoken", "id": "2"},  # not a number: dropped
        {"type": "spoken", "id": True},
        {"type": "speech", "action": "stop"},
        {"type": "speech", "action": "launch"},  # not an action the player has
    ]
    _page_sends(gui, json.dumps({"seq": 1, "events": events}))
    assert spoken == [{"type": "spoken", "id": 2, "ok": True}]
    assert actions == [{"type": "speech", "action": "stop"}]
    b.push(tooltip="hello")
    shared_before = gui.htmls[0].content
    b.push(speech={"items": [{"id": 1, "text": "I moved.", "src": "data:audio/wav;base64,AAAA"}], "stop": 0})
    assert gui.htmls[0].content == shared_before  # the sound is not sent again with the other state
    assert "speech" not in _state(gui)
    (attr,) = re.findall(r'data-state="([^"]*)"', gui.htmls[2].content)
    assert 'id="review-app-state-speech"' in gui.htmls[2].content
    assert json.loads(html.unescape(attr))["speech"]["items"][0]["text"] == "I moved."
    assert b.state["speech"]["stop"] == 0


def test_viewport_events_need_positive_sizes_and_numeric_plot_widths(bridge):
    gui, b = bridge
    seen = []
    b.on("viewport", seen.append)
    good = {"type": "viewport", "width": 612.0, "height": 900, "plots": {"lanes": 560}}
    events = [
        good,
        {"type": "viewport", "width": 0, "height": 900},  # no view drawn yet
        {"type": "viewport", "width": 612, "height": "900"},
        {"type": "viewport", "width": 612, "height": 900, "plots": {"lanes": "wide"}},
        {"type": "viewport", "width": 612, "height": 900, "plots": [560]},
    ]
    _page_sends(gui, json.dumps({"seq": 1, "events": events}))
    assert seen == [good]
