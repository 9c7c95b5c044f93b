"""Real robot logs all the way through (issue 17): import, info, ingest, narrate, where and what `serve` opens.

On the files of tests/data (see its README): the Gazebo PR2 bag (simulation time, topic without a
slash), the real PR2 bag with the robot's own jsk URDF (package:// meshes, one not to be found), the
Panda log with its URDF in the bag, and the UR5's JointTrajectory commands. None names a map. The
browser side is tests/test_app_real_logs.py.
"""

from __future__ import annotations

import dataclasses
import io
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from review_app.clock import WALL_CLOCK_FROM_S, elapsed_text, has_wall_clock, shown_time

DATA = Path(__file__).resolve().parent / "data"


def _cli(*args: str, ok: bool = True) -> subprocess.CompletedProcess[str]:
    out = subprocess.run(
        [sys.executable, "-m", "review_app.cli", *args], capture_output=True, text=True, timeout=300
    )
    if ok:
        assert out.returncode == 0, out.stderr
    return out


@pytest.fixture(scope="module")
def imported(tmp_path_factory) -> dict[str, Path]:
    """Each real log imported by the CLI as a new user would, no --map given."""
    out = tmp_path_factory.mktemp("real")
    cases = {
        "gazebo": ("rsp_pr2_joint_states_6s.bag",),
        "pr2_jsk": ("pr2_pr1012_sensors.bag", "--robot", str(DATA / "pr1012_jsk.urdf")),
        "panda": ("panda_sim_arm.bag",),
        "ur5": ("ur5_trajectory.bag", "--robot", "ur5"),
    }
    files = {}
    for name, (bag, *extra) in cases.items():
        files[name] = out / f"{name}.mcap"
        _cli("import", str(DATA / bag), "--out", str(files[name]), "--quiet", *extra)
    return files


# ------------------------------------------------------------------------------ the clock rule
def test_the_clock_rule_before_2000_is_elapsed_time():
    assert not has_wall_clock(291.5) and not has_wall_clock(WALL_CLOCK_FROM_S - 1)
    assert has_wall_clock(WALL_CLOCK_FROM_S) and has_wall_clock(1349176210.2)
    assert not has_wall_clock(float("nan"))
    assert elapsed_text(3725.25) == "+1:02:05.250"
    assert elapsed_text(-0.5, milliseconds=False) == "-0:00:00"
    assert shown_time(296.5, "UTC", t_start=291.5, milliseconds=True) == "+0:00:05.000 elapsed"
    # the real PR2's clock of 2012 is a wall clock, shown in the log's zone
    assert shown_time(1349176210.2, "UTC", t_start=1349176210.2) == "2012-10-02 11:10:10"


def test_info_of_simulation_time_says_elapsed_never_1970(imported):
    for name in ("gazebo", "panda"):
        text = _cli("info", str(imported[name])).stdout
        start = next(line for line in text.splitlines() if line.startswith("start"))
        assert "1970" not in text, text
        assert "no wall clock (simulation time): times are elapsed since the start" in start
    assert "start       291.566 s on the log's clock" in _cli("info", str(imported["gazebo"])).stdout
    wall = _cli("info", str(imported["pr2_jsk"])).stdout
    assert "start       2012-10-02T11:10:10.200+00:00  (UTC)" in wall


def test_info_json_of_simulation_time_has_no_dates(imported):
    import json

    sim = json.loads(_cli("info", str(imported["gazebo"]), "--json").stdout)
    assert sim["wall_clock"] is False and sim["start_time_iso"] is None and sim["first_sample_iso"] is None
    assert "1970" not in json.dumps(sim)
    wall = json.loads(_cli("info", str(imported["pr2_jsk"]), "--json").stdout)
    assert wall["wall_clock"] is True and wall["start_time_iso"] == "2012-10-02T11:10:10.200+00:00"


# ------------------------------------------------------------------------------ meshes
def test_info_says_which_meshes_stand_in_for_missing_ones(imported):
    text = _cli("info", str(imported["pr2_jsk"])).stdout
    assert "1 meshes of pr1012_jsk not found" in text
    assert "kinect_link (package://turtlebot_description/meshes/kinect.dae)" in text
    assert "meshes of" not in _cli("info", str(imported["ur5"])).stdout  # the bundled UR5 has them all


