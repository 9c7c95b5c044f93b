"""Log import: speed against ``rosbags`` alone, and ALFRED narration coverage.

* **Speed**: messages per second of ``import_rosbag`` on the real PR2 bag
  (decoding, alignment, base pose, joint mapping) against reading and
  decoding the topics the import read with ``rosbags`` alone, the limit. The
  two run interleaved, in turns (ABBA), ``repeats`` pairs; the figure is the
  median of the pairs' ratios in CPU time (what another process on the same
  cores does to one run it does to its pair: CPU time is what is left of
  that), with the median in wall time, the best-of ratio and the spread
  beside it. Then the same for the Gazebo PR2 bag.
* **Coverage**: for each ALFRED sample, each plan step and each of the three
  annotators' step sentences, the objects, receptacles and turns the sentence
  names (found with the word lists in ``data/alfred.toml``) and the share of
  them the plan-level narration (E=2, A=2, S=2) of the same step also names.
  Turns are also counted against the primitive-level narration (E=3), where
  the base's turns are told.
"""

from __future__ import annotations

import math
import re
import statistics
import tempfile
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import Any

from review_app.paths import data_dir, realdata_dir
from review_app.world import read_toml

__all__ = ["REAL_BAG", "ALFRED_DIR", "coverage", "run", "side_by_side"]

REAL_BAG = realdata_dir() / "pr2_pr1012_sensors.bag"
ALFRED_DIR = realdata_dir() / "alfred"

_TURN_ANN = re.compile(
    r"\b(?:turn|turns|turned|turning|rotate|make|hang|go|head|veer)\b(?:\s+\w+){0,2}?\s+(left|right|around)\b"
)
_TURN_NARR = re.compile(r"\b(?:turn|turned|rotated|rotate)\b[^.]*?\b(left|right|around)\b")


def _rosbags_alone(path: Path, topics: set[str], *, stock_types: bool = False) -> int:
    """Read and decode ``topics`` of ``path`` with rosbags alone; the number of messages."""
    from rosbags.highlevel import AnyReader

    n = 0
    if stock_types:  # old definitions AnyReader refuses: rosbags' ROS 1 reader and the standard types
        from rosbags.rosbag1 import Reader
        from rosbags.typesys import Stores, get_typestore

        store = get_typestore(Stores.ROS1_NOETIC)
        with Reader(path) as bag:
            conns = [c for c in bag.connections if c.topic in topics]
            for conn, _, raw in bag.messages(connections=conns):
                store.deserialize_ros1(raw, conn.msgtype)
                n += 1
        return n
    with AnyReader([path]) as reader:
        conns = [c for c in reader.connections if c.topic in topics]
        for conn, _, raw in reader.messages(connections=conns):
            reader.deserialize(raw, conn.msgtype)
            n += 1
    return n


def _timed(fn: Callable[[], int], times: int = 1) -> tuple[int, float, float]:
    """``fn()`` run ``times`` times: the sum of its results, the wall seconds and the CPU seconds (this process)."""
    w0, c0 = time.perf_counter(), time.process_time()
    n = sum(fn() for _ in range(times))
    return n, time.perf_counter() - w0, time.process_time() - c0


#: The least CPU seconds of one timed run (a small log's import is run several times in one).
MIN_RUN_S = 0.3


