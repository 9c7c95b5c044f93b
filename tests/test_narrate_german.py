"""German narration reads as a German writer writes (issue 14 item 6).

Every bundled scenario is narrated in German at all 27 levels (semantic x abstraction x
specificity), so every German template that a scenario reaches is rendered; each sentence
is checked for English left in it (function words and the kitchens' English display names
and object characteristics) and for a preposition and article a German writer contracts
("von dem" is "vom", "zu dem" "zum", "in dem" "im").
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from review_app.memory import segment_episode
from review_app.narrate import Levels, narrate_records
from review_app.robot import load_robot
from review_app.simulate import available_scenarios, simulate
from review_app.world import load_kitchen

LEVELS = [Levels(e, a, s) for e in (1, 2, 3) for a in (1, 2, 3) for s in (1, 2, 3)]
REPO = Path(__file__).resolve().parent.parent

#: English words that have no place in a German sentence.
ENGLISH_WORDS = frozenset(
    "the a of to from into onto on at with and but for by my I moved went grasped released "
    "picked put left right hands around near towards took it".split()
)
#: Words German and English write alike.
SHARED = frozenset({"in", "an", "hand", "was", "so", "stand"})
#: Pairs a German writer contracts.
UNCONTRACTED = ("von dem", "zu dem", "zu der", "in dem", "an dem", "bei dem", "in das", "an das")


def _english_names() -> set[str]:
    """The English display names and characteristics of the bundled kitchens' things, as words."""
    import tomllib

    out: set[str] = set()
    for kitchen in ("armar3", "loft", "cafe"):
        k = load_kitchen(kitchen)
        for thing in (*k.facilities, *k.marks, *k.objects):
            out.add(thing)
        for obj in k.objects.values():
            out.update(obj.characteristic.split())
        doc = tomllib.loads((REPO / "maps" / kitchen / "names.toml").read_text(encoding="utf-8"))
        for entry in doc.get("en", {}).values():
            name = entry.get("name") if isinstance(entry, dict) else entry
            if isinstance(name, str):
                out.update(w for w in re.findall(r"[A-Za-z]+", name) if w.lower() != "the")
    return {w for w in out if w.lower() not in SHARED}


@pytest.fixture(scope="module")
def german() -> dict[str, list[str]]:
    """scenario -> every German sentence it gets at the 27 levels."""
    robot = load_robot()
    out: dict[str, list[str]] = {}
    for name in available_scenarios():
        ep = simulate(name, seed=0, hours=0.05 if name == "day" else None)
        kitchen = load_kitchen(ep.meta.map)
        records = segment_episode(ep, robot, kitchen)
        texts: list[str] = []
        for levels in LEVELS:
            segments = narrate_records(records, kitchen, levels, lang="de", object_states=ep.objects)
            texts.extend(f"{levels}: {s.text}" for s in segments)
        out[name] = texts
    return out


def test_every_scenario_is_told_in_german_at_every_level(german: dict[str, list[str]]) -> None:
    assert set(german) == set(available_scenarios())
    for name, texts in german.items():
        assert texts, name
        assert all(t.split(": ", 1)[1].startswith("Ich ") for t in texts), name


def test_no_english_word_is_left_in_german(german: dict[str, list[str]]) -> None:
    english = {w.lower() for w in ENGLISH_WORDS | _english_names()}
    bad = [
        f"{name} {t!r}: {w!r}"
        for name, texts in german.items()
        for t in texts
        for w in re.findall(r"[A-Za-zÄÖÜäöüß0-9]+", t.split(": ", 1)[1])
        if w.lower() in english
    ]
    words = sorted({b.rsplit(": ", 1)[1] for b in bad})
    assert not bad, f"{len(bad)} English words ({', '.join(words)}):\n" + "\n".join(bad[:30])


