"""A new kitchen from data files only: the cafe, whose facilities have multi-word names.

``maps/cafe/`` (its three maps and ``names.toml``), ``scenes/cafe.toml`` and
``scenes/scenarios/cafe_latte.toml`` are all there is of it: no code names it. The
scenario is simulated, ingested, narrated, located and asked about through the command
line, as a user would.
"""

from __future__ import annotations

import contextlib
import io
import json
import re
from pathlib import Path

import pytest

from review_app.cli.program import main
from review_app.paths import data_dir

PACKAGE = Path(__file__).resolve().parent.parent / "review_app"
#: The scenario runs 08:30-08:33 on 2024-05-06 in Berlin; asked later, the whole of it is known.
AT = "2024-05-06T12:00:00"


def _cli(*argv: str) -> str:
    """``review-app ARGV`` in process; its standard output (a byte stream behind text, as a terminal's)."""
    raw_out, raw_err = io.BytesIO(), io.BytesIO()
    out = io.TextIOWrapper(raw_out, encoding="utf-8", write_through=True)
    err = io.TextIOWrapper(raw_err, encoding="utf-8", write_through=True)
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(argv))
    out.flush()
    err.flush()
    assert code == 0, f"review-app {' '.join(argv)} exited {code}:\n{raw_err.getvalue().decode()}"
    return raw_out.getvalue().decode("utf-8")


@pytest.fixture(scope="module")
def memory(tmp_path_factory: pytest.TempPathFactory) -> str:
    folder = tmp_path_factory.mktemp("cafe")
    episode, memory = str(folder / "cafe.mcap"), str(folder / "memory.db")
    _cli("simulate", "cafe_latte", "--out", episode)
    _cli("ingest", "--quiet", "--memory", memory, episode)
    return memory


def test_the_kitchen_is_data_files_only() -> None:
    assert (data_dir("maps") / "cafe" / "names.toml").is_file() and (
        data_dir("scenes") / "cafe.toml"
    ).is_file()
    ids = (
        "milkFridge",
        "cupShelf",
        "serviceCounter",
        "espressoCup",
        "milkJug",
    )  # (coffeeMachine is a doc example)
    for path in PACKAGE.rglob("*.py"):
        text = path.read_text(encoding="utf-8")
        assert not re.search(r"\bcafe\b", text) and not any(i in text for i in ids), (
            f"{path} names the new kitchen"
        )
    assert re.search(
        r"^cafe_latte +\[cafe\]  third kitchen \(cafe, multi-word names\)", _cli("scenarios"), re.M
    )


def test_the_scenario_is_simulated_and_ingested_with_its_multi_word_names(memory: str) -> None:
    actions = _cli("records", "--memory", memory, "--type", "action").splitlines()
    assert [line.split(" -- ")[0] for line in actions[:4]] == [
        "action move pr2 serviceCounter cupShelf",
        "action grasp pr2 right cupShelf espressoCup",
        "action move pr2 cupShelf coffeeMachine",
        "action put-down pr2 right coffeeMachine espressoCup",
    ]
    assert all(line.split(" -- ")[1].startswith("success ") for line in actions) and len(actions) == 14
    grasps = _cli("records", "--memory", memory, "--type", "grasp").splitlines()
    assert [line.split()[1] for line in grasps] == ["espressoCup", "milkJug", "espressoCup"]


def test_narrations_show_the_kitchens_own_names_in_each_language(memory: str) -> None:
    levels = ("--semantic", "2", "--abstraction", "2", "--specificity", "2")
    en = _cli("narrate", "--memory", memory, *levels)
    assert "] I moved from the service counter to the cup shelf. It took " in en
    assert "] I picked up the espresso cup from the cup shelf with my right hand." in en
    assert "] I opened the milk fridge with my left hand." in en
    assert "] I poured the milk jug into the espresso cup." in en
    assert "coffeeMachine" not in en and "milkFridge" not in en
    de = _cli("narrate", "--memory", memory, *levels, "--lang", "de")
    assert "] Ich fuhr mit der Espressotasse vom Tassenregal zur Kaffeemaschine." in de  # contracted
    assert "] Ich öffnete den Milchkühlschrank mit meiner linken Hand." in de
    task = _cli("narrate", "--memory", memory, "--semantic", "1", "--abstraction", "2", "--specificity", "2")
    assert "] I brought the espresso cup from the cup shelf to the coffee machine." in task


def test_where_places_things_on_multi_word_facilities(memory: str) -> None:
    assert (
        _cli("where", "--memory", memory, "espressoCup").strip()
        == "The espresso cup is on the service counter."
    )
    assert _cli("where", "--memory", memory, "milkJug").strip() == "The milk jug is on the coffee machine."
    # 08:31:10, after it was put down at the coffee machine and before it was carried away
    before = _cli("where", "--memory", memory, "--at", "2024-05-06T08:31:10", "espressoCup")
    assert before.strip() == "The espresso cup is on the coffee machine."


def test_why_did_you_go_to_the_coffee_machine(memory: str) -> None:
    answer = json.loads(
        _cli(
            "ask", "--memory", memory, "--at", AT, "--format", "json", "Why did you go to the coffee machine?"
        )
    )
    assert (answer["kind"], answer["event"]) == ("why", "action move")
    assert answer["text"].startswith(
        "I moved to the coffee machine because I had to be at the coffee machine to pour the milk jug into "
        "the espresso cup"
    )
    moves = [p for p in answer["provenance"] if p["label"] == "action move"]
    assert len(moves) == 1  # the move that ended at the coffee machine, the second time


@pytest.mark.parametrize(
    ("question", "start"),
    [
        (
            "Why did you open the milk fridge?",
            "I opened the milk fridge because the milk fridge had to be open ",
        ),
        ("Why did you go to the espresso machine?", "I moved to the coffee machine because "),  # names.toml
        ("Why did you pick up the milk jug?", "I grasped the milk jug at the milk fridge because "),
        ("Where is the espresso cup?", "The espresso cup is on the service counter"),
    ],
)
def test_questions_name_things_as_people_say_them(memory: str, question: str, start: str) -> None:
    text = _cli("ask", "--memory", memory, "--at", AT, question).splitlines()[0]
    assert text.startswith(start), text