def test_the_viewer_draws_the_jsk_urdf_with_package_meshes_and_a_stand_in():
    from review_app.robot import load_robot
    from review_app.viewer.robot_drawing import robot_meshes

    meshes = robot_meshes(load_robot(DATA / "pr1012_jsk.urdf"))
    assert len(meshes.meshes) == 53 and meshes.skipped == ()
    assert len(meshes.warnings) == 1 and "kinect_link" in meshes.warnings[0]
    detailed = [m.name for m in meshes.meshes if len(m.vertices) > 200]  # a box has 8, a cylinder under 200
    assert len(detailed) >= 20, f"the package://pr2_description meshes are drawn, not boxes: {detailed}"


def test_an_unreadable_mesh_is_a_box_and_a_warning(tmp_path):
    from review_app.robot import load_robot
    from review_app.viewer.robot_drawing import robot_meshes

    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "tip.obj").write_text("this is no mesh\n")
    urdf = tmp_path / "arm.urdf"
    urdf.write_text(
        """<robot name="arm">
  <link name="base"><visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual></link>
  <link name="tip"><visual><geometry><mesh filename="meshes/tip.obj"/></geometry></visual></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"""
    )
    meshes = robot_meshes(load_robot(urdf))  # Pinocchio's loader refuses the file: no crash
    assert len(meshes.meshes) == 2
    (warning,) = meshes.warnings
    assert warning == (
        "1 mesh files of arm could not be read (not a mesh the loader knows): "
        "tip (meshes/tip.obj: drawn as a 5 cm box)"
    )
    tip = next(m for m in meshes.meshes if m.name.startswith("tip"))
    assert np.ptp(tip.vertices, axis=0) == pytest.approx([0.05] * 3)  # the 5 cm stand-in box


# ------------------------------------------------------------------------------ ingest, narrate, where
def test_each_log_ingests_and_narrates_or_says_why_not(imported, tmp_path):
    memory = tmp_path / "m.sqlite"
    for name, path in imported.items():
        out = _cli("ingest", str(path), "--memory", str(memory))
        assert "stored episode" in out.stderr + out.stdout, (name, out.stderr)
    listing = _cli("episodes", "--memory", str(memory)).stdout
    assert "1970" not in listing
    assert "291.566 s (sim time)" in listing and "2012-10-02T11:10:10+00:00" in listing
    where = _cli("where", "cup", "--memory", str(memory), ok=False)
    assert where.returncode != 0
    assert "I have no map of the place of episode" in where.stderr
    for bundled in ("vitaliscereal", "redcup", "sideboard"):  # the bundled kitchen's objects are not offered
        assert bundled not in where.stderr


def _panda_tcp_mm(episode_file: Path, k: int) -> np.ndarray:
    """The Panda's hand TCP in the world at sample ``k``, in mm: Pinocchio on the URDF the import wrote."""
    import pinocchio as pin

    from review_app.episode import read_episode

    ep = read_episode(episode_file)
    model = pin.buildModelFromUrdf(str(episode_file.with_suffix(".urdf")), pin.JointModelPlanar())
    q = pin.neutral(model)
    x, y, yaw = ep.base_poses[k]
    q[:4] = [x, y, np.cos(yaw), np.sin(yaw)]
    for name, value in zip(ep.joint_names, ep.joint_positions[k], strict=True):
        q[model.idx_qs[model.getJointId(name)]] = value
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    return pin.updateFramePlacement(model, data, model.getFrameId("panda_hand_tcp")).translation * 1000.0


