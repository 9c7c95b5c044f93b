"""Spatial descriptions: a listener who reads them must find the object."""

from __future__ import annotations

import math
import random
from dataclasses import replace

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from spatial_resolver import Listener

from review_app import spatial
from review_app.episode.model import ObjectState
from review_app.errors import QueryError, TemplateError, UnknownNameError
from review_app.memory import EpisodeInfo
from review_app.paths import data_dir
from review_app.spatial import describe_location, environment_model, relations, where
from review_app.world.kitchen import Kitchen, available_kitchens, load_kitchen

KITCHENS = available_kitchens()
COLOURS = ("blue", "orange", "purple", "black", "pink")


def initial_states(kitchen: Kitchen) -> dict[str, ObjectState]:
    return {
        n: ObjectState(0.0, n, o.position, o.facility, o.characteristic, "", o.kind)
        for n, o in kitchen.objects.items()
    }


def _place(kitchen: Kitchen, rng: random.Random, placed: list, size, facility_name: str | None = None):
    """A free spot for a box of ``size`` on (or in) a facility, or None."""
    facilities = [f for f in kitchen.facilities.values() if facility_name is None or f.name == facility_name]
    for _ in range(60):
        f = rng.choice(facilities)
        if f.container and facility_name is None and rng.random() < 0.7:
            continue
        hx, hy = size[0] / 2 + 0.02, size[1] / 2 + 0.02
        if f.size[0] / 2 <= hx or f.size[1] / 2 <= hy:
            continue
        lx = rng.uniform(-f.size[0] / 2 + hx, f.size[0] / 2 - hx)
        ly = rng.uniform(-f.size[1] / 2 + hy, f.size[1] / 2 - hy)
        c, s = math.cos(f.yaw), math.sin(f.yaw)
        x, y = f.center[0] + c * lx - s * ly, f.center[1] + s * lx + c * ly
        if any(
            abs(x - px) < (size[0] + ps[0]) / 2 + 0.03 and abs(y - py) < (size[1] + ps[1]) / 2 + 0.03
            for px, py, ps in placed
        ):
            continue
        z = (0.35 * f.height if f.container else f.height) + size[2] / 2 + 0.005
        placed.append((x, y, size))
        return f.name, (x, y, z)
    return None


def random_layout(
    kitchen: Kitchen, seed: int, *, duplicates: int
) -> tuple[dict[str, ObjectState], list[str]]:
    """The kitchen's objects at random free spots, plus ``duplicates`` extra objects of an existing kind.

    Half of the extra objects go on the same facility as the object they copy: the hard case.
    Returns the states and the names of the objects that share a kind with another.
    """
    rng = random.Random(seed)
    placed: list = []
    states: dict[str, ObjectState] = {}
    for name, spec in kitchen.objects.items():
        spot = _place(kitchen, rng, placed, spec.size)
        if spot:
            states[name] = ObjectState(0.0, name, spot[1], spot[0], spec.characteristic, "", spec.kind)
    shared = []
    for i in range(duplicates):
        original = states[rng.choice(sorted(n for n in states if n in kitchen.objects))]
        spec = kitchen.objects[original.name]
        where_ = original.facility if rng.random() < 0.5 else None
        spot = _place(kitchen, rng, placed, spec.size, where_) or _place(kitchen, rng, placed, spec.size)
        if not spot:
            continue
        name = f"{original.kind}_copy{i}"
        states[name] = ObjectState(0.0, name, spot[1], spot[0], rng.choice(COLOURS), "", original.kind)
        shared += [name, original.name]
    return states, sorted(set(shared))


# --------------------------------------------------------------------------- environment model and relations