def side_by_side(ours: Callable[[], int], alone: Callable[[], int], *, repeats: int) -> dict[str, float]:
    """Interleaved runs of the import (``ours``) and rosbags alone (``alone``), each returning its message
    count: messages per second of each and their ratio (import / alone), per pair, in turns ABBA.

    ``ratio`` is the median of the pairs' CPU-time ratios; ``ratio_wall`` the median in wall time;
    ``ratio_best`` the ratio of the fastest run of each (wall); ``ratio_min``/``ratio_max`` the spread (CPU).
    """
    # warm (type stores, imports, the file in the page cache); a run of a small log is repeated
    # to last about MIN_RUN_S, so the timer's and the scheduler's jitter are a small part of it
    slowest = max(_timed(ours)[2], _timed(alone)[2])
    times = max(1, math.ceil(MIN_RUN_S / max(slowest, 1e-3)))
    pairs: list[tuple[tuple[int, float, float], tuple[int, float, float]]] = []
    for k in range(repeats):
        if k % 2 == 0:
            a = _timed(alone, times)
            o = _timed(ours, times)
        else:
            o = _timed(ours, times)
            a = _timed(alone, times)
        pairs.append((o, a))
    cpu = [(o[0] / o[2]) / (a[0] / a[2]) for o, a in pairs]
    wall = [(o[0] / o[1]) / (a[0] / a[1]) for o, a in pairs]
    best_o = min(pairs, key=lambda p: p[0][1])[0]
    best_a = min(pairs, key=lambda p: p[1][1])[1]
    return {
        "ratio": statistics.median(cpu),
        "ratio_wall": statistics.median(wall),
        "ratio_best": (best_o[0] / best_o[1]) / (best_a[0] / best_a[1]),
        "ratio_min": min(cpu),
        "ratio_max": max(cpu),
        "import_msgs_per_s": statistics.median(o[0] / o[2] for o, _ in pairs),
        "rosbags_alone_msgs_per_s": statistics.median(a[0] / a[2] for _, a in pairs),
        "import_cpu_s": statistics.median(o[2] / times for o, _ in pairs),
        "messages": float(pairs[0][0][0] // times),
        "repeats": float(repeats),
    }


#: Logs of other robots and sources (issue 17), each against rosbags reading the topics the import read.
OTHER_BAGS = ("rsp_pr2_joint_states_6s.bag",)


def _messages_imported(bag: Path, robot: Any) -> int:
    from review_app.importers import import_rosbag

    return import_rosbag(bag, robot=robot).report.messages_read


def _other_robot_speeds(repeats: int) -> dict[str, float | str]:
    """Import vs rosbags alone on the Gazebo PR2 bag (``joint_states``, old definitions; rosbags' AnyReader cannot open the Panda bag)."""
    from review_app.importers import import_rosbag
    from review_app.robot import load_robot

    robot = load_robot()  # loaded once, as for the real PR2 bag: the figure is the log's reading
    out: dict[str, float | str] = {}
    for name in OTHER_BAGS:
        bag = realdata_dir() / name
        if not bag.is_file():
            continue
        key = name.split(".")[0]
        used = {tp for tp, _, _ in import_rosbag(bag, robot=robot).report.topics_used}
        fig = side_by_side(
            partial(_messages_imported, bag, robot),
            partial(_rosbags_alone, bag, used, stock_types=True),
            repeats=repeats,
        )
        out[f"{key}_import_to_rosbags_ratio"] = fig["ratio"]
        out[f"{key}_import_to_rosbags_ratio_wall"] = fig["ratio_wall"]
        out[f"{key}_import_to_rosbags_ratio_best"] = fig["ratio_best"]
        out[f"{key}_import_to_rosbags_ratio_min"] = fig["ratio_min"]
        out[f"{key}_import_to_rosbags_ratio_max"] = fig["ratio_max"]
        out[f"{key}_import_cpu_s"] = fig["import_cpu_s"]
    return out


def _speed(quick: bool) -> dict[str, float | str]:
    from review_app.importers import import_rosbag, load_topic_config
    from review_app.robot import load_robot

    robot = load_robot()
    config = load_topic_config()
    repeats = 3 if quick else 9
    with tempfile.TemporaryDirectory() as tmp:
        bag = REAL_BAG
        what = "real PR2 bag pr2_pr1012_sensors.bag"
        if not bag.is_file():  # a synthetic bag stands in
            bag = _synthetic_bag(Path(tmp) / "pick.bag")
            what = "synthetic PR2 pick bag"
        used = {tp for tp, _, _ in import_rosbag(bag, robot=robot, topics=config).report.topics_used}
        fig = side_by_side(
            lambda: import_rosbag(bag, robot=robot, topics=config).report.messages_read,
            lambda: _rosbags_alone(bag, used),
            repeats=repeats,
        )
    return {
        "import_msgs_per_s": fig["import_msgs_per_s"],
        "rosbags_alone_msgs_per_s": fig["rosbags_alone_msgs_per_s"],
        "import_to_rosbags_ratio": fig["ratio"],
        "import_to_rosbags_ratio_wall": fig["ratio_wall"],
        "import_to_rosbags_ratio_best": fig["ratio_best"],
        "import_to_rosbags_ratio_min": fig["ratio_min"],
        "import_to_rosbags_ratio_max": fig["ratio_max"],
        "import_repeats": fig["repeats"],
        "import_messages": fig["messages"],
        "import_cpu_s": fig["import_cpu_s"],
        "import_source": what,
        **_other_robot_speeds(repeats),
    }


def _synthetic_bag(path: Path) -> Path:
    import numpy as np
    from rosbags.rosbag1 import Writer
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS1_NOETIC)
    T = store.types
    with Writer(path) as writer:
        conn = writer.add_connection("/joint_states", "sensor_msgs/msg/JointState", typestore=store)
        for k in range(2000):
            ts = 1_700_000_000 + k * 0.01
            sec = int(ts)
            msg = T["sensor_msgs/msg/JointState"](
                header=T["std_msgs/msg/Header"](
                    seq=k,
                    stamp=T["builtin_interfaces/msg/Time"](sec=sec, nanosec=int((ts - sec) * 1e9)),
                    frame_id="",
                ),
                name=["torso_lift_joint", "r_gripper_l_finger_joint"],
                position=np.array([0.1, 0.5]),
                velocity=np.zeros(0),
                effort=np.zeros(0),
            )
            writer.write(conn, int(ts * 1e9), store.serialize_ros1(msg, "sensor_msgs/msg/JointState"))
    return path


