"""Nothing wrong is stored silently: what ingest (and info) warn about and refuse."""

from __future__ import annotations

import dataclasses
import math
import shutil
import sqlite3
from functools import cache
from pathlib import Path

import numpy as np
import pytest
from mcap_ros2.writer import Writer as Ros2Writer
from synthetic_episodes import EpisodeBuilder

from review_app.cli.program import main
from review_app.episode.mcap import write_episode
from review_app.episode.mcap.format import JOINT_STATE_MSGDEF, TF_MESSAGE_MSGDEF
from review_app.episode.model import Episode, PlanStep
from review_app.errors import DataFileError
from review_app.memory.store import Memory
from review_app.memory.validation import check_episode
from review_app.paths import data_dir
from review_app.robot import joint_report
from review_app.robot.model import Robot, load_robot
from review_app.world.kitchen import load_kitchen

T0 = 1490757888.0  # 2017-03-28 23:24:48 in New York


@cache
def robot() -> Robot:
    return load_robot()


@cache
def episode() -> Episode:
    """Drive to the sideboard, reach with the right hand, grasp, lift: about 7 s at 100 Hz."""
    b = EpisodeBuilder(robot(), t0=T0, episode_id="ep1")
    b.wait(0.3)
    t = b.t
    b.drive(3.4, 6.5, 0.0, 1.5)
    b.step("move", ("robot", "controltable", "sideboard"), t)
    t = b.t
    b.move_arm("right", {"r_shoulder_pan_joint": -0.4, "r_elbow_flex_joint": -0.5}, 2.0)
    b.put_object("vitaliscereal", b.tcp_now("right"))
    b.grasp("right", "vitaliscereal")
    b.move_arm("right", {"r_shoulder_lift_joint": -0.2, "r_elbow_flex_joint": -1.2}, 2.0)
    b.step("grasp", ("robot", "right", "sideboard", "vitaliscereal"), t)
    b.wait(0.3)
    return b.build()


def renamed(ep: Episode, names: dict[str, str]) -> Episode:
    return dataclasses.replace(ep, joint_names=tuple(names.get(n, n) for n in ep.joint_names))


def write(tmp_path: Path, ep: Episode, name: str = "ep.mcap") -> Path:
    path = tmp_path / name
    write_episode(ep, path)  # the project's writer stores what it is given
    return path


def ingest(capsys, *args: str) -> tuple[int, str, str]:
    code = main(["ingest", "--quiet", *args])
    out, err = capsys.readouterr()
    return code, out, err


def stored(memory: Path) -> list[str]:
    with Memory.open(memory) as m:
        return [e.episode_id for e in m.episodes()]


# ------------------------------------------------------------------ joints
def test_renamed_torso_is_warned_about_at_ingest_and_in_info(tmp_path, capsys):
    path = write(tmp_path, renamed(episode(), {"torso_lift_joint": "torso_lift"}))
    code, out, err = ingest(capsys, str(path), "--memory", str(tmp_path / "m.db"))
    assert code == 0 and "stored episode ep1" in out
    assert "1 joint in the log that the URDF pr2.urdf lacks, ignored: torso_lift" in err
    assert "joint of the URDF pr2.urdf not in the log, held at its default value: torso_lift_joint = 0" in err
    assert (
        "the right and left hands' positions are computed with torso_lift_joint at its default value" in err
    )
    assert main(["info", str(path)]) == 0
    info = capsys.readouterr().out
    assert "! 1 joint in the log that the URDF pr2.urdf lacks, ignored: torso_lift" in info
    assert "held at its default value: torso_lift_joint = 0" in info


def test_a_log_with_the_urdfs_joints_gets_no_joint_warnings():
    report = joint_report(robot(), episode().joint_names)
    assert report.warnings() == [] and report.refusal() == ""
    assert check_episode(episode(), robot(), load_kitchen("armar3")).messages() == []


