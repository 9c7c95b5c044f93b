"""Importing ALFRED trajectories: the two real samples, a synthetic one with every interaction, bad input."""

from __future__ import annotations

import copy
import json
import math
import re
import subprocess
import sys
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import pytest

from review_app.errors import EpisodeFileError
from review_app.importers.alfred import import_alfred, read_traj_data
from review_app.robot.model import load_robot
from review_app.world.kitchen import load_kitchen


@pytest.fixture(scope="module")
def robot():
    return load_robot()


def _loc(location: str) -> tuple[float, float, float]:
    """ALFRED's ``loc|x|z|rotation|horizon`` (grid units, quarter turns) as a map pose x, y, theta."""
    _, gx, gz, rot, _ = location.split("|")
    return (int(gx) * 0.25, int(gz) * 0.25, math.radians(90.0 - int(rot) * 90.0))


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def test_sample_imports_with_every_plan_step(alfred_sample, robot, tmp_path):
    doc = json.loads(alfred_sample.read_text())
    result = import_alfred(alfred_sample, map_root=tmp_path, robot=robot)
    ep = result.episode
    high = [h for h in doc["plan"]["high_pddl"] if h["discrete_action"]["action"] != "NoOp"]
    assert [s.name for s in ep.plan] == ["move", "grasp", "move", "put-down"]
    assert len(ep.plan) == len(high)
    obj = doc["pddl_params"]["object_target"].lower()
    grasp, put = ep.plan[1], ep.plan[3]
    assert grasp.parameters[0] == "pr2" and grasp.parameters[1] == "right" and grasp.parameters[3] == obj
    assert put.parameters[3] == obj
    assert ep.plan[2].parameters[1:] == (
        grasp.parameters[2],
        put.parameters[2],
    )  # moved from pickup to put place
    # steps in order, inside the sample clock, absolute time of the trial id
    for a, b in zip(ep.plan, ep.plan[1:], strict=False):
        assert a.t_stop <= b.t_start + 1e-9
    assert ep.t[0] <= ep.plan[0].t_start and ep.plan[-1].t_stop <= ep.t[-1] + 1e-9
    started = datetime.fromtimestamp(ep.t[0], UTC)
    assert (started.year, started.month, started.day) == (2019, 9, 7)
    assert np.all(np.diff(ep.t) > 0)
    # the base ends each move where the planner's GotoLocation says
    gotos = [h for h in high if h["discrete_action"]["action"] == "GotoLocation"]
    moves = [s for s in ep.plan if s.name == "move"]
    for goto, move in zip(gotos, moves, strict=True):
        x, y, theta = _loc(goto["planner_action"]["location"])
        k = int(np.searchsorted(ep.t, move.t_stop - 1e-6))
        assert ep.base_poses[k, :2] == pytest.approx([x, y], abs=1e-6)
        assert _wrap(ep.base_poses[k, 2] - theta) == pytest.approx(0.0, abs=1e-6)
    # the gripper closes during the grasp and opens during the put-down
    opening = robot.gripper_opening(ep.joint_names, ep.joint_positions, "right")
    in_step = lambda s: (ep.t >= s.t_start) & (ep.t <= s.t_stop)  # noqa: E731
    assert opening[in_step(ep.plan[0])].min() > 0.85
    assert opening[in_step(ep.plan[2])].max() < 0.6
    assert opening[-1] > 0.85
    # object states: on its receptacle, then held, then on the put receptacle
    states = [s for s in ep.objects if s.name == obj]
    assert states[0].facility == grasp.parameters[2] and states[0].held_by == ""
    assert any(s.held_by == "right" for s in states)
    assert states[-1].facility == put.parameters[2] and states[-1].held_by == ""


