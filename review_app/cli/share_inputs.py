"""What ``export`` and ``clip`` share: the episode, memory, levels and data-folder options, and loading them."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from review_app.narrate import Levels
    from review_app.share import ShareInputs

__all__ = ["add_input_arguments", "levels_of", "load_inputs"]


def add_input_arguments(p: argparse.ArgumentParser) -> None:
    """The episode, memory, levels and data-folder options that ``export`` and ``clip`` share."""
    p.add_argument(
        "episode",
        help="episode file (.mcap), or with --memory the id of an episode in it (see `review-app episodes`)",
    )
    p.add_argument(
        "--memory",
        type=Path,
        default=None,
        help="episodic memory (.sqlite) to narrate from (default: the episode file ingested into a scratch memory)",
    )
    p.add_argument(
        "--levels",
        nargs=3,
        type=int,
        default=[2, 2, 2],
        metavar=("E", "A", "S"),
        help="narration levels: semantic, abstraction, specificity, each 1..3 (default 2 2 2)",
    )
    p.add_argument("--lang", default="en", help="template language (a folder of templates/, default en)")
    p.add_argument("--templates", type=Path, default=None, help="templates folder (default: the bundled one)")
    p.add_argument(
        "--robot",
        type=Path,
        default=None,
        help="robot description (.toml or .urdf); default: the episode's own",
    )
    p.add_argument(
        "--maps", type=Path, default=None, help="folder of kitchen maps (default: the bundled maps/)"
    )
    p.add_argument(
        "--scenes", type=Path, default=None, help="folder of scene geometry (default: the bundled scenes/)"
    )


def levels_of(values: list[int]) -> Levels:
    """``--levels E A S`` as :class:`Levels` (a bad level is a QueryError naming the range)."""
    from review_app.narrate import Levels

    return Levels(*values)


def load_inputs(args: argparse.Namespace) -> ShareInputs:
    """Episode, robot, kitchen and memory for ``args.episode`` (a scratch memory without ``--memory``)."""
    from review_app.share import load_share_inputs

    return load_share_inputs(
        args.episode,
        memory_path=args.memory,
        robot_path=args.robot,
        maps_dir=args.maps,
        scenes_dir=args.scenes,
    )