def test_hands_that_cannot_be_placed_are_refused_unless_forced(tmp_path, capsys):
    ep = episode()
    names = {n: f"arm/{n}" for n in ep.joint_names if n[:2] in ("r_", "l_")}
    path = write(tmp_path, renamed(ep, names))
    memory = tmp_path / "m.db"
    code, out, err = ingest(capsys, str(path), "--memory", str(memory))
    assert code == 2 and out == ""
    assert "episode 'ep1' refused, nothing stored" in err
    assert "the right and left hands' TCP cannot be computed: the log has none of their arm joints" in err
    assert "(the log's joints the URDF lacks: arm/l_" in err and "--force stores it anyway" in err
    assert stored(memory) == []
    code, out, err = ingest(capsys, str(path), "--memory", str(memory), "--force")
    assert code == 0 and "stored episode ep1" in out
    assert "stored anyway (--force): the right and left hands' TCP cannot be computed" in err
    assert "no grasp or release records for the right hand: the log lacks its gripper joint" in err
    assert stored(memory) == ["ep1"]


def test_info_says_what_ingest_would_refuse(tmp_path, capsys):
    ep = episode()
    path = write(tmp_path, renamed(ep, {n: n.upper() for n in ep.joint_names}))
    assert main(["info", str(path)]) == 0
    info = capsys.readouterr().out
    assert "! ingest refuses it unless --force: the right and left hands' TCP cannot be computed" in info
    assert "20 joints in the log that the URDF pr2.urdf lacks, ignored: TORSO_LIFT_JOINT" in info


# -------------------------------------------------------------------- plan
def test_a_plan_longer_than_its_one_sample_episode_is_refused(tmp_path, capsys):
    ep = episode()
    one = Episode(
        ep.meta,
        ep.t[:1],
        ep.joint_names,
        ep.joint_positions[:1],
        ep.base_poses[:1],
        plan=(PlanStep("move", ("robot", "controltable", "sideboard"), T0, T0 + 32.0),),
    )
    path = write(tmp_path, one)
    memory = tmp_path / "m.db"
    code, _, err = ingest(capsys, str(path), "--memory", str(memory))
    assert code == 2
    assert (
        "1 plan step outside the episode's samples: plan step 1 move(robot, controltable, sideboard) "
        "runs 23:24:48.000 .. 23:25:20.000 (32.000 s); the joint states cover only 23:24:48.000 .. "
        "23:24:48.000 (1 sample, 0.000 s; 2017-03-28, America/New_York)"
    ) in err
    assert stored(memory) == []


def test_a_step_ending_with_the_last_sample_is_accepted():
    ep = episode()
    assert ep.plan[-1].t_stop <= ep.t_stop
    assert check_episode(ep, robot(), load_kitchen("armar3")).refusals == ()


def test_an_outcome_outside_the_enum_is_refused_naming_the_valid_ones(tmp_path, capsys):
    ep = episode()
    bad = dataclasses.replace(ep, plan=(ep.plan[0], dataclasses.replace(ep.plan[1], outcome="exploded")))
    memory = tmp_path / "m.db"
    code, _, err = ingest(capsys, str(write(tmp_path, bad)), "--memory", str(memory))
    assert code == 2
    assert (
        "plan outcome not in the schema's enum (success, failure, aborted): plan step 2 "
        "grasp(robot, right, sideboard, vitaliscereal) has 'exploded'"
    ) in err
    assert stored(memory) == []


def test_a_facility_the_map_lacks_is_refused_naming_the_map_and_its_facilities(tmp_path, capsys):
    ep = episode()
    step = dataclasses.replace(ep.plan[1], parameters=("robot", "right", "pantry", "vitaliscereal"))
    memory = tmp_path / "m.db"
    code, _, err = ingest(
        capsys,
        str(write(tmp_path, dataclasses.replace(ep, plan=(ep.plan[0], step)))),
        "--memory",
        str(memory),
    )
    assert code == 2
    map_file = data_dir("maps") / "armar3" / "static_kitchen.toml"
    assert f"the map armar3 ({map_file}) lacks a facility the plan uses: 'pantry' (plan step 2 " in err
    assert "as location); the map has: controltable, dishwasher, fridge, placesetting1, sideboard," in err
    assert stored(memory) == []