def test_environment_model_has_every_facility_and_object_with_footprint_and_front():
    k = load_kitchen("armar3")
    env = environment_model(k, initial_states(k))
    assert [e.name for e in env.entities] == [*k.facilities, *k.objects]
    assert sorted(e.id for e in env.entities) == list(range(len(env.entities)))
    fridge = env.entity("fridge")
    assert fridge.fixed and fridge.container and fridge.front == pytest.approx(-math.pi / 2)
    assert fridge.area_m2 == pytest.approx(0.8 * 0.8)
    cup = env.entity("greencup")
    assert not cup.fixed and cup.front is None and cup.noun == "the cup" and cup.label == "the green cup"
    assert cup.footprint.shape == (4, 2) and not cup.footprint.flags.writeable
    assert cup.area_m2 == pytest.approx(0.08 * 0.08)


def test_relations_cover_every_pair_and_say_on_in_and_distance():
    k = load_kitchen("armar3")
    env = environment_model(k, initial_states(k))
    rels = relations(env)
    n = len(env.entities)
    assert len(rels) == n * (n - 1)
    by_pair = {(r.target, r.reference): r for r in rels}
    assert by_pair["greencup", "sink"].directions["on"] == 1.0
    assert by_pair["greencup", "sink"].distance_m == 0.0
    assert by_pair["milk", "fridge"].directions["in"] == 1.0
    assert by_pair["milk", "fridge"].directions["on"] == 0.0
    # The stove's box starts 0.1 m right of the sink's: the red cup is to the right of the sink, from the room.
    stove_sink = by_pair["stove", "sink"]
    assert stove_sink.distance_m == pytest.approx(0.0, abs=1e-6)
    assert by_pair["redcup", "greencup"].best()[0] == "right"
    assert by_pair["redcup", "greencup"].distance_m == pytest.approx(0.8 - 0.08, abs=1e-6)
    assert by_pair["redcup", "greencup"].frames["right"] == "listener"
    # The fridge has a front (its door side, -y): in front of it is intrinsic.
    assert by_pair["greencup", "fridge"].frames["front"] == "intrinsic"


def test_initial_kitchen_says_the_support_and_nothing_more():
    k = load_kitchen("armar3")
    states = initial_states(k)
    expected = {
        "greencup": "The green cup is on the sink.",
        "milk": "The semi-skimmed milk is in the fridge.",
        "plate": "The white plate is on place setting 1.",
        "bowl": "The blue bowl is on the control table.",
        "vitaliscereal": "The Vitalis cereal is on the sideboard.",
    }
    for name, text in expected.items():
        d = describe_location(k, states, name)
        assert d.text == text
        assert d.unambiguous and len(d.chain) == 1
        assert d.chain[0].reference == k.objects[name].facility


# --------------------------------------------------------------------------- the listener finds the object


@pytest.mark.parametrize("kitchen_name", KITCHENS)
def test_listener_finds_the_object_in_random_layouts(kitchen_name):
    k = load_kitchen(kitchen_name)
    total = found = 0
    shared_total = shared_found = 0
    misses = []
    for seed in range(40):
        states, shared = random_layout(k, seed, duplicates=1 + seed % 3)
        listener = Listener(k, states)
        for name in states:
            d = describe_location(k, states, name)
            res = listener.resolve(d.chain)
            ok = res.pick == name and res.unique
            total += 1
            found += ok
            if name in shared:
                shared_total += 1
                shared_found += ok
            if not ok:
                misses.append((seed, d.text, res.scores[:3]))
    assert shared_total > 60, "the layouts must hold many objects of a shared kind"
    rate, shared_rate = found / total, shared_found / shared_total
    print(
        f"{kitchen_name}: listener found {found}/{total} ({rate:.1%}); shared kind {shared_found}/{shared_total} ({shared_rate:.1%})"
    )
    assert rate >= 0.95, misses[:10]
    assert shared_rate >= 0.90, misses[:10]