def test_the_panda_memory_holds_its_hand_moves_and_grasp_and_narrates_them(imported, tmp_path):
    # The import keeps the hands of the log's URDF beside it, and the arm (moving the whole log,
    # never still) is not taken for sensor noise
    assert "[hands." in imported["panda"].with_suffix(".toml").read_text()
    memory = tmp_path / "m.sqlite"
    stored = _cli("ingest", str(imported["panda"]), "--memory", str(memory))
    assert "(4 endEffector, 1 grasp, 1 platform)" in stored.stderr + stored.stdout
    records = json.loads(_cli("records", "--memory", str(memory), "--format", "json").stdout)
    hand = [r for r in records if r["type"] == "endEffector"]
    assert {r["hand"] for r in hand} == {"right"}
    assert hand[0]["t_start"] == pytest.approx(12.5 + 0.5) and hand[-1]["t_stop"] > 12.5 + 3.3
    (grasp,) = [r for r in records if r["type"] == "grasp"]
    assert grasp["hand"] == "right" and grasp["t_happen"] > 12.5 + 2.5  # the fingers close in the last second
    out = _cli("narrate", "--memory", str(memory), "--semantic", "3", "--abstraction", "1").stdout
    first = _panda_tcp_mm(imported["panda"], 0)
    said = "I moved my right hand from ({:.0f}, {:.0f}, {:.0f}) mm to ".format(*first)
    assert said in out, out
    assert "with my right hand." in out and "1970" not in out
    # no known object was near the fingers: said with its article, in both languages
    assert "I grasped an unknown object at (" in out, out
    de = _cli(
        "narrate", "--memory", str(memory), "--semantic", "3", "--abstraction", "3", "--lang", "de"
    ).stdout
    assert "Ich griff ein unbekanntes Objekt mit meiner rechten Hand." in de, de
    # the paper's log format: elapsed time on a simulation clock, said once, and read back as it was
    log = _cli("records", "--memory", str(memory), "--format", "log").stdout
    assert "1970" not in log and "/70 " not in log
    assert log.startswith(
        "# episode panda_sim_arm: no wall clock (simulation time): times are elapsed since the start "
        "(at 13.000 s on the log's clock)\n"
    )
    assert "grasp 'unknown object' right 15.950 elapsed +0:00:02.950" in log
    from review_app.memory import read_log

    back = read_log(io.StringIO(log), t_start=13.0)
    assert [(r.type, r.t_start, r.t_stop) for r in back] == [
        (r["type"], r.get("t_start", r.get("t_happen")), r.get("t_stop", r.get("t_happen"))) for r in records
    ]


def _no_map_episode(t0: float):
    sys.path.insert(0, str(Path(__file__).parent))
    from synthetic_episodes import EpisodeBuilder

    from review_app.robot import load_robot

    b = EpisodeBuilder(load_robot(), t0=t0, episode_id="open_floor", timezone="UTC")
    b.wait(1.0)
    b.drive(4.4, 6.5, 0.0, 3.0)
    b.move_arm("right", {"r_shoulder_pan_joint": -0.6, "r_elbow_flex_joint": -0.4}, 2.0)
    b.drive(4.4, 7.5, 1.57, 3.0)
    b.wait(1.0)
    ep = b.build()
    return dataclasses.replace(ep, meta=dataclasses.replace(ep.meta, map="", scene="", task=""))


def test_without_a_map_narration_tells_coordinates_and_directions(tmp_path):
    from review_app.episode import write_episode

    path = tmp_path / "open.mcap"
    write_episode(_no_map_episode(100.0), path)
    memory = tmp_path / "m.sqlite"
    _cli("ingest", str(path), "--memory", str(memory))
    told = {}
    for levels in (("1", "2", "2"), ("2", "2", "3"), ("3", "1", "3"), ("3", "2", "2"), ("3", "3", "3")):
        args = ["--semantic", levels[0], "--abstraction", levels[1], "--specificity", levels[2]]
        out = _cli("narrate", "--memory", str(memory), *args, "--format", "json").stdout
        texts = [s["text"] for s in json.loads(out)["segments"]]
        assert texts, levels
        told[levels] = joined = " ".join(texts)
        for landmark in ("sideboard", "controltable", "stove", "sink", "vicinity", "kitchen", " to ."):
            assert landmark not in joined, (levels, joined)
    # each level as asked (no map: no places for plan steps, no landmarks, no regions)
    assert told[("1", "2", "2")] == "I moved. I moved my right hand. I moved."
    assert told[("2", "2", "3")].startswith("I moved. It took 2.96 seconds. I moved my right hand. It took")
    for coordinates in (("3", "1", "3"), ("3", "2", "2")):  # A = 2 without landmarks: the coordinates
        assert "I moved from (3.4 m, 6.5 m) to (4.4 m, 6.5 m)." in told[coordinates]
        assert "I moved my right hand from (" in told[coordinates]
    tendencies = told[("3", "3", "3")]
    assert (
        tendencies.startswith("I moved forwards. I moved a total of 1 metre") and "(3.4 m" not in tendencies
    )
    assert "I moved my right hand rightwards for a total of 112 mm" in tendencies
    for facing in (("3", "1", "3"), ("3", "3", "3")):
        assert "At the start I was facing east, at the end north." in told[facing]
    header = _cli("narrate", "--memory", str(memory)).stdout
    assert "1970" not in header and "[00:00:01.000] I moved. It took 2.96 seconds." in header
    records = _cli("records", "--memory", str(memory), "--format", "table").stdout
    assert "1970" not in records and "+0:00:01.000 elapsed" in records