def test_an_unknown_timezone_is_refused_with_the_plan_times_in_utc(tmp_path, capsys):
    ep = episode()
    bad = dataclasses.replace(
        ep,
        meta=dataclasses.replace(ep.meta, timezone="Mars/Olympus"),
        plan=(dataclasses.replace(ep.plan[0], t_stop=ep.t_stop + 60.0),),
    )
    memory = tmp_path / "m.db"
    code, _, err = ingest(capsys, str(write(tmp_path, bad)), "--memory", str(memory))
    assert code == 2
    assert (
        "  - the episode's unknown timezone 'Mars/Olympus' (use an IANA name such as Europe/Berlin or UTC)"
        in err
    )
    assert "the joint states cover only 03:24:48.000 .. " in err and "2017-03-29, UTC)" in err
    assert stored(memory) == []
    assert main(["info", str(tmp_path / "ep.mcap")]) == 0  # the file is still described, its times in UTC
    info = capsys.readouterr().out
    assert "2017-03-29T03:24:48.000+00:00" in info and "unknown timezone 'Mars/Olympus'" in info


def test_every_problem_is_listed_in_one_refusal(tmp_path, capsys):
    ep = episode()
    steps = (dataclasses.replace(ep.plan[0], outcome="ok", t_stop=ep.t_stop + 60.0),)
    code, _, err = ingest(
        capsys, str(write(tmp_path, dataclasses.replace(ep, plan=steps))), "--memory", str(tmp_path / "m.db")
    )
    assert code == 2
    assert "refused, nothing stored:\n  - 1 plan step outside" in err
    assert "\n  - plan outcome not in the schema's enum" in err


# --------------------------------------------------------------------- map
def _copy_map(tmp_path: Path, name: str = "mykitchen") -> Path:
    root = tmp_path / "kitchens"
    shutil.copytree(data_dir("maps") / "armar3", root / "maps" / name)
    (root / "scenes").mkdir()
    shutil.copy(data_dir("scenes") / "armar3.toml", root / "scenes" / f"{name}.toml")
    return root / "maps" / name


def test_a_map_with_non_finite_values_is_refused_naming_file_and_field(tmp_path, capsys):
    folder = _copy_map(tmp_path)
    doc = folder / "static_kitchen.toml"
    doc.write_text(doc.read_text().replace("fridge = [4050, 9260]", "fridge = [nan, inf]"))
    with pytest.raises(
        DataFileError,
        match=r"static_kitchen.toml: facility 'fridge': expected 2 finite numbers, got \[nan, inf\]",
    ):
        load_kitchen(str(folder))
    code, _, err = ingest(
        capsys, str(write(tmp_path, episode())), "--memory", str(tmp_path / "m.db"), "--map", str(folder)
    )
    assert code == 2 and f"{doc}: facility 'fridge': expected 2 finite numbers, got [nan, inf]" in err
    assert not (tmp_path / "m.db").exists() or stored(tmp_path / "m.db") == []


def test_a_scene_with_a_non_finite_angle_is_refused(tmp_path):
    folder = _copy_map(tmp_path)
    scene = folder.parent.parent / "scenes" / "mykitchen.toml"
    text = scene.read_text()
    assert "yaw_deg" in text
    scene.write_text(text.replace("yaw_deg = ", "yaw_deg = inf #", 1))
    with pytest.raises(
        DataFileError,
        match=r"mykitchen.toml: \[facilities\.\w+\]: field 'yaw_deg' must be a finite number, got inf",
    ):
        load_kitchen(str(folder))


def test_the_memory_records_the_map_it_was_segmented_with(tmp_path, capsys):
    folder = _copy_map(tmp_path)
    path = write(tmp_path, episode())  # its metadata names armar3
    memory = tmp_path / "m.db"
    assert ingest(capsys, str(path), "--memory", str(memory), "--map", str(folder))[0] == 0
    with Memory.open(memory) as m:
        assert [e.map for e in m.episodes()] == [str(folder.resolve())]
    no_map = write(
        tmp_path, dataclasses.replace(episode(), meta=dataclasses.replace(episode().meta, map="")), "b.mcap"
    )
    code, _, err = ingest(capsys, str(no_map), "--memory", str(memory), "--map", "armar3", "--replace")
    assert code == 0
    with Memory.open(memory) as m:
        assert [e.map for e in m.episodes()] == ["armar3"]
    code, _, err = ingest(capsys, str(no_map), "--memory", str(memory), "--replace")
    assert code == 0 and "no map: the episode names none and none was given" in err
    with Memory.open(memory) as m:
        assert [e.map for e in m.episodes()] == [""]
        ranges = {r.range for r in m.query(types=["endEffector"])}
    assert ranges == {""}