# ------------------------------------------------------------------ coverage
def _lexicon() -> dict[str, dict[str, re.Pattern[str]]]:
    doc = read_toml(data_dir("data") / "alfred.toml").get("words", {})
    out: dict[str, dict[str, re.Pattern[str]]] = {}
    for category in ("objects", "receptacles"):
        out[category] = {
            concept: re.compile(
                r"\b(?:"
                + "|".join(re.escape(p) for p in sorted(phrases, key=len, reverse=True))
                + r")(?:e?s)?\b"
            )
            for concept, phrases in doc.get(category, {}).items()
        }
    return out


def _concepts(
    text: str, lexicon: dict[str, dict[str, re.Pattern[str]]], turn_pattern: re.Pattern[str]
) -> dict[str, set[str]]:
    low = text.lower()
    found = {cat: {c for c, pat in pats.items() if pat.search(low)} for cat, pats in lexicon.items()}
    found["turns"] = set(turn_pattern.findall(low))
    return found


def coverage(traj_path: Path, *, work_dir: Path) -> dict[str, Any]:
    """Per-category counts of annotator concepts and those the narration also says."""
    import json

    from review_app.importers import import_alfred
    from review_app.memory import segment_episode
    from review_app.narrate import Levels, narrate_records
    from review_app.robot import load_robot
    from review_app.world import load_kitchen

    robot = load_robot()
    doc = json.loads(traj_path.read_text())
    result = import_alfred(traj_path, map_root=work_dir, robot=robot)
    ep = result.episode
    kitchen = load_kitchen(ep.meta.map)
    records = segment_episode(ep, robot, kitchen)
    plan_segments = narrate_records(records, kitchen, Levels(2, 2, 2), object_states=ep.objects)
    primitive_segments = narrate_records(records, kitchen, Levels(3, 2, 2), object_states=ep.objects)
    lexicon = _lexicon()
    spans: dict[int, tuple[float, float]] = {}
    for step, src in zip(ep.plan, result.report.plan_sources, strict=True):
        a, b = spans.get(src, (step.t_start, step.t_stop))
        spans[src] = (min(a, step.t_start), max(b, step.t_stop))

    def told(segments: list[Any], span: tuple[float, float]) -> str:
        a, b = span
        # a segment belongs to the step it overlaps most
        return " ".join(
            s.text
            for s in segments
            if min(s.t_stop, b) - max(s.t_start, a) > 0.5 * (s.t_stop - s.t_start)
            or (s.t_start >= a and s.t_stop <= b)
        )

    counts = {k: [0, 0] for k in ("objects", "receptacles", "turns", "turns_primitive")}
    steps_told = 0
    for idx, span in sorted(spans.items()):
        plan_text = told(plan_segments, span)
        prim_text = told(primitive_segments, span)
        steps_told += bool(plan_text)
        ours = _concepts(plan_text, lexicon, _TURN_NARR)
        ours_prim = _concepts(prim_text, lexicon, _TURN_NARR)
        for ann in doc.get("turk_annotations", {}).get("anns", []):
            descs = ann.get("high_descs", [])
            if idx >= len(descs):
                continue
            theirs = _concepts(descs[idx], lexicon, _TURN_ANN)
            for cat in ("objects", "receptacles", "turns"):
                counts[cat][0] += len(theirs[cat])
                counts[cat][1] += len(theirs[cat] & ours[cat])
            counts["turns_primitive"][0] += len(theirs["turns"])
            counts["turns_primitive"][1] += len(theirs["turns"] & ours_prim["turns"])
    return {"counts": counts, "steps": len(spans), "steps_told": steps_told, "plan_steps": len(ep.plan)}


def _coverage_figures(quick: bool) -> dict[str, float | str]:
    samples = sorted(ALFRED_DIR.glob("*.traj_data.json")) if ALFRED_DIR.is_dir() else []
    if quick:
        samples = samples[:1]
    if not samples:
        return {"alfred_note": f"no ALFRED samples in {ALFRED_DIR}"}
    totals = {k: [0, 0] for k in ("objects", "receptacles", "turns", "turns_primitive")}
    steps = told = 0
    with tempfile.TemporaryDirectory() as tmp:
        for sample in samples:
            res = coverage(sample, work_dir=Path(tmp))
            steps += res["steps"]
            told += res["steps_told"]
            for k, (n, hit) in res["counts"].items():
                totals[k][0] += n
                totals[k][1] += hit
    out: dict[str, float | str] = {
        "alfred_samples": float(len(samples)),
        "alfred_steps_narrated_fraction": told / steps if steps else 0.0,
    }
    all_n = all_hit = 0
    for k, (n, hit) in totals.items():
        out[f"alfred_{k}_named_by_annotators"] = float(n)
        out[f"alfred_{k}_coverage_fraction"] = hit / n if n else 0.0
        if k != "turns_primitive":
            all_n += n
            all_hit += hit
    out["alfred_plan_level_coverage_fraction"] = all_hit / all_n if all_n else 0.0
    return out


def run(*, quick: bool = False) -> dict[str, float | str]:
    figures = _speed(quick)
    figures.update(_coverage_figures(quick))
    return figures
