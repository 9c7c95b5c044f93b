"""The text of an episode file's summary, as ``info`` and ``demo`` print it."""

from __future__ import annotations

from typing import Any

__all__ = ["format_summary"]


def _duration(seconds: float) -> str:
    whole = int(seconds)
    h, rest = divmod(whole, 3600)
    m, s = divmod(rest, 60)
    frac = seconds - whole
    if h:
        return f"{h}:{m:02d}:{s + frac:06.3f} ({seconds:,.3f} s)"
    if m:
        return f"{m}:{s + frac:06.3f} ({seconds:,.3f} s)"
    return f"{seconds:.3f} s"


def _start_line(info: dict[str, Any]) -> str:
    from review_app.clock import ELAPSED_NOTE, has_wall_clock

    if has_wall_clock(info["start_time"]):
        return f"start       {info['start_time_iso']}  ({info['timezone']})"
    return f"start       {info['start_time']:.3f} s on the log's clock  ({ELAPSED_NOTE})"


def format_summary(info: dict[str, Any]) -> str:
    """The text ``review-app info`` prints for a :func:`review_app.episode.episode_summary` dict."""
    lines = [
        f"file        {info['path']}",
        f"episode     {info['episode_id']}  (source {info['source'] or '?'}, format {info['format_version'] or '-'})",
        f"robot       {info['robot'] or '(not named)'}",
        f"map         {info['map'] or '(not named)'}",
        f"scene       {info['scene'] or '-'}",
        f"task        {info['task'] or '-'}",
        _start_line(info),
        f"duration    {_duration(info['duration_s'])}",
        f"samples     {info['samples']:,} at {info['rate_hz']:.1f} Hz",
        f"joints      {len(info['joints'])}: {', '.join(info['joints'])}",
        "channels",
    ]
    width = max((len(c["topic"]) for c in info["channels"]), default=0)
    for c in info["channels"]:
        lines.append(
            f"  {c['topic']:<{width}}  {c['messages']:>10,}  {c['schema'] or '(no schema)'} [{c['message_encoding']}]"
        )
    lines.append(f"plan steps  {len(info['plan'])}")
    for i, s in enumerate(info["plan"], 1):
        params = ", ".join(s["parameters"])
        lines.append(
            f"  {i:3d}. {s['name']}({params})  {s['t_start_s']:9.3f} s .. {s['t_stop_s']:9.3f} s  {s['outcome']}"
        )
    if info["objects"]:
        lines.append(f"objects     {', '.join(info['objects'])}")
    if info["causal_events"]:
        lines.append(f"causal      {info['causal_events']} events")
    if info["warnings"]:
        lines.append("warnings")
        lines.extend(f"  ! {w}" for w in info["warnings"])
    return "\n".join(lines)
