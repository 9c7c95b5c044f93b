"""A tab's GUI panels (timeline, query, narration, plots, export, ask) and what they show.

:func:`build_panels` adds the controls and returns their handles; the session wires
them to what they do. The texts and the plot data are plain functions of the replay.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import viser
import viser.uplot

from review_app.clock import has_wall_clock, shown_time
from review_app.viewer.markup import md
from review_app.viewer.plots import Lanes, PlotSeries, plot_series
from review_app.viewer.replay import Replay
from review_app.viewer.timeline import (
    PLOTS_TITLE,
    STRIP_PAD,
    STRIP_WIDTH,
    TimelineControls,
    add_timeline_controls,
)
from review_app.viewer.timeline_lanes import OVERLAYS

__all__ = [
    "ASK_STYLES",
    "EPISODE_STATE_FORMATS",
    "PLAY_SPEEDS",
    "AskPanel",
    "Panels",
    "build_panels",
]

PLAY_SPEEDS = ("0.25x", "0.5x", "1x", "2x", "4x", "8x")
EPISODE_STATE_FORMATS = ("txt", "md", "json", "srt", "vtt")
#: Answer styles of the ask box: template facts, or rephrased by the bundled local LLM.
ASK_STYLES = ("as the facts say", "rephrased by the local LLM")
ALL_OBJECTS = "(all objects)"
NO_SEGMENTS = "(no segments)"
LEVELS_NOTE = "_Abstraction A and specificity S shape the narration at E = 3 only._"
#: Widths (px) of the docked controls (left) and narration (right) columns.
CONTROLS_WIDTH = 340
NARRATION_WIDTH = 440


@dataclass(frozen=True)
class AskPanel:
    """The ask box: a question, the answer style, the button, speak-the-answer, the answer."""

    question: viser.GuiTextHandle
    style: viser.GuiDropdownHandle[Any]
    button: viser.GuiButtonHandle
    speak: viser.GuiCheckboxHandle
    answer: viser.GuiMarkdownHandle


@dataclass(frozen=True)
class Panels:
    """The handles of one tab's controls."""

    # Timeline
    time_slider: viser.GuiSliderHandle[float]
    clock: viser.GuiMarkdownHandle
    play_button: viser.GuiButtonHandle
    step_buttons: viser.GuiButtonGroupHandle
    #: Seek to the previous / next plan step, grasp, release or causal event.
    event_steps: viser.GuiButtonGroupHandle
    go_to: viser.GuiTextHandle
    go_button: viser.GuiButtonHandle
    speed_dropdown: viser.GuiDropdownHandle[Any]
    loop_checkbox: viser.GuiCheckboxHandle
    events_md: viser.GuiMarkdownHandle
    # Query
    range_slider: viser.GuiMultiSliderHandle[float]
    object_dropdown: viser.GuiDropdownHandle[Any]
    e_slider: viser.GuiSliderHandle[int]
    a_slider: viser.GuiSliderHandle[int]
    s_slider: viser.GuiSliderHandle[int]
    #: Said while E < 3, when abstraction and specificity do not apply.
    levels_note: viser.GuiMarkdownHandle
    # Narration
    narration_status: viser.GuiMarkdownHandle
    find_text: viser.GuiTextHandle
    segment_dropdown: viser.GuiDropdownHandle[Any]
    segment_steps: viser.GuiButtonGroupHandle
    #: Move the camera to the highlighted segment; keep the camera on the base.
    frame_button: viser.GuiButtonHandle
    follow_checkbox: viser.GuiCheckboxHandle
    speak_checkbox: viser.GuiCheckboxHandle
    narration_md: viser.GuiMarkdownHandle
    audio: viser.GuiHtmlHandle
    # Plots, export
    plot: viser.GuiUplotHandle
    plot_data: PlotSeries
    #: The timeline's lanes (plan steps, narration, grasps, causal events) above the plot,
    #: drawn by :class:`~review_app.viewer.timeline.Timeline` in its window.
    lanes: viser.GuiUplotHandle
    lanes_data: Lanes
    #: The timeline window's controls and the Selection row, above the lanes.
    timeline: TimelineControls
    #: The strip holding them, floated across the bottom of the 3D view.
    timeline_panel: viser.PanelHandle
    format_dropdown: viser.GuiDropdownHandle[Any]
    export_button: viser.GuiButtonHandle
    ask: AskPanel


