"""``review-app import``: turn a ROS log or an ALFRED trajectory into an episode file."""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path

from review_app.errors import ReviewAppError, UnknownNameError
from review_app.world import available_kitchens

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "import",
        description=(
            "Read SOURCE (a ROS 1 .bag, a ROS 2 bag folder with sqlite3 or mcap storage, a plain .mcap "
            "file, or an ALFRED traj_data.json) and write it as a review_app episode (.mcap). ROS logs: "
            "joint states, base pose and gripper signals are read as the topic config names them; joint "
            "names the robot's URDF lacks are ignored and listed. ALFRED: the robot stands in for the "
            "agent, and a kitchen map is generated from the receptacles (maps/<name>/ and "
            "scenes/<name>.toml under --map, default: beside --out). Everything the import could not use "
            "is listed."
        ),
    )
    p.add_argument(
        "source", type=Path, metavar="SOURCE", help="the log: .bag, ROS 2 bag folder, .mcap or .json"
    )
    p.add_argument("--out", type=Path, required=True, metavar="FILE.mcap", help="episode file to write")
    p.add_argument(
        "--robot",
        type=Path,
        default=None,
        metavar="URDF|NAME",
        help="robot description: a .urdf, a .toml naming one, or a bundled name (pr2, ur5, panda, tiago, ...); "
        "default: the log's /robot_description topic when it has one, else the bundled PR2",
    )
    p.add_argument(
        "--package-path",
        type=Path,
        action="append",
        default=[],
        metavar="DIR",
        help="folder holding ROS packages, searched first for package:// meshes (repeatable; "
        "ROS_PACKAGE_PATH and AMENT_PREFIX_PATH are searched too)",
    )
    p.add_argument(
        "--map",
        default=None,
        metavar="MAPDIR",
        help="ROS logs: the kitchen map the episode happens in (a bundled name or a map folder); "
        "ALFRED: the folder to write the generated maps/ and scenes/ under",
    )
    p.add_argument(
        "--topics",
        type=Path,
        default=None,
        metavar="CONFIG",
        help="topic-mapping config for ROS logs (default: data/topics/pr2.toml)",
    )
    p.add_argument("--quiet", action="store_true", help="print only the warnings and the summary line")
    p.set_defaults(func=run)


def _check_map(ref: str) -> str:
    path = Path(ref)
    if path.is_dir():
        if not (path / "static_kitchen.toml").is_file():
            raise ReviewAppError(f"--map {ref}: the folder has no static_kitchen.toml")
        return str(path.resolve())
    known = available_kitchens()
    if ref not in known:
        raise UnknownNameError("kitchen", ref, known)
    return ref


def _robot_ref(robot: Path | None) -> str:
    """What the episode names as its robot: a bundled name as it is, a file by its absolute path."""
    if robot is None:
        return "pr2"
    if not robot.exists() and robot.suffix == "":
        return robot.name
    return str(robot.resolve())


def run(args: argparse.Namespace) -> int:
    from review_app.episode import write_episode
    from review_app.robot import load_robot

    source: Path = args.source
    out: Path = args.out
    if out.suffix != ".mcap":
        raise ReviewAppError(f"--out {out}: the episode file must end in .mcap")
    package_path = tuple(args.package_path)
    robot = load_robot(args.robot, package_path=package_path) if args.robot is not None else None
    robot_ref = _robot_ref(args.robot)
    if source.suffix == ".json":
        if args.topics is not None:
            raise ReviewAppError("--topics is for ROS logs; an ALFRED trajectory has no topics")
        from review_app.importers import import_alfred

        map_root = Path(args.map) if args.map else out.resolve().parent
        result = import_alfred(source, map_root=map_root, robot=robot or load_robot(), robot_ref=robot_ref)
    else:
        from review_app.importers import import_rosbag

        map_ref = _check_map(args.map) if args.map else ""
        result = import_rosbag(
            source,
            robot=robot,
            robot_ref=robot_ref,
            topics=args.topics,
            map_ref=map_ref,
            progress=sys.stderr.isatty(),
        )
    out.parent.mkdir(parents=True, exist_ok=True)
    episode = result.episode
    if result.robot_description:  # the robot came from the log: keep its URDF beside the episode
        urdf = out.with_suffix(".urdf")
        urdf.write_text(result.robot_description)
        episode = dataclasses.replace(episode, meta=dataclasses.replace(episode.meta, robot=urdf.name))
        print(f"robot: wrote the log's URDF to {urdf} (the episode names it as its robot)")
        if result.robot_config:  # its hands, found by whoever loads the URDF
            config = urdf.with_suffix(".toml")
            config.write_text(result.robot_config)
            print(f"robot: wrote its hands to {config}")
    write_episode(episode, out)
    lines = result.report.lines()
    if args.quiet:
        lines = [line for line in lines if line.startswith("warning:")]
    for line in lines:
        print(line)
    print(
        f"wrote {out}: {episode.n_samples} samples over {episode.duration_s:.2f} s, "
        f"{len(episode.joint_names)} joints, {len(episode.plan)} plan steps, {len(episode.warnings)} warnings"
    )
    return 0
