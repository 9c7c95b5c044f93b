"""The narration paper's section-V examples, rebuilt as records (shared by the narrator tests).

Example 1 (E=3, A=2, S=2): the TCP moves of the paper's output, with the
distances and speeds it prints (44.345375 mm at 8.869075 mm/s: 5 s), the
grasp of vitaliscereal, the platform move (3409.55, 7100.15, -1.56999) ->
(2932.31, 5618.54, 2.3293) mm in 1 s, the release and the 0.378236 m move
back towards the sideboard. The cereal lies at the sideboard's far end in the
dynamic objects map instance of that time, so the marks are the nearest
landmarks as in the paper's output.

Example 2 (E=2): move sideboard2 -> sink (1 s), pick up the green cup at the
sink with the right hand (4 s), move sink -> placesetting1 (1 s), put it down (1 s).
"""

from __future__ import annotations

import math

from review_app.episode.model import ObjectState
from review_app.memory.records import ActionRecord, EndEffectorRecord, GraspRecord, PlatformRecord, Record

T0 = 1490757888.0  # the paper's grasp time, 03/28/17 23:24:48 (New York)

_TOWARD_CORNER = (-500 / math.hypot(500, 625), -625 / math.hypot(500, 625))


def _mm(*v: float) -> tuple[float, float, float]:
    return (v[0] / 1000, v[1] / 1000, v[2] / 1000)


def _tcp(
    rid: int, start_mm: tuple[float, float, float], step_mm: tuple[float, float, float], t: float
) -> EndEffectorRecord:
    stop = tuple(a + b for a, b in zip(start_mm, step_mm, strict=True))
    # arm-base frame: the base at the sideboard facing east (+x), arm base 0.8 m up
    base = (3409.55, 7100.15, 800.0)
    in_base = lambda p: _mm(p[0] - base[0], p[1] - base[1], p[2] - base[2])  # noqa: E731
    return EndEffectorRecord(
        "sideboard",
        "right",
        _mm(*start_mm),
        in_base(start_mm),
        _mm(*stop),
        in_base(stop),
        t,
        t + 5.0,
        "ex1",
        rid,
    )


def example1() -> tuple[list[Record], list[ObjectState]]:
    d1 = 44.345375
    d3 = 99.198570
    records: list[Record] = [
        _tcp(1, (4060, 6860, 1032), (d1 * _TOWARD_CORNER[0], d1 * _TOWARD_CORNER[1], 0), T0 - 16),
        _tcp(2, (3850, 6600, 1032), (-92.628616, 0, 0), T0 - 11),
        GraspRecord("grasp", "vitaliscereal", T0, "right", "ex1", 3),
        _tcp(4, (4075, 6880, 1032), (d3 * _TOWARD_CORNER[0], d3 * _TOWARD_CORNER[1], 0), T0 + 1),
        PlatformRecord((3.40955, 7.10015, -1.56999), (2.93231, 5.61854, 2.3293), T0 + 7, T0 + 8, "ex1", 5),
        GraspRecord("release", "vitaliscereal", T0 + 10, "right", "ex1", 6),
        PlatformRecord(
            (3.100, 6.150, 0.5),
            (
                3.100 + 0.378236 * 300 / math.hypot(300, 850),
                6.150 + 0.378236 * 850 / math.hypot(300, 850),
                0.5 + math.radians(0.048699),
            ),
            T0 + 12,
            T0 + 13,
            "ex1",
            7,
        ),
    ]
    states = [
        ObjectState(
            T0 - 100, "vitaliscereal", (4.6, 6.5, 1.1), "sideboard", "chocolate flavour", "", "cereal"
        ),
        ObjectState(T0, "vitaliscereal", (3.757, 6.6, 1.032), "", "chocolate flavour", "right", "cereal"),
        ObjectState(
            T0 + 10, "vitaliscereal", (2.9, 4.95, 0.8), "controltable", "chocolate flavour", "", "cereal"
        ),
    ]
    return records, states


# The paper's wording, except that a thing has one display name in every sentence and no map
# id reaches a sentence (issue 14): the paper says "I grasped vitaliscereal", where its other
# sentences say "the cereal", and "from the table center to the table corner 1".
EXAMPLE1_TEXT = [
    "I moved my right hand from the table center to the table corner 1 for a total of 44.3 mm with a speed of 8.87 mm/s.",
    "I moved my right hand around the table corner 1 for a total of 92.6 mm with a speed of 18.5 mm/s.",
    "I grasped the cereal at the sideboard with my right hand.",
    # the paper's example stops here; its Table I puts the object characteristic at A = 2, S = 2
    "I moved my right hand from the table center to the table corner 1 for a total of 99.2 mm with a speed of 19.8 mm/s."
    " I was holding the cereal (chocolate flavour).",
    "I started in the vicinity of the sideboard and arrived around the vicinity of the control table. "
    "I moved a total of 1.56 metres with a speed of 1.56 m/s and rotated 137 degrees to the right "
    "with a speed of 137 degrees/s, which took 1 second.",
    "I released the cereal at the control table with my right hand.",
    "I started in the vicinity of the control table and arrived around the vicinity of the sideboard. "
    "I moved a total of 0.38 metres with a speed of 0.38 m/s and rotated 0.05 degrees to the left "
    "with a speed of 0.05 degrees/s, which took 1 second.",
]

_ROLES = ("agent", "hand", "location", "object")


def example2() -> list[Record]:
    return [
        ActionRecord(
            "move",
            ("armar3", "sideboard2", "sink"),
            ("agent", "from", "to"),
            T0,
            T0 + 1,
            "success",
            "ex2",
            11,
        ),
        ActionRecord(
            "grasp", ("armar3", "right", "sink", "greencup"), _ROLES, T0 + 1, T0 + 5, "success", "ex2", 12
        ),
        ActionRecord(
            "move",
            ("armar3", "sink", "placesetting1"),
            ("agent", "from", "to"),
            T0 + 5,
            T0 + 6,
            "success",
            "ex2",
            13,
        ),
        ActionRecord(
            "put-down",
            ("armar3", "right", "placesetting1", "greencup"),
            _ROLES,
            T0 + 6,
            T0 + 7,
            "success",
            "ex2",
            14,
        ),
    ]


EXAMPLE2_TEXT = [
    "I moved from sideboard2 to the sink. It took 1 second.",
    "I picked up the green cup from the sink with my right hand. It took 4 seconds.",
    # the paper: "I moved from the sink to placesetting1."; issue 14 item 4 names what the hand carries
    "I moved from the sink to placesetting1 carrying the green cup. It took 1 second.",
    "I put down the green cup on placesetting1. It took 1 second.",
]