@pytest.mark.parametrize("kitchen_name", KITCHENS)
def test_longer_only_when_a_shorter_description_would_be_ambiguous(kitchen_name):
    k = load_kitchen(kitchen_name)
    longer = needed = 0
    for seed in range(40):
        states, _ = random_layout(k, 1000 + seed, duplicates=2)
        listener = Listener(k, states)
        for name in states:
            d = describe_location(k, states, name)
            same_kind = [n for n, s in states.items() if n != name and s.kind == states[name].kind]
            top = [i for i, node in enumerate(d.chain) if node.describes == -1]
            if not same_kind:
                # Nothing to tell it apart from: the support alone.
                assert len(d.chain) == 1, d.text
                continue
            if len(top) < 2:
                continue
            # Drop each node that is not the support: the listener must no longer be sure.
            for i in top:
                if d.chain[i].direction in ("on", "in"):
                    continue
                longer += 1
                shorter = tuple(
                    replace(n, describes=n.describes - (n.describes > i) if n.describes >= 0 else -1)
                    for j, n in enumerate(d.chain)
                    if j != i and n.describes != i
                )
                res = listener.resolve(shorter)
                needed += not (res.pick == name and res.unique)
    assert longer > 30
    print(f"{kitchen_name}: {needed}/{longer} extra nodes were needed by the listener")
    assert needed / longer >= 0.9


def test_second_cup_on_the_same_table_lengthens_the_description():
    k = load_kitchen("armar3")
    states = initial_states(k)
    alone = describe_location(k, states, "greencup")
    assert len(alone.chain) == 1
    # A second cup elsewhere: the support still tells them apart.
    states["cup2"] = ObjectState(0.0, "cup2", (2.9, 4.85, 0.80), "controltable", "blue", "", "cup")
    elsewhere = describe_location(k, states, "greencup")
    assert len(elsewhere.chain) == 1 and elsewhere.unambiguous
    # On the same counter: one more node, and the listener finds the right one.
    states["cup2"] = ObjectState(0.0, "cup2", (2.8, 10.2, 0.98), "sink", "blue", "", "cup")
    both = describe_location(k, states, "greencup")
    assert len(both.chain) == 2 and both.unambiguous
    assert both.chain[0].direction == "on" and both.chain[0].reference == "sink"
    assert both.text.startswith("The green cup is ") and "the sink" in both.text
    for name in ("greencup", "cup2"):
        d = describe_location(k, states, name)
        assert Listener(k, states).resolve(d.chain).pick == name


def test_two_of_a_kind_alone_on_a_table_use_the_other_one():
    k = load_kitchen("armar3")
    states = {
        "cupa": ObjectState(0.0, "cupa", (2.55, 4.85, 0.80), "controltable", "green", "", "cup"),
        "cupb": ObjectState(0.0, "cupb", (3.25, 4.85, 0.80), "controltable", "red", "", "cup"),
    }
    listener = Listener(k, states, listener_xy=(2.9, 7.0))
    for name in states:
        d = describe_location(k, states, name, listener_pose=(2.9, 7.0))
        assert d.unambiguous and len(d.chain) == 2
        assert listener.resolve(d.chain).pick == name


# --------------------------------------------------------------------------- frames


def test_viewpoint_swaps_left_and_right():
    k = load_kitchen("armar3")
    # Two cups on the control table; the listener north of it looking south, the robot south looking north.
    states = {
        "cupa": ObjectState(0.0, "cupa", (2.55, 4.85, 0.80), "controltable", "green", "", "cup"),
        "cupb": ObjectState(0.0, "cupb", (3.25, 4.85, 0.80), "controltable", "red", "", "cup"),
    }
    listener_pose = (2.9, 7.0, -math.pi / 2)
    robot_pose = (2.9, 3.9, math.pi / 2)
    env = environment_model(k, states)
    by_listener = {(r.target, r.reference): r for r in relations(env, listener_pose=listener_pose)}
    by_robot = {(r.target, r.reference): r for r in relations(env, viewpoint="robot", robot_pose=robot_pose)}
    # Looking south, +x is on your left: cup b (east) is to the left of cup a for the listener ...
    assert by_listener["cupb", "cupa"].best()[0] == "left"
    assert by_listener["cupa", "cupb"].best()[0] == "right"
    # ... and to the right of it for the robot facing north.
    assert by_robot["cupb", "cupa"].best()[0] == "right"
    assert by_robot["cupb", "cupa"].frames["right"] == "robot"

    mine = describe_location(k, states, "cupb", listener_pose=listener_pose)
    robots = describe_location(k, states, "cupb", viewpoint="robot", robot_pose=robot_pose)
    # The table is 1 m long: its sides are the shortest way to tell the cups apart.
    assert mine.text == "The red cup is on the left side of the control table."
    assert robots.text == "The red cup is on the right side of the control table from where I stand."
    assert robots.viewpoint == "robot" and robots.chain[1].frame == "robot"
    assert Listener(k, states, robot_pose=robot_pose).resolve(robots.chain).pick == "cupb"
    assert Listener(k, states, listener_xy=listener_pose[:2]).resolve(mine.chain).pick == "cupb"


