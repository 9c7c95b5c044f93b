"""Log import: speed against ``rosbags`` alone, and ALFRED narration coverage.

* **Speed**: messages per second of ``import_rosbag`` on the real PR2 bag
  (decoding, alignment, base pose, joint mapping) against reading and
  decoding the same topics with ``rosbags`` alone, the limit, as a ratio from
  one run (best of a few repeats each).
* **Coverage**: for each ALFRED sample, each plan step and each of the three
  annotators' step sentences, the objects, receptacles and turns the sentence
  names (found with the word lists in ``data/alfred.toml``) and the share of
  them the plan-level narration (E=2, A=2, S=2) of the same step also names.
  Turns are also counted against the primitive-level narration (E=3), where
  the base's turns are told.
"""

from __future__ import annotations

import re
import tempfile
import time
from pathlib import Path
from typing import Any

from review_app.paths import data_dir, realdata_dir
from review_app.world import read_toml

__all__ = ["REAL_BAG", "ALFRED_DIR", "coverage", "run"]

REAL_BAG = realdata_dir() / "pr2_pr1012_sensors.bag"
ALFRED_DIR = realdata_dir() / "alfred"

_TURN_ANN = re.compile(
    r"\b(?:turn|turns|turned|turning|rotate|make|hang|go|head|veer)\b(?:\s+\w+){0,2}?\s+(left|right|around)\b"
)
_TURN_NARR = re.compile(r"\b(?:turn|turned|rotated|rotate)\b[^.]*?\b(left|right|around)\b")


def _rosbags_alone(path: Path, topics: set[str], *, stock_types: bool = False) -> tuple[int, float]:
    from rosbags.highlevel import AnyReader

    t0 = time.perf_counter()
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
        return n, time.perf_counter() - t0
    with AnyReader([path]) as reader:
        conns = [c for c in reader.connections if c.topic in topics]
        for conn, _, raw in reader.messages(connections=conns):
            reader.deserialize(raw, conn.msgtype)
            n += 1
    return n, time.perf_counter() - t0


#: Logs of other robots and sources (issue 17), each against rosbags reading the topics the import read.
OTHER_BAGS = ("rsp_pr2_joint_states_6s.bag",)


def _other_robot_speeds(repeats: int) -> dict[str, float | str]:
    """Import vs rosbags alone on the Gazebo PR2 bag (``joint_states``, old definitions; rosbags' AnyReader cannot open the Panda bag)."""
    from review_app.importers import import_rosbag

    out: dict[str, float | str] = {}
    for name in OTHER_BAGS:
        bag = realdata_dir() / name
        if not bag.is_file():
            continue
        key = name.split(".")[0]
        ours, alone = [], []
        n_ours = n_alone = 0
        for _ in range(repeats):
            t0 = time.perf_counter()
            result = import_rosbag(bag)
            ours.append(time.perf_counter() - t0)
            n_ours = result.report.messages_read
            n_alone, dt = _rosbags_alone(
                bag, {tp for tp, _, _ in result.report.topics_used}, stock_types=True
            )
            alone.append(dt)
        out[f"{key}_import_to_rosbags_ratio"] = (n_ours / min(ours)) / (n_alone / min(alone))
        out[f"{key}_import_s"] = min(ours)
    return out


def _speed(quick: bool) -> dict[str, float | str]:
    from review_app.importers import import_rosbag, load_topic_config
    from review_app.robot import load_robot

    robot = load_robot()
    config = load_topic_config()
    with tempfile.TemporaryDirectory() as tmp:
        bag = REAL_BAG
        what = "real PR2 bag pr2_pr1012_sensors.bag"
        if not bag.is_file():  # a synthetic bag stands in
            bag = _synthetic_bag(Path(tmp) / "pick.bag")
            what = "synthetic PR2 pick bag"
        repeats = 1 if quick else 3
        ours, alone = [], []
        n_ours = n_alone = 0
        for _ in range(repeats):
            n_alone, dt = _rosbags_alone(bag, config.wanted_topics)
            alone.append(dt)
            t0 = time.perf_counter()
            result = import_rosbag(bag, robot=robot, topics=config)
            ours.append(time.perf_counter() - t0)
            n_ours = result.report.messages_read
    ours_rate = n_ours / min(ours)
    alone_rate = n_alone / min(alone)
    return {
        "import_msgs_per_s": ours_rate,
        "rosbags_alone_msgs_per_s": alone_rate,
        "import_to_rosbags_ratio": ours_rate / alone_rate,
        "import_messages": float(n_ours),
        "import_s": min(ours),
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
