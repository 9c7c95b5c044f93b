"""``review-app clip``: an MP4 of the 3D replay of a time range, narrated in subtitles (and an .srt)."""

from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path

from review_app.cli.share_inputs import add_input_arguments, levels_of, load_inputs
from review_app.errors import QueryError

__all__ = ["clip_time", "register", "run"]

_CLOCK = re.compile(r"^(?:(\d+):)?(\d+):(\d+(?:\.\d*)?)$")
_VALID = (
    "give seconds from the episode's start (12.5, 1:02.5, 1:00:00) or an ISO date-time (2017-03-28T23:24:48)"
)


def clip_time(text: str, *, episode_start: float, timezone: str, what: str) -> float:
    """A ``--from``/``--to`` value as epoch seconds.

    Numbers and ``m:ss``/``h:mm:ss`` clocks count from the episode's start; an ISO
    date-time is on the episode's clock (naive: in its timezone).
    """
    from review_app.clock import parse_time_option

    value = text.strip()
    match = _CLOCK.match(value)
    if match:
        h, m, s = match.groups()
        offset = int(h or 0) * 3600 + int(m) * 60 + float(s)
    else:
        try:
            offset = float(value.removesuffix("s"))
        except ValueError:
            if "-" not in value[1:] and "T" not in value:
                raise QueryError(f"{what} {text!r} is not a time: {_VALID}") from None
            when = parse_time_option(value, timezone, what)
            assert when is not None
            return when
    if not math.isfinite(offset) or offset < 0:
        raise QueryError(f"{what} {text!r} is not a time in the episode: {_VALID}")
    return episode_start + offset


def _size(text: str) -> tuple[int, int]:
    match = re.fullmatch(r"(\d+)x(\d+)", text.strip())
    if not match:
        raise argparse.ArgumentTypeError(f"{text!r} is not a picture size: give WIDTHxHEIGHT, e.g. 848x480")
    return int(match.group(1)), int(match.group(2))


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "clip",
        description="Render the 3D replay of a time range of an episode as an MP4 (H.264), the narration at "
        "the levels asked for burnt in as subtitles, and write the same subtitles as SubRip beside it "
        "(clip.srt beside clip.mp4, cue times from the clip's start). Drawn without a GPU, from a fixed "
        "camera that sees where the robot goes in the range. --from/--to: seconds from the episode's start "
        "(12.5, 1:02.5) or ISO date-times; default the whole episode.",
    )
    add_input_arguments(p)
    p.add_argument(
        "--from", dest="t_from", default=None, metavar="T", help="clip start (default: the episode's)"
    )
    p.add_argument("--to", dest="t_to", default=None, metavar="T", help="clip end (default: the episode's)")
    p.add_argument("--out", type=Path, required=True, help="MP4 file to write (the .srt goes beside it)")
    p.add_argument("--fps", type=float, default=20.0, help="frames a second, 1..60 (default 20)")
    p.add_argument(
        "--size",
        type=_size,
        default=(848, 480),
        metavar="WxH",
        help="picture size, even numbers (default 848x480)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from review_app.share import ClipSettings, episode_segments, levels_text, render_clip

    levels = levels_of(args.levels)
    settings = ClipSettings(width=args.size[0], height=args.size[1], fps=args.fps)
    if args.out.suffix.lower() != ".mp4":
        raise QueryError(f"the clip is an MP4 file: give --out a name ending in .mp4, not {args.out.name!r}")
    inputs = load_inputs(args)
    episode = inputs.episode
    t0, t1 = float(episode.t[0]), float(episode.t[-1])
    zone = inputs.timezone or "UTC"
    t_from = (
        t0 if args.t_from is None else clip_time(args.t_from, episode_start=t0, timezone=zone, what="--from")
    )
    t_to = t1 if args.t_to is None else clip_time(args.t_to, episode_start=t0, timezone=zone, what="--to")
    if t_to <= t_from:
        raise QueryError(
            f"--to ({t_to - t0:.3f} s from the episode's start) must be after --from ({t_from - t0:.3f} s)"
        )
    if t_from < t0 - 1e-6 or t_to > t1 + 1e-6:
        raise QueryError(
            f"the clip {t_from - t0:.3f} s to {t_to - t0:.3f} s is outside episode {inputs.episode_id}, "
            f"which lasts {t1 - t0:.3f} s: give --from and --to between 0 and {t1 - t0:.3f}"
        )
    segments = episode_segments(
        inputs.memory,
        inputs.episode_id,
        levels,
        t_from=t_from,
        t_to=t_to,
        lang=args.lang,
        templates_dir=args.templates,
        maps_dir=args.maps,
    )
    if not segments:
        print(
            f"warning: no narration between {t_from - t0:.3f} s and {t_to - t0:.3f} s; no subtitles",
            file=sys.stderr,
        )
    bar = tqdm(total=0, unit="frame", desc="clip", file=sys.stderr)

    def progress(done: int, total: int) -> None:
        if bar.total != total:
            bar.reset(total=total)
        bar.update(done - bar.n)

    try:
        report = render_clip(
            args.out,
            episode=episode,
            robot=inputs.robot,
            kitchen=inputs.kitchen,
            segments=segments,
            t_from=t_from,
            t_to=t_to,
            settings=settings,
            title=f"{inputs.title} · {levels_text(levels)}",
            progress=progress,
        )
    finally:
        bar.close()
    for reason in report.skipped:
        print(f"warning: robot geometry left out: {reason}", file=sys.stderr)
    print(
        f"wrote {report.path} ({report.n_frames} frames, {report.duration_s:.2f} s at {report.fps:g} fps, "
        f"{report.width}x{report.height}) and {report.srt_path} ({len(report.cues)} subtitles) "
        f"in {report.render_s:.1f} s"
    )
    return 0