def test_sample_map_is_generated_and_loads(robot, alfred_samples, tmp_path):
    result = import_alfred(alfred_samples[0], map_root=tmp_path, robot=robot)
    ep = result.episode
    map_dir = Path(ep.meta.map)
    assert map_dir.parent == tmp_path / "maps"
    kitchen = load_kitchen(str(map_dir))
    assert kitchen.scene_path == tmp_path / "scenes" / f"{map_dir.name}.toml"
    assert set(kitchen.facilities) == {"stove", "shelf"}
    assert kitchen.objects["kettle"].facility == "stove"
    # map points are where the robot stood to use each facility
    assert kitchen.facilities["stove"].position == pytest.approx((0.0, -1.75))
    assert kitchen.facilities["shelf"].position == pytest.approx((1.25, -1.5))
    # the facility boxes hold what was picked from / put on them
    assert kitchen.facilities["stove"].contains(-0.04, -2.37)
    x0, y0, x1, y1 = kitchen.floor
    assert np.all((ep.base_poses[:, 0] > x0) & (ep.base_poses[:, 0] < x1))
    assert np.all((ep.base_poses[:, 1] > y0) & (ep.base_poses[:, 1] < y1))


def test_sample_segments_grasp_and_release_of_the_object(robot, alfred_samples, tmp_path):
    from review_app.memory import segment_episode

    result = import_alfred(alfred_samples[1], map_root=tmp_path, robot=robot)
    ep = result.episode
    kitchen = load_kitchen(ep.meta.map)
    records = segment_episode(ep, robot, kitchen)
    grasps = [(r.type, r.object, r.hand) for r in records if r.type in ("grasp", "release")]
    assert grasps == [("grasp", "pot", "right"), ("release", "pot", "right")]
    assert [r.name for r in records if r.type == "action"] == ["move", "grasp", "move", "put-down"]
    platform = [r for r in records if r.type == "platform"]
    assert platform, "the base moves"


def test_sample_narrates_every_plan_step(robot, alfred_samples, tmp_path):
    from review_app.memory import segment_episode
    from review_app.narrate import Levels, narrate_records

    result = import_alfred(alfred_samples[0], map_root=tmp_path, robot=robot)
    ep = result.episode
    kitchen = load_kitchen(ep.meta.map)
    records = segment_episode(ep, robot, kitchen)
    segments = narrate_records(records, kitchen, Levels(2, 2, 2), object_states=ep.objects)
    assert len(segments) >= len(ep.plan)
    text = " ".join(s.text for s in segments).lower()
    for word in ("kettle", "stove", "shelf"):
        assert word in text, text