# ------------------------------------------------------------------------------ what serve opens
def test_serve_opens_each_log_on_an_open_floor_with_its_warnings(imported):
    from review_app.viewer import load_review
    from review_app.viewer.panels import clock_text
    from review_app.viewer.scene import NO_MAP

    for name, path in imported.items():
        inputs = load_review(episode_file=path, memory_path=None, episode_id=None)
        assert inputs.kitchen.name == NO_MAP, name
        assert any(w.startswith("no map: the episode names none") for w in inputs.warnings), name
        x0, y0, x1, y1 = inputs.kitchen.floor
        assert inputs.replay is not None
        base = inputs.replay.base_path
        assert (base[:, 0] > x0).all() and (base[:, 0] < x1).all() and (base[:, 1] > y0).all()
        assert x1 - x0 >= 3.0 and y1 - y0 >= 3.0
        clock = clock_text(inputs.replay, inputs.replay.t_start + 1.0, inputs.timezone)
        if name in ("gazebo", "panda"):
            assert "+0:00:01.000 elapsed (simulation time, no wall clock)" in clock and "1970" not in clock
        if name == "pr2_jsk":
            assert "2012-10-02 11:10:11.200 UTC" in clock
            assert any("kinect_link" in w for w in inputs.warnings)
        inputs.memory.close()


def test_the_panda_replays_its_own_urdf_with_moving_links(imported):
    from review_app.viewer import load_review

    inputs = load_review(episode_file=imported["panda"], memory_path=None, episode_id=None)
    replay = inputs.replay
    assert replay is not None and inputs.robot.name == "panda"
    first = replay.link_poses(replay.t_start)
    last = replay.link_poses(replay.t_stop)
    moved = np.linalg.norm(last.positions - first.positions, axis=1)
    assert moved.max() > 0.1, "the arm's links move as in the bag"
    assert np.linalg.norm(last.base_position - first.base_position) > 0.5  # the base drives 0.74 m
    inputs.memory.close()


def test_serve_opens_a_log_whose_hands_cannot_be_placed_and_says_so(tmp_path):
    from review_app.episode import Episode, EpisodeMeta, write_episode
    from review_app.viewer import load_review

    t = 100.0 + np.arange(50) / 10.0
    episode = Episode(
        meta=EpisodeMeta(
            episode_id="head_only",
            robot="pr2",
            map="",
            scene="",
            task="",
            start_time=float(t[0]),
            timezone="UTC",
        ),
        t=t,
        joint_names=("head_pan_joint",),
        joint_positions=np.linspace(0.0, 0.5, t.size)[:, None],
        base_poses=np.zeros((t.size, 3)),
    )
    path = tmp_path / "head_only.mcap"
    write_episode(episode, path)
    refused = _cli("ingest", str(path), "--memory", str(tmp_path / "m.sqlite"), ok=False)
    assert refused.returncode != 0 and "--force stores it anyway" in refused.stderr
    inputs = load_review(episode_file=path, memory_path=None, episode_id=None)
    forced = [w for w in inputs.warnings if w.startswith("stored anyway (--force)")]
    assert forced and "TCP cannot be computed" in forced[0], inputs.warnings
    assert inputs.replay is not None and inputs.replay.t_start == 100.0
    inputs.memory.close()