def test_prepositions_and_articles_are_contracted(german: dict[str, list[str]]) -> None:
    pattern = re.compile(r"\b(?:" + "|".join(UNCONTRACTED) + r")\b", re.IGNORECASE)
    bad = [f"{name}: {t!r}" for name, texts in german.items() for t in texts if pattern.search(t)]
    assert not bad, f"{len(bad)} uncontracted pairs:\n" + "\n".join(bad[:30])


def test_a_container_is_taken_out_of_and_a_surface_put_onto(german: dict[str, list[str]]) -> None:
    cafe = "\n".join(german["cafe_latte"])  # the milk fridge is a container in scenes/cafe.toml
    assert "Ich nahm das Milchkännchen mit meiner rechten Hand aus dem Milchkühlschrank." in cafe
    assert "Ich stellte die Espressotasse auf die Theke." in cafe  # a surface: auf + accusative
    green = "\n".join(german["green_cup"])
    assert "Ich hob die grüne Tasse mit meiner rechten Hand von der Spüle auf." in green
    assert (
        "Ich fuhr mit der grünen Tasse von der Spülmaschine zum Gedeck 1." in green
    )  # carried, then the way


def test_the_transcript_title_is_german() -> None:
    from review_app.narrate import NarrationQuery, transcript_title

    query = NarrationQuery(levels=Levels(3, 2, 2))
    assert (
        transcript_title(query, lang="de")
        == "Erzählung des Gedächtnisses (semantisch 3, Abstraktion 2, Spezifität 2)"
    )
    assert transcript_title(query) == "Narration of the memory (semantic 3, abstraction 2, specificity 2)"


def test_object_characteristics_are_german(german: dict[str, list[str]]) -> None:
    told = "\n".join(german["pick_and_place"])
    assert "(mit Schokoladengeschmack)" in told
    assert "(chocolate flavour)" not in told


def test_imported_alfred_scenes_are_told_with_german_names(tmp_path: Path) -> None:
    """ALFRED's object types ("counter", "pot", "counterCenter", "counter2") get German names too."""
    from review_app.importers import import_alfred

    robot = load_robot()
    told: list[str] = []
    for sample in sorted((REPO / "tests" / "data" / "alfred").glob("*.traj_data.json")):
        ep = import_alfred(sample, map_root=tmp_path / "maps", robot=robot).episode
        kitchen = load_kitchen(str(tmp_path / "maps" / ep.meta.map))
        ids = {w.lower() for w in (*kitchen.facilities, *kitchen.marks, *kitchen.objects)}
        records = segment_episode(ep, robot, kitchen)
        for levels in LEVELS:
            for s in narrate_records(records, kitchen, levels, lang="de", object_states=ep.objects):
                told.append(s.text)
                left = [w for w in re.findall(r"[A-Za-z0-9]+", s.text) if w.lower() in ids]
                assert not left, f"{sample.name} {levels}: ids {left} in {s.text!r}"
    text = "\n".join(told)
    assert "Ich brachte den Topf von der Arbeitsfläche zur Spüle." in text
    assert "Ich hob den Wasserkocher mit meiner rechten Hand vom Herd auf." in text
    assert "abseits von der Mitte der Arbeitsfläche" in text


def test_a_numbered_or_suffixed_id_is_named_from_its_listed_base() -> None:
    from review_app.narrate.language import _language

    de = _language("de", None)
    assert de.name("counter2", "dat") == "der zweiten Arbeitsfläche"  # the second counter
    assert de.name("pot2", "acc") == "den zweiten Topf"
    assert de.name("lettucesliced2", "acc") == "den zweiten geschnittenen Salat"
    assert de.name("counter12", "nom") == "die Arbeitsfläche 12"  # no ordinal word listed
    assert de.name("counterCenter", "nom") == "die Mitte der Arbeitsfläche"
    assert de.name("fridgeHandle", "dat") == "dem Griff des Kühlschranks"
    assert de.name("xyzzy", "dat") == "xyzzy"  # nothing to build it from: left as it is