@settings(max_examples=25, deadline=None)
@given(x=st.floats(0.5, 5.5), y=st.floats(4.0, 10.8))
def test_left_of_a_reference_is_right_of_it_from_the_opposite_side(x, y):
    k = load_kitchen("armar3")
    states = initial_states(k)
    env = environment_model(k, states)
    cx, cy = env.entity("bowl").centroid
    if math.hypot(x - cx, y - cy) < 0.5:
        return
    opposite = (2 * cx - x, 2 * cy - y)
    here = {(r.target, r.reference): r for r in relations(env, listener_pose=(x, y))}
    there = {(r.target, r.reference): r for r in relations(env, listener_pose=opposite)}
    for (a, b), rel in here.items():
        if b != "bowl":
            continue
        assert rel.directions["left"] == pytest.approx(there[a, b].directions["right"], abs=1e-9)
        assert rel.directions["right"] == pytest.approx(there[a, b].directions["left"], abs=1e-9)


# --------------------------------------------------------------------------- chains, nesting, templates


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_every_chain_starts_with_the_support_and_realizes_each_node(seed):
    k = load_kitchen("armar3")
    states, _ = random_layout(k, seed, duplicates=3)
    for name, s in states.items():
        d = describe_location(k, states, name)
        assert d.chain[0].direction in ("on", "in") and d.chain[0].reference == s.facility
        assert d.text.endswith(".") and d.text[0].isupper()
        assert d.location in d.text
        for node in d.chain:
            assert node.reference_noun in d.text
            assert 0.0 <= node.probability <= 1.0 and node.distance_m >= 0.0
            assert node.describes < len(d.chain)
            if node.describes >= 0:
                assert node.target == d.chain[node.describes].reference


def test_nested_chain_pins_down_a_reference_that_is_not_unique():
    k = load_kitchen("armar3")
    # Three cups in a row on the control table; a bowl behind the middle one, and a second bowl
    # on place setting 1, so "the bowl" alone would not do.
    states = {
        "cupa": ObjectState(0.0, "cupa", (2.45, 4.70, 0.80), "controltable", "green", "", "cup"),
        "cupb": ObjectState(0.0, "cupb", (2.90, 4.70, 0.80), "controltable", "red", "", "cup"),
        "cupc": ObjectState(0.0, "cupc", (3.35, 4.70, 0.80), "controltable", "blue", "", "cup"),
        "bowl": ObjectState(0.0, "bowl", (2.90, 4.95, 0.79), "controltable", "white", "", "bowl"),
        "bowl2": ObjectState(0.0, "bowl2", (1.90, 4.90, 0.79), "placesetting1", "white", "", "bowl"),
    }
    d = describe_location(k, states, "cupb", listener_pose=(2.9, 7.0))
    assert d.unambiguous
    assert d.text == "The red cup is on the control table, next to the bowl on the control table."
    assert [(n.reference, n.direction, n.describes) for n in d.chain] == [
        ("controltable", "on", -1),
        ("bowl", "next_to", -1),
        ("controltable", "on", 1),
    ]
    assert d.chain[2].target == "bowl" and d.chain[2].target_noun == "the bowl"
    assert Listener(k, states, listener_xy=(2.9, 7.0)).resolve(d.chain).pick == "cupb"


