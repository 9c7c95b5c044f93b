"""Number words come from the language's data file, not from code."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from review_app.errors import DataFileError, UnknownNameError
from review_app.number_words import load_number_words
from review_app.paths import data_dir


def test_english_numbers_are_spelled_and_read_from_its_data_file() -> None:
    en = load_number_words("en")
    assert en.path == data_dir("templates") / "en" / "lang.toml"
    assert [en.spell(n) for n in (0, 7, 13, 20, 21, 99, 100, 305, 999)] == [
        "zero", "seven", "thirteen", "twenty", "twenty one", "ninety nine",
        "one hundred", "three hundred five", "nine hundred ninety nine",
    ]  # fmt: skip
    assert en.spell(1000) is None
    assert en.spoken_words(2024) == ["two", "zero", "two", "four"]  # digit by digit beyond 999
    assert (
        en.value("Twelve") == 12 and en.value("an") == 1 and en.value("42") == 42 and en.value("cup") is None
    )


def test_narration_counts_are_words_only_inside_the_spelled_range() -> None:
    en, de = load_number_words("en"), load_number_words("de")
    assert (en.count_word(3), en.count_word(12), en.count_word(13), en.count_word(0)) == (
        "three",
        "twelve",
        "13",
        "0",
    )
    assert (de.count_word(3), de.count_word(13)) == ("drei", "13")


def test_a_language_without_patterns_says_only_the_numbers_it_lists() -> None:
    de = load_number_words("de")
    assert de.spell(20) == "zwanzig" and de.spell(21) is None
    assert de.spoken_words(21) == ["zwei", "eins"]
    assert de.value("zwölf") == 12


def test_a_new_language_is_a_data_file(tmp_path: Path) -> None:
    folder = tmp_path / "xx"
    folder.mkdir()
    (folder / "lang.toml").write_text(
        'spelled_numbers = [1, 3]\n[number_words]\n1 = "un"\n2 = "deux"\n3 = "trois"\n20 = "vingt"\n'
        '[number_patterns]\ntens = "{tens}-{ones}"\n',
        encoding="utf-8",
    )
    xx = load_number_words("xx", tmp_path)
    assert xx.spell(23) == "vingt-trois" and xx.count_word(2) == "deux" and xx.count_word(20) == "20"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('[number_words]\none = "1"\n', "[number_words] one = '1': give a number = \"its word\""),
        (
            '[number_patterns]\ntens = "{tens}"\n',
            "[number_patterns] tens = '{tens}' must use exactly {ones} and {tens}",
        ),
        ('[number_patterns]\nthousands = "{n} k"\n', "unknown pattern 'thousands'; valid: tens, hundreds"),
        ('spelled_numbers = "12"\n', "spelled_numbers must be [lowest, highest]"),
        ("counts_one = [1]\n", "counts_one must be a list of words"),
    ],
)
def test_malformed_number_words_name_file_and_field(tmp_path: Path, text: str, message: str) -> None:
    (tmp_path / "xx").mkdir()
    path = tmp_path / "xx" / "lang.toml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(DataFileError) as caught:
        load_number_words("xx", tmp_path)
    assert str(caught.value).startswith(f"{path}: ") and message in str(caught.value)


def test_unknown_language_lists_the_known_ones(tmp_path: Path) -> None:
    shutil.copytree(data_dir("templates") / "en", tmp_path / "en")
    with pytest.raises(UnknownNameError, match=r"unknown language 'fr'; known languages: en$"):
        load_number_words("fr", tmp_path)
    with pytest.raises(UnknownNameError, match="unknown language '../en'"):
        load_number_words("../en", tmp_path)
