"""``review-app ingest``: segment episode files and store them in the episodic memory."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from review_app.episode import EpisodeURL, episode_location
from review_app.errors import ReviewAppError
from review_app.memory import memory_location


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "ingest",
        description="Read each episode file, run the log-file generator (platform, endEffector, grasp/release "
        "and action records) and store the records, causal events and object states in the memory, one "
        "transaction per episode: a bad file or Ctrl-C leaves the memory as it was. The robot and map come "
        "from each episode's metadata unless --robot/--map say otherwise; the memory records the map used. "
        "Each episode is checked first: joints the URDF lacks or the log lacks are warned about; a plan "
        "step outside the samples, an outcome outside success/failure/aborted, a facility the map lacks, "
        "or hands whose TCP cannot be computed (unless --force) refuse it, and nothing is stored. A .log file in the paper's "
        "one-line format (review-app records --format log) is stored as it is, as one episode named "
        "after the file.",
    )
    p.add_argument(
        "files",
        nargs="+",
        type=episode_location,
        metavar="FILE.mcap",
        help="episode files (or .log record files), or their URLs (s3://, memory://, file://: read through fsspec)",
    )
    p.add_argument(
        "--memory",
        type=memory_location,
        required=True,
        help="episodic memory: an SQLite file (created if missing) or a postgresql:// URL",
    )
    p.add_argument("--replace", action="store_true", help="replace episodes already in the memory")
    p.add_argument(
        "--robot", default=None, help="robot description (.toml or .urdf) instead of the episode's"
    )
    p.add_argument("--map", default=None, help="kitchen map name or folder instead of the episode's")
    p.add_argument(
        "--timezone",
        default="UTC",
        help="timezone of the human times in .log files, and of their episode (default: UTC)",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="store an episode even when its hands' TCP cannot be computed (none of an arm's joints "
        "are in the log); other refusals (plan outside the samples, unknown outcome, facility the "
        "map lacks) still refuse",
    )
    p.add_argument(
        "--jobs",
        type=_jobs,
        default=1,
        metavar="N",
        help="ingest N files at once in worker processes (default: 1); with an SQLite memory the workers "
        "segment and this process writes, a PostgreSQL memory takes N writers",
    )
    p.add_argument(
        "--robot-id",
        default="",
        metavar="ID",
        help="which robot of a fleet the episodes are from, stored with each (e.g. pr2-lab)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def _jobs(text: str) -> int:
    try:
        jobs = int(text)
    except ValueError:
        jobs = 0
    if jobs < 1:
        raise argparse.ArgumentTypeError(f"--jobs takes a whole number of processes, 1 or more, not {text!r}")
    return jobs


def _report_stored(path: Path, report) -> None:  # report: review_app.memory.IngestReport
    counts = ", ".join(f"{n} {t}" for t, n in sorted(report.record_counts.items()))
    verb = "replaced" if report.replaced else "stored"
    print(
        f"{path}: {verb} episode {report.episode_id}: {report.n_records} records ({counts or 'none'}), "
        f"{report.n_causal} causal events, {report.n_object_states} object states "
        f"[segment {report.segment_s:.2f} s, write {report.write_s:.2f} s]"
    )
    for w in report.warnings:
        print(f"{path}: warning: {w}", file=sys.stderr)


def _report_failed(path: Path, message: str) -> None:
    hint = ""
    if path.suffix.lower() in (".bag", ".db3", ".json"):
        hint = f" (convert it first: review-app import {path} --out {path.with_suffix('.mcap').name})"
    print(f"review-app ingest: {path}: {message}{hint}", file=sys.stderr)


def _ingest_log(memory, path: Path, args: argparse.Namespace):
    """Store a paper-format record log as one episode named after the file."""
    from review_app.episode import EpisodeMeta
    from review_app.memory import ingest_records, read_log

    records = read_log(path, tz=args.timezone, episode_id=path.stem)
    if not records:
        raise ReviewAppError(f"{path} holds no records")
    start = min(r.t_start for r in records)
    meta = EpisodeMeta(path.stem, args.robot or "pr2", args.map or "", "", "", start, args.timezone, "log")
    return ingest_records(
        memory, meta, records, replace=args.replace, source_path=path.resolve(), robot_id=args.robot_id
    )


def run(args: argparse.Namespace) -> int:
    from tqdm import tqdm

    from review_app.episode import read_episode
    from review_app.memory import Memory, ingest_episode
    from review_app.robot import load_robot
    from review_app.world import load_kitchen

    robot = load_robot(args.robot) if args.robot else None
    kitchen = load_kitchen(args.map) if args.map else None
    remote_logs = [str(f) for f in args.files if isinstance(f, EpisodeURL) and f.suffix.lower() == ".log"]
    if remote_logs:
        raise ReviewAppError(
            f"a .log record file is read from a folder, not a URL: {', '.join(remote_logs)} (copy it here first)"
        )
    missing = [str(f) for f in args.files if not f.is_file()]
    if missing:
        raise ReviewAppError(
            f"episode file not found: {', '.join(missing)} (a ROS 2 bag folder: review-app import it first)"
        )
    failed = 0
    serial = list(args.files)
    if args.jobs > 1:
        from review_app.cli.parallel_ingest import ingest_in_parallel

        serial = [f for f in args.files if f.suffix.lower() == ".log"]  # read as they are: no segmenting
        episodes = [f for f in args.files if f.suffix.lower() != ".log"]
        failed += ingest_in_parallel(
            args, episodes, report_stored=_report_stored, report_failed=_report_failed
        )
        if not serial:
            return 2 if failed else 0
    with Memory.open(args.memory) as memory:
        for path in serial:
            bar = tqdm(
                total=100,
                desc=path.name,
                file=sys.stderr,
                disable=args.quiet,
                leave=False,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| [{elapsed}]",
            )
            spans = {"segment": (10, 60), "write": (60, 100)}

            def progress(stage: str, done: int, total: int, bar=bar, spans=spans, path=path) -> None:
                lo, hi = spans.get(stage, (0, 100))
                bar.set_description_str(f"{path.name} ({stage})", refresh=False)
                bar.n = int(lo + (hi - lo) * (done / total if total else 1.0))
                bar.refresh()

            try:
                bar.set_description_str(f"{path.name} (read)")
                if path.suffix.lower() == ".log":
                    report = _ingest_log(memory, path, args)
                    bar.close()
                    print(
                        f"{path}: stored record log as episode {report.episode_id}: {report.n_records} records"
                    )
                    continue
                episode = read_episode(path)
                report = ingest_episode(
                    memory,
                    episode,
                    robot=robot,
                    kitchen=kitchen,
                    replace=args.replace,
                    source_path=path.resolve(),
                    progress=progress,
                    force=args.force,
                    robot_id=args.robot_id,
                )
            except ReviewAppError as exc:
                bar.close()
                _report_failed(path, str(exc))
                failed += 1
                continue
            bar.close()
            _report_stored(path, report)
    return 2 if failed else 0