def test_held_object_is_in_the_robots_hand():
    k = load_kitchen("armar3")
    states = initial_states(k)
    states["greencup"] = replace(states["greencup"], held_by="right", facility="")
    d = describe_location(k, states, "greencup")
    assert d.text == "I am holding the green cup in my right hand."
    assert d.chain[0].direction == "in" and d.location == "in my right hand"


def test_unknown_object_lists_the_known_ones():
    k = load_kitchen("armar3")
    with pytest.raises(UnknownNameError, match=r"unknown object 'teapot'; known objects: .*greencup.*redcup"):
        describe_location(k, initial_states(k), "teapot")


def test_robot_viewpoint_without_a_pose_is_refused():
    k = load_kitchen("armar3")
    with pytest.raises(QueryError, match="robot's base pose"):
        describe_location(k, initial_states(k), "greencup", viewpoint="robot")
    with pytest.raises(QueryError, match="'listener' or 'robot'"):
        describe_location(k, initial_states(k), "greencup", viewpoint="sideways")  # type: ignore[arg-type]


def test_templates_are_data_and_a_missing_direction_is_named(tmp_path):
    good = (data_dir("templates") / "en" / "spatial.toml").read_text()
    custom = tmp_path / "spatial.toml"
    custom.write_text(good.replace('on = "on {{ ref }}"', 'on = "on top of {{ ref }}"'))
    k = load_kitchen("armar3")
    tpl = spatial.load_spatial_templates(custom)
    assert (
        describe_location(k, initial_states(k), "bowl", templates=tpl).text
        == "The blue bowl is on top of the control table."
    )
    broken = tmp_path / "broken.toml"
    broken.write_text(good.replace('behind = "behind {{ ref }}"\n', ""))
    with pytest.raises(TemplateError, match=r"broken.toml: \[direction\] lacks behind"):
        spatial.load_spatial_templates(broken)
    unfilled = tmp_path / "unfilled.toml"
    unfilled.write_text(good.replace('on = "on {{ ref }}"', 'on = "on {{ reff }}"'))
    with pytest.raises(TemplateError, match="reff"):
        describe_location(k, initial_states(k), "bowl", templates=spatial.load_spatial_templates(unfilled))


# --------------------------------------------------------------------------- memory


class FakeMemory:
    """What where() reads of a MemoryReader: object_states, object_names, episodes (one, in armar3)."""

    def __init__(self, states: list[ObjectState]):
        self.states = sorted(states, key=lambda s: s.t)

    def object_states(self, *, name=None, t_from=None, t_to=None, episode_id=None):
        return [
            s
            for s in self.states
            if (name is None or s.name == name)
            and (t_from is None or s.t >= t_from)
            and (t_to is None or s.t <= t_to)
        ]

    def object_names(self):
        return sorted({s.name for s in self.states})

    def episodes(self):
        t0, t1 = self.states[0].t, self.states[-1].t
        return [EpisodeInfo("ep1", "pr2", "armar3", "", "", t0, t0, t1, "UTC", "test", "", 0, {}, 0.0)]


def test_where_answers_for_any_time_of_the_episode():
    k = load_kitchen("armar3")
    t0 = 1_490_757_888.0
    start = initial_states(k)
    moved = ObjectState(t0 + 30, "greencup", (2.7, 4.8, 0.80), "controltable", "green", "", "cup")
    held = ObjectState(t0 + 20, "greencup", (2.6, 9.4, 1.1), "", "green", "right", "cup")
    memory = FakeMemory([replace(s, t=t0) for s in start.values()] + [held, moved])
    assert where(memory, "greencup", at=t0 + 5).text == "The green cup is on the sink."
    assert where(memory, "greencup", at=t0 + 25).text == "I am holding the green cup in my right hand."
    assert where(memory, "greencup").text.startswith("The green cup is on the control table")
    assert spatial.objects_at(memory, t0 + 25)["greencup"].held_by == "right"
    with pytest.raises(UnknownNameError, match="known objects: .*greencup"):
        where(memory, "teapot")