def build_panels(gui: viser.GuiApi, replay: Replay, *, title: str) -> Panels:
    """Add a tab's controls to ``gui``, in the order the page shows them."""
    r = replay
    duration = r.t_stop - r.t_start
    gui.add_markdown(f"**{md(title)}**")
    with gui.add_folder("Timeline"):
        marks = tuple((round(m.t - r.t_start, 2), m.label) for m in r.timeline_marks()[:40])
        time_slider = gui.add_slider(
            "time (s)", min=0.0, max=round(duration, 2), step=0.01, initial_value=0.0, marks=marks or None
        )
        clock = gui.add_markdown("")
        play_button = gui.add_button("Play", icon=viser.Icon.PLAYER_PLAY)
        step_buttons = gui.add_button_group("step", ("◀ step back", "step forward ▶"))
        event_steps = gui.add_button_group("event", ("◀ previous event", "next event ▶"))
        go_to = gui.add_text(
            "go to",
            "",
            hint="seconds into the episode (12.5), +h:mm:ss into it, or a clock time HH:MM[:SS]"
            if has_wall_clock(r.t_start)
            else "seconds into the episode (12.5) or h:mm:ss into it (simulation time, no wall clock)",
        )
        go_button = gui.add_button("Go to this time", icon=viser.Icon.CLOCK)
        speed_dropdown = gui.add_dropdown("speed", PLAY_SPEEDS, initial_value="1x")
        loop_checkbox = gui.add_checkbox("loop", False)
    with gui.add_folder("Query"):
        range_slider = gui.add_multi_slider(
            "from / to (s)",
            min=0.0,
            max=round(duration, 2),
            step=0.1,
            initial_value=(0.0, round(duration, 2)),
        )
        object_dropdown = gui.add_dropdown(
            "object",
            (ALL_OBJECTS, *involved_objects(r)),
            initial_value=ALL_OBJECTS,
            hint="the objects the robot held in this episode",
        )
        e_slider = gui.add_slider("semantic E", min=1, max=3, step=1, initial_value=3)
        a_slider = gui.add_slider("abstraction A", min=1, max=3, step=1, initial_value=2)
        s_slider = gui.add_slider("specificity S", min=1, max=3, step=1, initial_value=2)
        levels_note = gui.add_markdown(LEVELS_NOTE, visible=False)
    with gui.add_folder("Export"):
        format_dropdown = gui.add_dropdown("format", EPISODE_STATE_FORMATS, initial_value="txt")
        export_button = gui.add_button("Download transcript", icon=viser.Icon.DOWNLOAD)
    with gui.add_folder("Ask"):
        ask = AskPanel(
            question=gui.add_text("question", "", hint='e.g. "Why did you stop following me?"'),
            style=gui.add_dropdown("answer", ASK_STYLES, initial_value=ASK_STYLES[0]),
            button=gui.add_button("Ask", icon=viser.Icon.MESSAGE_QUESTION),
            speak=gui.add_checkbox("speak the answer", False),
            answer=gui.add_markdown(""),
        )
    with gui.add_folder("Events"):
        events_md = gui.add_markdown(events_markdown(r))
    # The narration beside the 3D view, always in sight; the timeline across the bottom of the
    # 3D view, as wide as it; the plots under the controls.
    main = gui.main_panel
    main.dock_left()
    main.set_width(CONTROLS_WIDTH)
    narration_panel = gui.add_panel()
    with narration_panel.add_tab("Narration", viser.Icon.MESSAGE):
        narration_status = gui.add_markdown("")
        find_text = gui.add_text("find", "", hint="show only the segments whose text holds these words")
        segment_dropdown = gui.add_dropdown("segment", (NO_SEGMENTS,), initial_value=NO_SEGMENTS)
        segment_steps = gui.add_button_group("go to", ("◀ previous segment", "next segment ▶"))
        frame_button = gui.add_button(
            "frame this segment",
            icon=viser.Icon.FOCUS_CENTERED,
            hint="move the camera to see the lit-up path",
        )
        follow_checkbox = gui.add_checkbox(
            "follow the robot", False, hint="keep the camera on the robot's base as it moves"
        )
        speak_checkbox = gui.add_checkbox(
            "speak",
            False,
            hint="read each segment aloud as the playhead reaches it (audio plays in this page)",
        )
        narration_md = gui.add_markdown("")
        audio = gui.add_html("")
    narration_panel.dock_right()
    narration_panel.set_width(NARRATION_WIDTH)
    timeline_panel = gui.add_panel()
    with timeline_panel.add_tab("Timeline", viser.Icon.CHART_DOTS):
        lanes_data = dataclasses.replace(Lanes.of(r), overlays=len(OVERLAYS))
        timeline, lanes = add_timeline_controls(gui, r, lanes_data)
    timeline_panel.float(x=STRIP_PAD, y=-STRIP_PAD, width=STRIP_WIDTH)
    plots_panel = gui.add_panel()
    with plots_panel.add_tab("Plots", viser.Icon.CHART_LINE):
        plot_data = plot_series(r, t_from=r.t_start, t_to=r.t_stop)  # the timeline's window
        plot = gui.add_uplot(
            plot_data.data(r.t_start),
            series=plot_data.uplot_series(),
            scales=plot_data.uplot_scales(),
            axes=plot_data.uplot_axes(),
            title=PLOTS_TITLE,
            cursor={"drag": {"x": False, "y": False, "setScale": False}, "sync": {"key": "review-timeline"}},
            aspect=1.5,
        )
    plots_panel.dock_below(main)
    return Panels(
        time_slider=time_slider,
        clock=clock,
        play_button=play_button,
        step_buttons=step_buttons,
        event_steps=event_steps,
        go_to=go_to,
        go_button=go_button,
        speed_dropdown=speed_dropdown,
        loop_checkbox=loop_checkbox,
        events_md=events_md,
        range_slider=range_slider,
        object_dropdown=object_dropdown,
        e_slider=e_slider,
        a_slider=a_slider,
        s_slider=s_slider,
        levels_note=levels_note,
        narration_status=narration_status,
        find_text=find_text,
        segment_dropdown=segment_dropdown,
        segment_steps=segment_steps,
        frame_button=frame_button,
        follow_checkbox=follow_checkbox,
        speak_checkbox=speak_checkbox,
        narration_md=narration_md,
        audio=audio,
        plot=plot,
        plot_data=plot_data,
        lanes=lanes,
        lanes_data=lanes_data,
        timeline=timeline,
        timeline_panel=timeline_panel,
        format_dropdown=format_dropdown,
        export_button=export_button,
        ask=ask,
    )


def involved_objects(replay: Replay) -> list[str]:
    """The objects the robot held at some time in the episode (every object when it held none)."""
    held = sorted({state.name for state in replay.overview.objects if state.held_by})
    return held or list(replay.object_names)


def events_markdown(replay: Replay) -> str:
    """The table of the episode's actions, grasps, releases and causal events below the timeline."""
    r = replay
    rows = [f"| {m.t - r.t_start:.2f} s | {md(m.kind)} | {md(m.label)} |" for m in r.timeline_marks()]
    if not rows:
        return "none"
    return "| time | kind | event |\n|---:|---|---|\n" + "\n".join(rows)


def clock_text(replay: Replay, t: float, timezone: str) -> str:
    """The playhead as seconds into the episode and as wall-clock time in ``timezone``
    (a log without a wall clock: elapsed time, said so; see :func:`review_app.clock.shown_time`)."""
    shown = shown_time(t, timezone, t_start=replay.t_start, milliseconds=True)
    if not has_wall_clock(replay.t_start):
        return f"`{t - replay.t_start:8.2f} s` · {shown} (simulation time, no wall clock)"
    return f"`{t - replay.t_start:8.2f} s` · {shown} {md(timezone)}"