# ---------------------------------------------------------------- NaN, inf
def _ros2_episode(path: Path, rows: np.ndarray, poses: np.ndarray, names: tuple[str, ...]) -> None:
    """A ROS 2 recording (the standard writer: ours refuses NaN) with one /joint_states and /tf per row."""
    with path.open("wb") as f:
        w = Ros2Writer(f)
        js = w.register_msgdef("sensor_msgs/msg/JointState", JOINT_STATE_MSGDEF)
        tf = w.register_msgdef("tf2_msgs/msg/TFMessage", TF_MESSAGE_MSGDEF)
        for i, (row, (x, y, th)) in enumerate(zip(rows, poses, strict=True)):
            ns = int(T0 * 1e9) + i * 10_000_000
            stamp = {"sec": ns // 10**9, "nanosec": ns % 10**9}
            w.write_message(
                "/joint_states",
                js,
                {
                    "header": {"stamp": stamp, "frame_id": ""},
                    "name": list(names),
                    "position": [float(v) for v in row],
                },
                log_time=ns,
            )
            transform = {
                "header": {"stamp": stamp, "frame_id": "map"},
                "child_frame_id": "base_footprint",
                "transform": {
                    "translation": {"x": x, "y": y, "z": 0.0},
                    "rotation": {"x": 0.0, "y": 0.0, "z": math.sin(th / 2), "w": math.cos(th / 2)},
                },
            }
            w.write_message("/tf", tf, {"transforms": [transform]}, log_time=ns)
        w.finish()


def test_nan_and_inf_are_filled_and_reported_by_info_and_ingest(tmp_path, capsys):
    names = robot().required_joints
    rows = np.tile(np.linspace(0.0, 0.3, 50)[:, None], (1, len(names)))
    poses = np.column_stack([np.linspace(3.0, 3.5, 50), np.full(50, 6.5), np.zeros(50)])
    rows[10, 0], rows[11, 0], rows[20, 5] = np.nan, np.inf, -np.inf
    poses[30, 0] = np.nan
    path = tmp_path / "nan.mcap"
    _ros2_episode(path, rows, poses, names)
    assert main(["info", str(path)]) == 0
    info = capsys.readouterr().out
    assert (
        f"! nan.mcap: /joint_states: joint positions that were NaN or infinite, interpolated from their "
        f"neighbours: {names[5]} (1), {names[0]} (2)"
    ) in info or (f"interpolated from their neighbours: {names[0]} (2), {names[5]} (1)" in info)
    assert (
        "! nan.mcap: /tf: base poses that were NaN or infinite, interpolated from their neighbours: map -> base_footprint (1)"
        in info
    )
    code, out, err = ingest(capsys, str(path), "--memory", str(tmp_path / "m.db"), "--map", "armar3")
    assert code == 0 and "stored episode nan" in out
    assert "warning: nan.mcap: /joint_states: joint positions that were NaN or infinite" in err
    assert "warning: nan.mcap: /tf: base poses that were NaN or infinite" in err


def test_a_log_with_no_finite_base_pose_is_refused(tmp_path, capsys):
    names = robot().required_joints
    poses = np.full((5, 3), np.nan)
    path = tmp_path / "nobase.mcap"
    _ros2_episode(path, np.zeros((5, len(names))), poses, names)
    assert main(["info", str(path)]) == 2
    assert (
        "nobase.mcap: no usable base pose in /tf: all 5 transforms map -> base_footprint have NaN or infinite values"
    ) in capsys.readouterr().err


def test_a_memory_file_is_untouched_by_a_refused_episode(tmp_path, capsys):
    memory = tmp_path / "m.db"
    assert ingest(capsys, str(write(tmp_path, episode())), "--memory", str(memory))[0] == 0
    before = sqlite3.connect(memory).execute("SELECT COUNT(*) FROM records").fetchone()
    ep = dataclasses.replace(episode(), meta=dataclasses.replace(episode().meta, episode_id="ep2"))
    bad = dataclasses.replace(ep, plan=(dataclasses.replace(ep.plan[0], outcome="maybe"),))
    assert ingest(capsys, str(write(tmp_path, bad, "bad.mcap")), "--memory", str(memory))[0] == 2
    assert stored(memory) == ["ep1"]
    assert sqlite3.connect(memory).execute("SELECT COUNT(*) FROM records").fetchone() == before