def test_narrator_gets_a_location_phrase():
    k = load_kitchen("armar3")
    states = initial_states(k)
    states["greencup"] = ObjectState(0.0, "greencup", (2.75, 4.85, 0.80), "controltable", "green", "", "cup")
    states["cup2"] = ObjectState(0.0, "cup2", (3.25, 4.85, 0.80), "controltable", "red", "", "cup")
    d = describe_location(k, states, "greencup")
    assert d.location.startswith("on the ") and "control table" in d.location and not d.location.endswith(".")
    assert d.text == f"The green cup is {d.location}."


def test_benchmark_smoke():
    from benchmarks import spatial_speed

    figures = spatial_speed.run(quick=True)
    assert figures["entities"] == 50.0
    assert figures["describe_ms_per_description"] > 0
    assert "budget_describe_ms_per_description" in figures


def _memory_file(tmp_path):
    from review_app.episode.model import EpisodeMeta
    from review_app.memory import Memory, PlatformRecord, ingest_records

    k = load_kitchen("armar3")
    t0 = 1_490_757_888.0
    states = [replace(s, t=t0) for s in initial_states(k).values()]
    states.append(ObjectState(t0 + 30, "greencup", (3.25, 4.85, 0.80), "controltable", "green", "", "cup"))
    states.append(ObjectState(t0 + 30, "redcup", (2.55, 4.85, 0.80), "controltable", "red", "", "cup"))
    meta = EpisodeMeta("ep1", "pr2", "armar3", "", "breakfast", t0)
    # The robot drives to the south side of the control table and faces north.
    move = PlatformRecord((2.6, 8.0, -1.57), (2.9, 3.95, 1.5708), t0 + 1, t0 + 10)
    path = tmp_path / "mem.sqlite"
    with Memory.open(path) as memory:
        ingest_records(memory, meta, [move], objects=states, t_start=t0, t_stop=t0 + 60)
    return path, t0


def test_where_command_reads_the_memory(tmp_path, capsys):
    from review_app.cli.program import main

    path, t0 = _memory_file(tmp_path)
    assert main(["where", "--memory", str(path), "greencup", "--at", str(t0 + 5)]) == 0
    assert capsys.readouterr().out == "The green cup is on the sink.\n"
    assert main(["where", "--memory", str(path), "greencup"]) == 0
    listener_text = capsys.readouterr().out
    assert listener_text.startswith("The green cup is on the ") and "control table" in listener_text
    assert main(["where", "--memory", str(path), "greencup", "--viewpoint", "robot", "--json"]) == 0
    import json

    out = json.loads(capsys.readouterr().out)
    # From the south facing north, the green cup (east of the red cup and the table's middle) is on the right.
    assert out["text"].startswith("The green cup is on the right side of the control table")
    assert out["text"].endswith(" from where I stand.")
    assert out["viewpoint"] == "robot" and out["chain"][0]["reference"] == "controltable"
    assert main(["where", "--memory", str(path), "teapot"]) == 2
    err = capsys.readouterr().err
    assert "unknown object 'teapot'" in err and "greencup" in err and "Traceback" not in err


def test_where_robot_viewpoint_before_any_move_is_a_clear_error(tmp_path):
    from review_app.memory.store import Memory

    path, t0 = _memory_file(tmp_path)
    with Memory.open(path, create=False) as memory:
        with pytest.raises(QueryError, match="no base move"):
            where(memory, "greencup", at=t0 + 0.5, viewpoint="robot")
        # Half way through the move the pose is interpolated: no error.
        assert where(memory, "greencup", at=t0 + 5, viewpoint="robot").text == "The green cup is on the sink."