def test_cli_imports_alfred(alfred_samples, tmp_path):
    from review_app.episode import read_episode

    out = tmp_path / "ep" / "kettle.mcap"
    proc = subprocess.run(
        [sys.executable, "-m", "review_app.cli", "import", str(alfred_samples[0]), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert "4 high-level steps, 29 low-level actions -> 4 plan steps" in proc.stdout
    ep = read_episode(out)
    assert [s.name for s in ep.plan] == ["move", "grasp", "move", "put-down"]
    assert Path(ep.meta.map).parent == out.parent / "maps"
    assert ep.meta.source == "alfred"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "review_app.cli",
            "import",
            str(alfred_samples[0]),
            "--out",
            str(out),
            "--topics",
            "x.toml",
        ],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 2 and "--topics is for ROS logs" in proc.stderr


# ----------------------------------------------------------------- every interaction
def _low(action: str, high_idx: int, **api) -> dict:
    return {
        "api_action": {"action": action, **api},
        "discrete_action": {"action": action, "args": {}},
        "high_idx": high_idx,
    }


def synthetic_traj() -> dict:
    """Slice an apple with a knife, switch the microwave on, cool the apple (open, put, close, ...)."""
    knife = "ButterKnife|+00.50|+00.91|-01.50"
    apple = "Apple|+00.30|+00.95|-01.50"
    counter = "CounterTop|+00.40|+00.90|-01.60"
    micro = "Microwave|+01.50|+00.90|-01.55"
    fridge = "Fridge|-01.00|+00.00|-00.50"
    high = [
        {
            "discrete_action": {"action": "GotoLocation", "args": ["countertop"]},
            "high_idx": 0,
            "planner_action": {"action": "GotoLocation", "location": "loc|2|-4|2|30"},
        },
        {
            "discrete_action": {"action": "PickupObject", "args": ["butterknife"]},
            "high_idx": 1,
            "planner_action": {
                "action": "PickupObject",
                "coordinateReceptacleObjectId": ["CounterTop", [1.6, 1.6, -6.4, -6.4, 3.6, 3.6]],
            },
        },
        {
            "discrete_action": {"action": "SliceObject", "args": ["apple"]},
            "high_idx": 2,
            "planner_action": {"action": "SliceObject"},
        },
        {
            "discrete_action": {"action": "GotoLocation", "args": ["microwave"]},
            "high_idx": 3,
            "planner_action": {"action": "GotoLocation", "location": "loc|6|-4|2|30"},
        },
        {
            "discrete_action": {"action": "ToggleObject", "args": ["microwave"]},
            "high_idx": 4,
            "planner_action": {"action": "ToggleObject"},
        },
        {
            "discrete_action": {"action": "GotoLocation", "args": ["fridge"]},
            "high_idx": 5,
            "planner_action": {"action": "GotoLocation", "location": "loc|-4|-2|3|30"},
        },
        {
            "discrete_action": {"action": "CoolObject", "args": ["butterknife"]},
            "high_idx": 6,
            "planner_action": {"action": "CoolObject"},
        },
        {
            "discrete_action": {"action": "NoOp", "args": []},
            "high_idx": 7,
            "planner_action": {"action": "End", "value": 1},
        },
    ]
    lows = [
        _low("RotateRight", 0),
        _low("RotateRight", 0),
        _low("MoveAhead", 0, moveMagnitude=0.25),
        _low("LookDown", 0),
        _low("PickupObject", 1, objectId=knife),
        _low("SliceObject", 2, objectId=apple),
        _low("RotateLeft", 3),
        _low("MoveAhead", 3, moveMagnitude=0.25),
        _low("RotateRight", 3),
        _low("ToggleObjectOn", 4, objectId=micro),
        _low("RotateRight", 5),
        _low("MoveAhead", 5, moveMagnitude=0.25),
        _low("OpenObject", 6, objectId=fridge),
        _low("PutObject", 6, objectId=knife, receptacleObjectId=fridge),
        _low("CloseObject", 6, objectId=fridge),
    ]
    del counter
    return {
        "task_id": "trial_T20200101_120000_000001",
        "task_type": "synthetic",
        "pddl_params": {"object_target": "ButterKnife"},
        "scene": {
            "floor_plan": "FloorPlan9",
            "init_action": {"x": 0.5, "y": 0.9, "z": -1.0, "rotation": 0, "horizon": 30},
            "object_poses": [],
        },
        "plan": {"high_pddl": high, "low_actions": lows},
        "turk_annotations": {"anns": []},
    }


def test_every_interaction_becomes_a_plan_step(robot, tmp_path):
    src = tmp_path / "s.traj_data.json"
    src.write_text(json.dumps(synthetic_traj()))
    ep = import_alfred(src, map_root=tmp_path, robot=robot).episode
    names = [(s.name, s.parameters[1:]) for s in ep.plan]
    assert names == [
        ("move", ("", "counter")),
        ("grasp", ("right", "counter", "butterknife")),
        ("slice", ("right", "counter", "apple")),
        ("move", ("counter", "microwave")),
        ("switch-on", ("left", "microwave")),  # the right hand holds the knife
        ("move", ("microwave", "fridge")),
        ("open", ("left", "fridge")),
        ("put-down", ("right", "fridge", "butterknife")),
        ("close", ("right", "fridge")),
    ]
    assert any(s.name == "apple" and s.characteristic == "sliced" for s in ep.objects)
    kitchen = load_kitchen(ep.meta.map)
    assert kitchen.facilities["fridge"].container
    assert set(kitchen.facilities) == {"counter", "microwave", "fridge"}
    # the head looks down 15 deg on LookDown, from the start horizon of 30 deg
    tilt = ep.joint("head_tilt_joint")
    assert tilt[0] == pytest.approx(math.radians(30)) and tilt[-1] == pytest.approx(math.radians(45))


def test_plan_outside_the_low_actions_is_reported(robot, tmp_path):
    doc = synthetic_traj()
    doc["plan"]["low_actions"].append(_low("MoveAhead", 9, moveMagnitude=0.25))
    src = tmp_path / "s.traj_data.json"
    src.write_text(json.dumps(doc))
    ep = import_alfred(src, map_root=tmp_path, robot=robot).episode
    assert any(
        "1 low-level actions belong to high-level steps [9] the plan lacks: not executed" in w
        for w in ep.warnings
    )


# ----------------------------------------------------------------- refusals
def test_bad_trajectories_are_refused(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(EpisodeFileError, match="not valid JSON"):
        read_traj_data(bad)
    bad.write_text(json.dumps({"plan": {"high_pddl": []}}))
    with pytest.raises(EpisodeFileError, match=r"not an ALFRED traj_data.json \(missing plan.low_actions\)"):
        read_traj_data(bad)
    with pytest.raises(EpisodeFileError, match="no such file"):
        read_traj_data(tmp_path / "missing.json")


def test_unknown_low_level_action_is_refused(robot, tmp_path):
    doc = synthetic_traj()
    doc["plan"]["low_actions"].insert(0, _low("Teleport", 0))
    src = tmp_path / "s.json"
    src.write_text(json.dumps(doc))
    with pytest.raises(
        EpisodeFileError, match=r"low-level actions this import does not know: Teleport; known: MoveAhead"
    ):
        import_alfred(src, map_root=tmp_path, robot=robot)


def test_put_without_pickup_is_refused(robot, tmp_path):
    doc = copy.deepcopy(synthetic_traj())
    doc["plan"]["low_actions"] = [
        a for a in doc["plan"]["low_actions"] if a["api_action"]["action"] != "PickupObject"
    ]
    doc["plan"]["low_actions"] = [
        a for a in doc["plan"]["low_actions"] if a["api_action"]["action"] not in ("SliceObject",)
    ]
    src = tmp_path / "s.json"
    src.write_text(json.dumps(doc))
    with pytest.raises(EpisodeFileError, match="PutObject at step 6 but nothing was picked up"):
        import_alfred(src, map_root=tmp_path, robot=robot)


def test_bad_object_id_is_refused(robot, tmp_path):
    doc = synthetic_traj()
    doc["plan"]["low_actions"][4]["api_action"]["objectId"] = "ButterKnife"
    src = tmp_path / "s.json"
    src.write_text(json.dumps(doc))
    with pytest.raises(EpisodeFileError, match=r"object id 'ButterKnife' is not of the form Type\|x\|y\|z"):
        import_alfred(src, map_root=tmp_path, robot=robot)


def test_imported_episode_ingests_narrates_and_replays(robot, alfred_samples, tmp_path):
    """Through the file: write, read back, ingest into a memory, narrate its plan, build the replay."""
    from review_app.episode import read_episode, write_episode
    from review_app.memory import Memory, ingest_episode
    from review_app.narrate import Levels, NarrationQuery, narrate_query
    from review_app.viewer import Replay

    result = import_alfred(alfred_samples[1], map_root=tmp_path, robot=robot)
    path = tmp_path / "pot.mcap"
    write_episode(result.episode, path)
    ep = read_episode(path)
    assert [s.name for s in ep.plan] == ["move", "grasp", "move", "put-down"]
    with Memory.open(tmp_path / "mem.db") as memory:
        report = ingest_episode(memory, ep)
        assert report.record_counts.get("grasp") == 1 and report.record_counts.get("release") == 1
        query = NarrationQuery(levels=Levels(2, 2, 2), episode_id=ep.meta.episode_id)
        texts = [s.text for s in narrate_query(memory, query)]
    assert len(texts) == 4
    assert "pot" in texts[1] and "counter" in texts[1] and "sink" in texts[3]
    replay = Replay(ep, robot)
    assert replay.t_start == pytest.approx(ep.t[0])


def test_map_path_in_the_metadata_is_absolute(robot, alfred_samples, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    ep = import_alfred(alfred_samples[0], map_root="rel", robot=robot).episode
    assert Path(ep.meta.map).is_absolute() and Path(ep.meta.map).is_dir()


# ----------------------------------------------------------------- task-level summaries (E = 1)
def state_change_traj(kind: str) -> dict:
    """Pick up a mug, heat / cool / clean it as ALFRED's planner does, put it on a shelf."""
    mug = "Mug|+00.50|+00.91|-01.50"
    micro = "Microwave|+01.50|+00.90|-01.55"
    fridge = "Fridge|-01.00|+00.00|-00.50"
    sink = "SinkBasin|+01.00|+00.85|+00.50"
    faucet = "Faucet|+01.10|+01.00|+00.70"
    shelf = "Shelf|-01.00|+01.20|+01.50"

    def high(action: str, idx: int, args: list[str]) -> dict:
        return {"discrete_action": {"action": action, "args": args}, "high_idx": idx, "planner_action": {}}

    middle = {
        "heat": [
            _low("OpenObject", 3, objectId=micro),
            _low("PutObject", 3, objectId=mug, receptacleObjectId=micro),
            _low("CloseObject", 3, objectId=micro),
            _low("ToggleObjectOn", 3, objectId=micro),
            _low("ToggleObjectOff", 3, objectId=micro),
            _low("OpenObject", 3, objectId=micro),
            _low("PickupObject", 3, objectId=mug),
            _low("CloseObject", 3, objectId=micro),
        ],
        "cool": [
            _low("OpenObject", 3, objectId=fridge),
            _low("PutObject", 3, objectId=mug, receptacleObjectId=fridge),
            _low("CloseObject", 3, objectId=fridge),
            _low("OpenObject", 3, objectId=fridge),
            _low("PickupObject", 3, objectId=mug),
            _low("CloseObject", 3, objectId=fridge),
        ],
        "clean": [
            _low("PutObject", 3, objectId=mug, receptacleObjectId=sink),
            _low("ToggleObjectOn", 3, objectId=faucet),
            _low("ToggleObjectOff", 3, objectId=faucet),
            _low("PickupObject", 3, objectId=mug),
        ],
    }[kind]
    lows = [
        _low("MoveAhead", 0, moveMagnitude=0.25),
        _low("PickupObject", 1, objectId=mug),
        _low("RotateRight", 2),
        _low("MoveAhead", 2, moveMagnitude=0.25),
        *middle,
        _low("RotateLeft", 4),
        _low("MoveAhead", 4, moveMagnitude=0.25),
        _low("PutObject", 5, objectId=mug, receptacleObjectId=shelf),
    ]
    highs = [
        high("GotoLocation", 0, ["countertop"]),
        high("PickupObject", 1, ["mug"]),
        high("GotoLocation", 2, [kind]),
        high(f"{kind.capitalize()}Object", 3, ["mug"]),
        high("GotoLocation", 4, ["shelf"]),
        high("PutObject", 5, ["mug", "shelf"]),
        high("NoOp", 6, []),
    ]
    doc = synthetic_traj()
    doc["task_id"] = f"trial_T20200101_120000_{kind}"
    doc["task_type"] = f"pick_{kind}_then_place_in_recep"
    doc["plan"] = {"high_pddl": highs, "low_actions": lows}
    return doc


def _task_sentences(
    robot, tmp_path: Path, doc: dict, *, lang: str = "en", window=None, semantic: int = 1
) -> list[str]:
    from review_app.memory import segment_episode
    from review_app.narrate import Levels, narrate_records

    src = tmp_path / "t.traj_data.json"
    src.write_text(json.dumps(doc))
    ep = import_alfred(src, map_root=tmp_path, robot=robot).episode
    kitchen = load_kitchen(ep.meta.map)
    records = segment_episode(ep, robot, kitchen)
    if window is not None:
        step = ep.plan[window]
        records = [r for r in records if step.t_start - 0.01 <= r.t_start and r.t_stop <= step.t_stop + 0.01]
    segments = narrate_records(records, kitchen, Levels(semantic, 2, 2), object_states=ep.objects, lang=lang)
    return [s.text for s in segments]


@pytest.mark.parametrize(
    ("kind", "sentence"),
    [
        ("heat", "I heated the mug in the microwave and put it on the shelf."),
        ("cool", "I chilled the mug in the fridge and put it on the shelf."),
        ("clean", "I washed the mug in the sink and put it on the shelf."),
    ],
)
def test_state_change_task_is_one_sentence_that_says_the_change(robot, tmp_path, kind, sentence):
    # was 5-7 sentences: "I opened the microwave.", "I put down the mug on the microwave.", ...,
    # "I carried out switch-on.", "I carried out switch-off.", "I fetched the mug from the microwave ..."
    texts = _task_sentences(robot, tmp_path, state_change_traj(kind))
    assert texts == [sentence]


def test_state_change_task_in_german(robot, tmp_path):
    texts = _task_sentences(robot, tmp_path, state_change_traj("cool"), lang="de")
    assert len(texts) == 1 and texts[0].startswith("Ich kühlte")
    assert "switch" not in texts[0] and "fridge" not in texts[0]


def test_slice_and_switch_name_their_object(robot, tmp_path):
    # the synthetic trajectory: grasp the knife, slice the apple, switch the microwave on, cool the knife
    texts = _task_sentences(robot, tmp_path, synthetic_traj())
    assert texts[0] == "I sliced the apple with the butter knife on the counter."  # ButterKnife in words
    assert texts[1] == "I switched on the microwave."  # was "I carried out switch-on."
    assert not any("carried out" in t for t in texts), texts


def test_a_move_names_what_the_hand_carries(robot, alfred_samples):
    # the pot sample's second move, told alone: the pot is in the right hand all the way
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        doc = json.loads(alfred_samples[1].read_text())
        texts = _task_sentences(robot, Path(tmp), doc, window=2)
    assert texts == ["I went from the counter to the sink carrying the pot."]


def test_plan_steps_say_the_switch_and_the_carried_object(robot, tmp_path):
    texts = _task_sentences(robot, tmp_path, state_change_traj("heat"), semantic=2)
    assert texts[2].startswith("I moved from the counter to the microwave carrying the mug.")
    assert texts[6].startswith(
        "I switched on the microwave with my right hand."
    )  # was "I carried out switch-on"
    assert texts[7].startswith("I switched off the microwave")
    assert texts[11].startswith("I moved from the microwave to the shelf carrying the mug.")
    assert not any("carried out" in t for t in texts)


def test_imported_things_are_shown_by_their_type_in_words(robot, tmp_path):
    # after the synthetic plan: take a lettuce slice from the counter to a second counter far off
    doc = synthetic_traj()
    slice_id = "Lettuce|+00.45|+00.95|-01.45|LettuceSliced_1"
    doc["plan"]["low_actions"] += [
        _low("PickupObject", 6, objectId=slice_id),
        _low("PutObject", 6, objectId=slice_id, receptacleObjectId="CounterTop|-02.00|+00.90|+01.00"),
    ]
    texts = _task_sentences(robot, tmp_path, doc, semantic=2)
    joined = " ".join(texts)
    assert "I picked up the sliced lettuce from the counter" in joined, joined
    assert "I put down the sliced lettuce on the second counter." in joined, joined
    assert "the butter knife" in joined
    for internal in ("lettucesliced", "counter2", "butterknife"):
        assert internal not in joined, (internal, joined)


def test_type_words() -> None:
    from review_app.world import type_words

    assert type_words("ButterKnife") == "butter knife"
    assert type_words("LettuceSliced") == "sliced lettuce"
    assert type_words("FloorLamp") == "floor lamp"
    assert type_words("Laptop") == "laptop"


def test_the_room_kind_comes_from_the_floor_plan(robot, tmp_path):
    from review_app.memory import segment_episode
    from review_app.narrate import Levels, narrate_records

    doc = synthetic_traj()
    doc["scene"]["floor_plan"] = "FloorPlan212"  # AI2-THOR's 2xx floor plans are living rooms
    src = tmp_path / "living.traj_data.json"
    src.write_text(json.dumps(doc))
    ep = import_alfred(src, map_root=tmp_path, robot=robot).episode
    kitchen = load_kitchen(ep.meta.map)
    assert kitchen.room == "living_room"
    records = segment_episode(ep, robot, kitchen)
    texts = [s.text for s in narrate_records(records, kitchen, Levels(3, 3, 1), object_states=ep.objects)]
    joined = " ".join(texts)
    assert " of the living room" in joined and "kitchen" not in joined, joined
    de = " ".join(
        s.text
        for s in narrate_records(records, kitchen, Levels(3, 3, 1), object_states=ep.objects, lang="de")
    )
    assert " des Wohnzimmers" in de and "Küche" not in de, de


def test_a_scene_with_an_unknown_room_is_refused(robot, tmp_path):
    from review_app.errors import DataFileError

    src = tmp_path / "s.traj_data.json"
    src.write_text(json.dumps(synthetic_traj()))
    ep = import_alfred(src, map_root=tmp_path, robot=robot).episode
    scene = next((tmp_path / "scenes").glob("*.toml"))
    assert 'room = "kitchen"' in scene.read_text()  # FloorPlan9 is a kitchen
    scene.write_text(scene.read_text().replace('room = "kitchen"', 'room = "garage"'))
    with pytest.raises(
        DataFileError,
        match=r"field 'room' must be one of kitchen, living_room, bedroom, bathroom, got 'garage'",
    ):
        load_kitchen(ep.meta.map)


def test_a_thing_used_as_object_and_appliance_has_one_name(robot, tmp_path):
    # a laptop picked up and switched off where it lies: a facility and an object of one laptop
    doc = synthetic_traj()
    laptop = "Laptop|+00.45|+00.91|-01.55"
    doc["plan"]["low_actions"] += [
        _low("PickupObject", 6, objectId=laptop),
        _low("ToggleObjectOff", 6, objectId=laptop),
    ]
    texts = _task_sentences(robot, tmp_path, doc, semantic=2)
    joined = " ".join(texts)
    assert "I picked up the laptop" in joined and "I switched off the laptop" in joined, joined
    assert "laptop2" not in joined and "second laptop" not in joined, joined


#: Real ALFRED trajectories of the three state-change task types (tests/data/README.md), the sentence
#: each is told in at E = 1, and the German verb it starts with.
REAL_STATE_CHANGES = [
    (
        # "warm up plate in microwave": the plate from one counter, heated, put on another
        "pick_heat_then_place_in_recep-Plate-None-CounterTop-28.traj_data.json",
        "I heated the plate in the microwave and put it on the second counter.",
        "Ich erhitzte den Teller in der Mikrowelle",
    ),
    (
        # "Put a chilled egg on the counter.": the egg from the dining table, chilled in the fridge
        "pick_cool_then_place_in_recep-Egg-None-CounterTop-19.traj_data.json",
        "I chilled the egg in the fridge and put it on the counter.",
        "Ich kühlte das Ei im Kühlschrank",
    ),
    (
        # "Put a clean spoon on the counter.": into the sink, the faucet on and off, to another counter
        "pick_clean_then_place_in_recep-Spoon-None-CounterTop-8.traj_data.json",
        "I washed the spoon in the sink and put it on the second counter.",
        "Ich spülte den Löffel in der Spüle",
    ),
]


@pytest.mark.parametrize(("name", "sentence", "german"), REAL_STATE_CHANGES, ids=["heat", "cool", "clean"])
def test_real_heat_cool_and_clean_episodes_are_one_sentence_that_says_the_change(
    robot, tmp_path, name, sentence, german
):
    # the issue's case on real trajectories: 7-13 sentences ("I opened the microwave.", "I put down the
    # plate on the microwave.", ..., "I carried out switch-on.") where a person writes one
    src = Path(__file__).resolve().parent / "data" / "alfred" / name
    assert src.is_file(), f"test data file {src} is missing (see tests/data/README.md)"
    doc = json.loads(src.read_text())
    assert doc["task_type"] == name.split("-")[0]  # the file is the task type it is named for
    assert _task_sentences(robot, tmp_path, doc) == [sentence]
    (told,) = _task_sentences(robot, tmp_path, doc, lang="de")
    assert told.startswith(german), told
    assert not re.search(r"\b(microwave|fridge|sink|plate|egg|spoon|counter)\b", told), told
