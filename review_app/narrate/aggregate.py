"""Aggregation: runs of consecutive similar primitives become one item (specificity S <= 2).

Two items are similar when their aggregation keys (set at content selection:
the same places at A = 2, the same regions and tendency at A = 3) are equal
and they are at most :data:`~.levels.MERGE_GAP_S` apart; the merged item sums
durations, distances and turns, keeps the last stop, recomputes the speeds and
counts how many it holds.
"""

from __future__ import annotations

from .content import _Item, _span
from .levels import MERGE_GAP_S

__all__: list[str] = []

_SUM_KEYS = {
    "platform": ("duration_s", "distance_m", "rotation_deg"),
    "endEffector": ("duration_s", "distance_mm"),
}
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
            v["count"] += 1
            dur = v["duration_s"]
            if it.folder == "platform":
                v["speed_m_s"] = v["distance_m"] / dur if dur > 0 else 0.0
                v["rotation_speed_deg_s"] = v["rotation_deg"] / dur if dur > 0 else 0.0
            else:
                v["speed_mm_s"] = v["distance_mm"] / dur if dur > 0 else 0.0
            prev.t_stop = max(prev.t_stop, it.t_stop)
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