def test_relation_words_are_counted_as_people_use_them():
    from benchmarks.spatial_usage import count_relations

    assert count_relations("Place the kettle on the middle shelf, to the left of the glove.") == {
        "on": 1,
        "left": 1,
    }
    assert count_relations("Turn left and walk towards the large pot on the counter.") == {
        "navigation": 1,
        "on": 1,
    }
    assert count_relations("The mug is in front of the couch, in the living room.") == {"front": 1, "in": 1}


def test_usage_benchmark_compares_with_alfred():
    from benchmarks import spatial_usage

    figures = spatial_usage.run(quick=True)
    assert figures["ours_descriptions"] > 10
    shares = [v for k, v in figures.items() if k.startswith("ours_share_")]
    assert sum(shares) == pytest.approx(100.0)
    assert "alfred_note" not in figures, figures["alfred_note"]  # the samples ship in tests/data
    assert figures["alfred_sentences"] >= 30
    assert figures["alfred_share_on_pct"] > 0 and figures["alfred_share_left_pct"] > 0


def test_an_object_far_from_everything_still_gets_a_direction():
    k = load_kitchen("armar3")
    states = initial_states(k)
    # On the floor in the middle of the room, 1.4 m in front of the sideboard (its front faces -x).
    states["greencup"] = ObjectState(0.0, "greencup", (2.6, 7.1, 0.05), "", "green", "", "cup")
    d = describe_location(k, states, "greencup")
    assert d.text == "The green cup is in front of the sideboard."
    assert d.chain[0].frame == "intrinsic" and d.chain[0].distance_m == pytest.approx(3.8 - 2.64, abs=1e-6)
    # 2.1 m east of the control table, the nearest facility: seen from the middle of the room
    # (north of the table, looking south), east is on the left.
    states["greencup"] = ObjectState(0.0, "greencup", (5.5, 4.2, 0.05), "", "green", "", "cup")
    far = describe_location(k, states, "greencup")
    assert far.text == "The green cup is to the left of the control table."
    assert far.chain[0].frame == "listener" and far.chain[0].distance_m > 2.0


def test_where_falls_back_to_the_dynamic_objects_map_for_objects_never_seen():
    t0 = 1_490_757_888.0
    memory = FakeMemory([ObjectState(t0, "greencup", (2.45, 10.0, 0.98), "sink", "green", "", "cup")])
    assert where(memory, "plate", at=t0).text == "The white plate is on place setting 1."


def test_where_describes_an_object_in_its_own_kitchen_in_a_memory_of_two(tmp_path):
    from review_app.episode.model import EpisodeMeta
    from review_app.memory import Memory, ingest_records

    path, t0 = _memory_file(tmp_path)
    loft = load_kitchen("loft")
    later = t0 + 86_400
    with Memory.open(path) as memory:
        ingest_records(
            memory,
            EpisodeMeta("ep2", "pr2", "loft", "", "breakfast", later),
            [],
            objects=[replace(s, t=later) for s in initial_states(loft).values()],
            t_start=later,
            t_stop=later + 60,
        )
        # The green cup was last seen in the armar3 kitchen; the jam lives in the loft.
        assert where(memory, "greencup").chain[0].reference == "controltable"
        assert where(memory, "jam").text == "The strawberry jam is in the larder."
        assert where(memory, "greencup", at=t0 + 5).text == "The green cup is on the sink."


def test_landmark_adds_a_nearby_object_as_people_do():
    k = load_kitchen("armar3")
    states = initial_states(k)
    # The green cup put down on the control table, east of the bowl.
    states["greencup"] = ObjectState(0.0, "greencup", (3.25, 4.95, 0.80), "controltable", "green", "", "cup")
    plain = describe_location(k, states, "greencup")
    assert plain.text == "The green cup is on the control table."
    rich = describe_location(k, states, "greencup", landmark=True)
    assert rich.text == "The green cup is on the control table, to the left of the bowl."
    assert rich.unambiguous and Listener(k, states).resolve(rich.chain).pick == "greencup"
