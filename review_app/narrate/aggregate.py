"""Aggregation: runs of consecutive similar primitives become one item (specificity S <= 2).

Two items are similar when their aggregation keys (set at content selection:
the same places at A = 2, the same regions and tendency at A = 3) are equal
and they are at most :data:`~.levels.MERGE_GAP_S` apart; the merged item spans
from the first start to the last stop, sums paths, driving times and signed turns
(the net turn, its sense from its sign), keeps the last stop, recomputes the speeds
(a base's over the time it drove, a hand's over the span) and counts what the robot
did: records that follow one another without a pause (a hand's approach cut into
pieces, a turn on the spot and the drive after it) are one move.
"""

from __future__ import annotations

from .content import _Item, _span
from .levels import MERGE_GAP_S

__all__: list[str] = []

_SUM_KEYS = {
    "platform": ("distance_m", "moving_s", "rotation_signed_deg"),
    "endEffector": ("distance_mm",),
}
#: Records less than this apart are one move (the robot did not stop between them).
PAUSE_S = 0.3
_STOP_KEYS = {
    "platform": (
        "stop_x_m",
        "stop_y_m",
        "stop_theta_deg",
        "stop_place",
        "stop_near",
        "stop_region",
        "facing_stop",
        "facing_stop_compass",
    ),
    "endEffector": ("stop_x_mm", "stop_y_mm", "stop_z_mm", "stop_place", "stop_near"),
}


def _aggregate(items: list[_Item]) -> list[_Item]:
    """Merge runs of consecutive similar primitives (same key, close in time) into one item."""
    out: list[_Item] = []
    for it in items:
        prev = out[-1] if out else None
        if (
            prev is not None
            and it.agg_key is not None
            and prev.agg_key == it.agg_key
            and it.t_start - prev.t_stop <= MERGE_GAP_S
        ):
            v = prev.values
            for k in _SUM_KEYS.get(it.folder, ()):
                v[k] = v[k] + it.values[k]
            for k in _STOP_KEYS.get(it.folder, ()):
                v[k] = it.values[k]
            if it.t_start - prev.t_stop > PAUSE_S:
                v["count"] += 1
            prev.t_stop = max(prev.t_stop, it.t_stop)
            dur = v["duration_s"] = prev.t_stop - prev.t_start
            if it.folder == "platform":
                moving = v["moving_s"]
                v["speed_m_s"] = v["distance_m"] / moving if moving > 0 else 0.0
                turn = v["rotation_signed_deg"]
                v["rotation_deg"] = abs(turn)
                v["turn"] = "left" if turn > 1e-9 else "right" if turn < -1e-9 else ""
                v["rotation_speed_deg_s"] = abs(turn) / dur if dur > 0 else 0.0
            else:
                v["speed_mm_s"] = v["distance_mm"] / dur if dur > 0 else 0.0
            prev.ids.extend(it.ids)
            prev.base_span = _span(prev.base_span, it.base_span)
            prev.tcp_span = _span(prev.tcp_span, it.tcp_span)
            prev.objects = tuple(dict.fromkeys(prev.objects + it.objects))
            continue
        out.append(
            _Item(
                it.folder,
                it.template,
                dict(it.values),
                it.t_start,
                it.t_stop,
                list(it.ids),
                it.base_span,
                it.hand,
                it.tcp_span,
                it.objects,
                it.agg_key,
            )
        )
    return out
