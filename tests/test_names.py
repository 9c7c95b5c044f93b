"""Names of a kitchen's things: its own names.toml, else its ids' words."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from review_app.errors import DataFileError
from review_app.paths import data_dir
from review_app.world import default_phrases, load_kitchen, words_of


def _kitchen_with_names(tmp_path: Path, text: str):  # a copy of the loft kitchen with its own names.toml
    folder = tmp_path / "maps" / "loft"
    shutil.copytree(data_dir("maps") / "loft", folder)
    (folder / "names.toml").write_text(text, encoding="utf-8")
    return load_kitchen(str(folder), scenes_dir=data_dir("scenes"))


def test_ids_are_said_as_their_words() -> None:
    assert words_of("coffeeMachine") == "coffee machine"
    assert words_of("sideboard2") == "sideboard 2"
    assert words_of("dining_table") == "dining table"
    assert default_phrases("coffeeMachine2") == ("coffeemachine2", "coffee machine 2", "coffee machine")
    assert default_phrases("island") == ("island",)


def test_bundled_kitchens_name_their_things_in_their_map_folders() -> None:
    armar3 = load_kitchen("armar3")
    assert armar3.names.path == data_dir("maps") / "armar3" / "names.toml"
    assert armar3.names.spoken("placesetting1")[:3] == ("placesetting1", "place setting 1", "place setting")
    assert armar3.names.spoken("fridge") == ("fridge",)
    assert armar3.names.shown("fridge") is None  # shown names are the language's table's
    assert load_kitchen("loft").names.spoken("diningtable") == ("diningtable", "dining table")


def test_a_kitchen_names_its_things_per_language_with_cases(tmp_path: Path) -> None:
    kitchen = _kitchen_with_names(
        tmp_path,
        '[en.diningtable]\nname = "the big table"\nspoken = ["Big  Table"]\n'
        '[de.diningtable]\nname = { nom = "der Esstisch", dat = "dem Esstisch" }\n'
        '[en]\nisland = "the kitchen island"\n',
    )
    names = kitchen.names
    assert names.shown("diningtable") == "the big table"
    assert names.spoken("diningtable") == ("diningtable", "big table")
    assert names.shown("diningtable", "de", "dat") == "dem Esstisch"
    assert names.shown("diningtable", "de", "acc") == "der Esstisch"  # a case not given: the nominative
    assert names.shown("island") == "the kitchen island" and names.shown("island", "de") is None
    assert names.shown("larder") is None


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[en.island\n", "not valid TOML"),
        ('colour = "red"\n', "top-level tables are languages ([en.THING], [de.THING]); 'colour' is not one"),
        (
            '[en.sofa]\nname = "the sofa"\n',
            "[en.sofa]: the kitchen has no 'sofa'; its facilities, marks and objects: basin",
        ),
        ('[en.island]\nnames = "the island"\n', "[en.island]: unknown field(s) names; valid: name, spoken"),
        ('[en.island]\nspoken = "island"\n', "[en.island]: field 'spoken' must be a list of phrases"),
        ("[en.island]\nname = 3\n", "[en.island]: field 'name' must be a string or a table of cases"),
    ],
)
def test_malformed_names_file_is_refused_naming_file_and_table(
    tmp_path: Path, text: str, message: str
) -> None:
    with pytest.raises(DataFileError) as caught:
        _kitchen_with_names(tmp_path, text)
    assert str(caught.value).startswith(str(tmp_path / "maps" / "loft" / "names.toml"))
    assert message in str(caught.value)
