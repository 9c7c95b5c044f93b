"""Every value the English narration states, recomputed from the episode file (issue 14, item 7).

For each bundled scenario, a generated day in both kitchens and the two ALFRED samples, the
episode is written, read back from its file and segmented; the narrator tells it at all 27
levels; :mod:`tests.narration_truth` recomputes each number, direction, turn sense, count and
landmark of every sentence from the episode file alone (base poses from the samples, TCP
positions by forward kinematics, landmarks from the map files), never calling the narrator or
the segmenter, and compares within the rounding the sentence shows.

Every claim must agree: none is excused.
"""

from __future__ import annotations

import collections
from dataclasses import dataclass
from pathlib import Path

import pytest

from review_app.episode import Episode, read_episode, write_episode
from review_app.importers import import_alfred
from review_app.memory import segment_episode
from review_app.narrate import Levels, narrate_records
from review_app.robot import load_robot
from review_app.simulate import available_scenarios, generate_day, simulate, simulate_scenario
from review_app.world import load_kitchen
from tests.narration_truth import Report, Truth, check_segments

LEVELS = [Levels(e, a, s) for e in (1, 2, 3) for a in (1, 2, 3) for s in (1, 2, 3)]


@dataclass
class Checked:
    report: Report
    by_kind: collections.Counter[str]


def _kind(disagreement: str) -> str:
    return disagreement.rsplit("': ", 1)[-1].split(" said ")[0]


def _episodes(tmp: Path) -> dict[str, Path]:
    robot = load_robot()
    out: dict[str, Path] = {}
    for name in available_scenarios():
        ep = simulate(name, seed=0, hours=0.1 if name == "day" else None)
        out[name] = tmp / f"{name}.mcap"
        write_episode(ep, out[name])
    for kitchen in ("armar3", "loft"):
        ep = simulate_scenario(generate_day(0.1, 3, kitchen, robot=robot), seed=3, robot=robot)
        out[f"day-{kitchen}"] = tmp / f"day-{kitchen}.mcap"
        write_episode(ep, out[f"day-{kitchen}"])
    data = Path(__file__).resolve().parent / "data" / "alfred"
    for sample in sorted(data.glob("*.traj_data.json")):
        result = import_alfred(sample, map_root=tmp / "maps", robot=robot)
        key = "alfred-" + sample.name.split("-")[1]
        out[key] = tmp / f"{key}.mcap"
        write_episode(result.episode, out[key])
    return out


def _kitchen_of(ep: Episode, tmp: Path):  # noqa: ANN202 - world.Kitchen
    imported = tmp / "maps" / ep.meta.map
    return load_kitchen(str(imported) if imported.is_dir() else ep.meta.map)


@pytest.fixture(scope="module")
def checked(tmp_path_factory: pytest.TempPathFactory) -> Checked:
    tmp = tmp_path_factory.mktemp("truth")
    robot = load_robot()
    total = Report()
    for path in _episodes(tmp).values():
        ep = read_episode(path)
        kitchen = _kitchen_of(ep, tmp)
        records = segment_episode(ep, robot, kitchen)
        truth = Truth(read_episode(path), robot, kitchen)  # the checker's own read of the file
        for levels in LEVELS:
            segments = narrate_records(records, kitchen, levels, object_states=ep.objects)
            total.add(check_segments(truth, segments))
    return Checked(total, collections.Counter(_kind(d) for d in total.disagreements))


def test_every_sentence_is_understood_and_thousands_of_values_are_checked(checked: Checked) -> None:
    report = checked.report
    print(
        f"\ntruth checker: {report.sentences} sentences, {report.values} values, by kind {dict(checked.by_kind)}"
    )
    assert not report.unparsed, "sentences the checker cannot read:\n" + "\n".join(report.unparsed[:20])
    assert report.values >= 5000


def test_every_value_direction_count_and_landmark_is_true(checked: Checked) -> None:
    wrong = checked.report.disagreements
    assert not wrong, f"{len(wrong)} false values, by kind {dict(checked.by_kind)}:\n" + "\n".join(wrong[:20])


# ------------------------------------------------------- the cases issue 14 names, as told now
def _told(scenario: str, levels: Levels) -> dict[float, str]:
    """The English narration of a bundled scenario: sentence by its start (seconds into the episode)."""
    robot = load_robot()
    ep = simulate(scenario, seed=0)
    kitchen = load_kitchen(ep.meta.map)
    records = segment_episode(ep, robot, kitchen)
    t0 = float(ep.t[0])
    segments = narrate_records(records, kitchen, levels, object_states=ep.objects)
    return {round(s.t_start - t0, 2): s.text for s in segments}


def test_a_turn_on_the_spot_then_a_drive_forwards_is_told_forwards_at_its_driving_speed() -> None:
    # pick_and_place at 21.99 s: the base turns 165 degrees on the spot, then drives forwards;
    # it was told "I moved backwards ... with a speed of 0.19 m/s" (direction from the heading before
    # the turn, speed over the time spent turning too)
    told = _told("pick_and_place", Levels(3, 3, 2))
    assert told[21.99] == (
        "I moved forwards from the south to the centre of the kitchen, towards the fridge. "
        "I moved a total of 1.36 metres with a speed of 0.38 m/s and rotated 165 degrees to the left "
        "with a speed of 23.2 degrees/s, which took 7.12 seconds."
    )


def test_merged_moves_say_their_net_turn_with_its_sense_and_count_what_the_robot_did() -> None:
    told = _told("loft_breakfast", Levels(3, 2, 2))
    # was "..., three times. ... rotated 259 degrees to the left" (turns summed without their sign)
    assert told[149.9] == (
        "I started in open space, nearest to the diningtable and arrived around the vicinity of the "
        "diningtable. I moved a total of 1.56 metres with a speed of 0.27 m/s and rotated 94.3 degrees "
        "to the right with a speed of 7.75 degrees/s, which took 12.2 seconds."
    )
    # was "I moved around the shelf twice. ... without turning" for a net 84.8 degrees right
    assert told[0.0] == (
        "I moved around the shelf. I moved a total of 1.28 metres with a speed of 0.29 m/s and rotated "
        "84.8 degrees to the right with a speed of 12.8 degrees/s, which took 6.62 seconds."
    )


def test_one_approach_of_the_hand_is_one_move_of_the_path_it_travelled() -> None:
    # was "I moved my right hand around the jam four times, 366 mm in all" (four recorded segments of
    # one approach; the straight distances summed)
    told = _told("loft_breakfast", Levels(3, 2, 2))
    assert (
        told[58.63] == "I moved my right hand around the jam for a total of 370 mm with a speed of 172 mm/s."
    )
