"""The template sandbox: hostile templates in a user's templates folder give clear errors, never a
traceback, a leaked file or a runaway render; the bundled narration is unchanged."""

from __future__ import annotations

import dataclasses
import os
import shutil
import subprocess
import sys
import tracemalloc
from pathlib import Path

import pytest
from narration_examples import EXAMPLE2_TEXT, T0, example1, example2

from review_app import spatial
from review_app.episode.model import EpisodeMeta, ObjectState
from review_app.errors import ReviewAppError, TemplateError, TemplateSandboxError
from review_app.memory import Memory, ingest_records
from review_app.memory.records import ActionRecord, Record
from review_app.narrate import Levels, narrate_records
from review_app.paths import data_dir
from review_app.templating import SandboxLimits, TemplateSandbox
from review_app.world.kitchen import Kitchen, load_kitchen

MOVE = Path("en") / "action" / "move.j2"


@pytest.fixture(scope="module")
def kitchen() -> Kitchen:
    return load_kitchen("armar3")


@pytest.fixture
def root(tmp_path: Path) -> Path:
    """A user's templates folder: a copy of the bundled English one."""
    root = tmp_path / "templates"
    shutil.copytree(data_dir("templates") / "en", root / "en")
    return root


def _with_move(root: Path, text: str) -> Path:
    """Replace the template of the plan step "move" (the first sentence of example 2)."""
    path = root / MOVE
    path.write_text(text, encoding="utf-8")
    return path


def _narrate(root: Path, kitchen: Kitchen) -> list[str]:
    return [s.text for s in narrate_records(example2(), kitchen, Levels(2, 1, 1), templates_dir=root)]


# ------------------------------------------------------------------ files: nothing outside the folder


def test_an_absolute_include_is_refused_naming_the_template_and_line(root: Path, kitchen: Kitchen) -> None:
    path = _with_move(root, 'I moved.\n{% include "/etc/passwd" %}\n')
    with pytest.raises(TemplateSandboxError) as err:
        _narrate(root, kitchen)
    message = str(err.value)
    assert message.startswith(f"template {path}: '/etc/passwd' is refused: an absolute path; ")
    assert f"templates may read only files inside {root / 'en'}" in message
    assert message.endswith("(line 2)")
    assert "root:" not in message


def test_a_parent_path_is_refused(root: Path, kitchen: Kitchen, tmp_path: Path) -> None:
    (tmp_path / "secret.j2").write_text("SECRET", encoding="utf-8")
    path = _with_move(root, '{% include "../../secret.j2" %}')
    with pytest.raises(
        TemplateSandboxError, match=r"'\.\./\.\./secret\.j2' is refused: '\.\.' leaves the folder"
    ):
        _narrate(root, kitchen)
    # The same include made at render time (a name built in the template) goes through the same check.
    _with_move(root, '{% set up = ".." %}{% include up ~ "/../secret.j2" %}')
    with pytest.raises(TemplateSandboxError, match=r"template .*move\.j2: '\.\./\.\./secret\.j2' is refused"):
        _narrate(root, kitchen)
    assert path.is_file()


def test_a_symlink_leading_out_of_the_folder_is_refused(root: Path, kitchen: Kitchen, tmp_path: Path) -> None:
    secret = tmp_path / "secret.txt"
    secret.write_text("SECRET", encoding="utf-8")
    (root / "en" / "action" / "notes.j2").symlink_to(secret)
    (root / "en" / "action" / "inside.j2").symlink_to(root / "en" / "action" / "grasp.j2")
    _with_move(root, 'I moved.\n\n{% include "action/notes.j2" %}')
    with pytest.raises(TemplateSandboxError) as err:
        _narrate(root, kitchen)
    assert f"'action/notes.j2' is refused: it is a link to {secret}, outside" in str(err.value)
    assert str(err.value).endswith("(line 3)")
    # A link that stays inside the folder is fine.
    _with_move(root, 'I moved{% include "action/inside.j2" ignore missing %}.')
    assert "SECRET" not in " ".join(_narrate(root, kitchen))


def test_a_log_action_name_cannot_reach_outside_the_folder(
    root: Path, kitchen: Kitchen, tmp_path: Path
) -> None:
    (tmp_path / "leak.j2").write_text("LEAKED {{ action }}", encoding="utf-8")
    hostile = ActionRecord(
        "../../../leak", ("armar3", "sink"), ("agent", "location"), T0, T0 + 1, "success", "ex2", 11
    )
    text = narrate_records([hostile], kitchen, Levels(2, 1, 1), templates_dir=root)[0].text
    assert "LEAKED" not in text and text  # told with action/default.j2
    nul = dataclasses.replace(hostile, name="move\0")
    assert narrate_records([nul], kitchen, Levels(2, 1, 1), templates_dir=root)[0].text


def test_binary_and_non_utf8_includes_are_clear_errors(root: Path, kitchen: Kitchen) -> None:
    (root / "en" / "blob.j2").write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR")
    (root / "en" / "latin1.j2").write_bytes("caf\xe9".encode("latin-1"))
    _with_move(root, '{% include "blob.j2" %}')
    with pytest.raises(
        TemplateSandboxError, match=r"blob\.j2 is a binary file, not a text template \(line 1\)"
    ):
        _narrate(root, kitchen)
    _with_move(root, 'x\n{% include "latin1.j2" %}')
    with pytest.raises(TemplateSandboxError, match=r"latin1\.j2 is not UTF-8 text \(byte 3 is b'\\xe9'\)"):
        _narrate(root, kitchen)
    # The template itself, not an include.
    (root / MOVE).write_bytes(b"I moved \xff.")
    with pytest.raises(TemplateSandboxError, match=r"move\.j2 is not UTF-8 text"):
        _narrate(root, kitchen)


# ------------------------------------------------------------------ limits


def test_string_repetition_is_refused_before_it_allocates(root: Path, kitchen: Kitchen) -> None:
    _with_move(root, 'I moved.\n{{ "ab" * 100000000 }}')
    tracemalloc.start()
    try:
        with pytest.raises(TemplateSandboxError) as err:
            _narrate(root, kitchen)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert str(err.value) == (
        f"template {root / MOVE}: repeating a str of length 2 100,000,000 times would make "
        "200,000,000 characters; the limit is 100,000 (line 2)"
    )
    assert peak < 50_000_000  # the 200 MB string was never made


def test_range_is_limited(root: Path, kitchen: Kitchen) -> None:
    _with_move(root, "{% for i in range(10**9) %}.{% endfor %}")
    with pytest.raises(
        TemplateSandboxError,
        match=r"move\.j2: range\(1000000000\) has 1,000,000,000 items; a template may make at most 10,000",
    ):
        _narrate(root, kitchen)


def test_a_recursive_macro_is_a_clear_error(root: Path, kitchen: Kitchen) -> None:
    _with_move(root, "{% macro again(n) %}{{ again(n + 1) }}{% endmacro %}\n{{ again(0) }}")
    with pytest.raises(
        TemplateSandboxError, match=r"macros nest deeper than 50 \(macro 'again' calls itself"
    ):
        _narrate(root, kitchen)


def test_a_render_that_runs_too_long_is_stopped(root: Path, kitchen: Kitchen) -> None:
    _with_move(
        root,
        "{% for a in range(10000) %}{% for b in range(10000) %}{% for c in range(10000) %}"
        "{% endfor %}{% endfor %}{% endfor %}",
    )
    with pytest.raises(TemplateSandboxError, match=r"move\.j2: rendering took longer than 1 s"):
        _narrate(root, kitchen)


def test_output_size_is_limited(root: Path, kitchen: Kitchen) -> None:
    _with_move(root, '{% for i in range(10000) %}{{ "moved " * 5 }}{% endfor %}')
    with pytest.raises(TemplateSandboxError, match=r"move\.j2: the text is longer than 100,000 characters"):
        _narrate(root, kitchen)


@pytest.mark.parametrize(
    ("source", "message"),
    [
        ('{{ "a" | center(1000000000) }}', "filter 'center' would make 1,000,000,000"),
        ('{{ "a".ljust(1000000000) }}', "str.ljust would make 1,000,000,000"),
        ('{{ "{:>1000000000}".format(1) }}', "the format spec '>1000000000' asks for a width over the limit"),
        ('{{ "%1000000000d" % 1 }}', "the format '%1000000000' asks for a width over the limit"),
        ('{{ "%*d" % (1000000000, 1) }}', "the format '%*' asks for a width over the limit"),
        ('{{ ("a" * 1000) | replace("a", "b" * 1000) }}', "filter 'replace' would make 1,000,000"),
        ('{{ (["x" * 10000] * 100) | join }}', "filter 'join' would make 1,000,000"),
        ("{{ [0] | batch(1000000000, 0) | list }}", "filter 'batch' would make 1,000,000,000"),
        (
            '{% set ns = namespace(s="ab") %}{% for i in range(40) %}{% set ns.s = ns.s ~ ns.s %}{% endfor %}',
            "'~' would make 131,072 characters",
        ),
        (
            "{% set ns = namespace(x=3) %}{% for i in range(40) %}{% set ns.x = ns.x * ns.x %}{% endfor %}",
            "a product of more than 10,000 bits",
        ),
        ("{{ 7 ** 100000 }}", "7 ** 100000 has more than 10,000 bits"),
        ("{% set l = [1] %}{{ l.append(2) }}", "access to attribute 'append' of 'list' object is unsafe"),
    ],
)
def test_every_way_to_grow_a_string_is_bounded(source: str, message: str) -> None:
    env = TemplateSandbox(None)
    tpl = env.compile_source(source, origin=lambda n: ("probe.j2", n))
    with pytest.raises(TemplateError) as err:
        env.render_template(tpl, {})
    assert message in str(err.value)
    assert str(err.value).startswith("template probe.j2: ") and str(err.value).endswith("(line 1)")


def test_limits_are_settable() -> None:
    env = TemplateSandbox(None, limits=SandboxLimits(max_size=10, render_time_s=0.05))
    tpl = env.compile_source("{{ 'x' * 11 }}", origin=lambda n: ("t", n))
    with pytest.raises(TemplateSandboxError, match="the limit is 10 "):
        env.render_template(tpl, {})
    slow = env.compile_source(
        "{% for a in range(10000) %}{% for b in range(10000) %}{% endfor %}{% endfor %}",
        origin=lambda n: ("t", n),
    )
    with pytest.raises(TemplateSandboxError, match=r"longer than 0\.05 s"):
        env.render_template(slow, {})


# ------------------------------------------------------------------ template errors name file and line


def test_division_by_zero_names_file_and_line(root: Path, kitchen: Kitchen) -> None:
    path = _with_move(root, "I moved.\n{{ duration_s / 0 }}\n")
    with pytest.raises(TemplateError) as err:
        _narrate(root, kitchen)
    assert str(err.value) == f"template {path}: division by zero (line 2)"


def test_an_error_in_an_included_file_names_that_file_and_its_line(root: Path, kitchen: Kitchen) -> None:
    shared = root / "en" / "platform" / "_specificity.j2"
    lines = shared.read_text(encoding="utf-8").splitlines()
    lines.insert(4, "{{ 1 // (count - count) }}")  # becomes line 5 of the included file
    shared.write_text("\n".join(lines) + "\n", encoding="utf-8")
    records, states = example1()
    with pytest.raises(TemplateError) as err:
        narrate_records(
            records, load_kitchen("armar3"), Levels(3, 1, 1), templates_dir=root, object_states=states
        )
    assert str(err.value) == f"template {shared}: division by zero (line 5)"


def test_an_unknown_filter_lists_the_known_ones(root: Path, kitchen: Kitchen) -> None:
    path = _with_move(root, "I moved\n\n{{ to_place | shout }}.")
    with pytest.raises(TemplateError) as err:
        _narrate(root, kitchen)
    message = str(err.value)
    assert message.startswith(f"template {path}: no filter named 'shout'; known filters: abs, attr, batch, ")
    assert message.endswith("(line 3)")


def test_an_unfilled_value_names_file_and_line(root: Path, kitchen: Kitchen) -> None:
    path = _with_move(root, "I moved\n{{ params.warp_speed }}.")
    with pytest.raises(TemplateError) as err:
        _narrate(root, kitchen)
    assert str(err.value).startswith(f"template {path}: ")
    assert "has no attribute 'warp_speed'" in str(err.value) and str(err.value).endswith("(line 2)")


def test_a_syntax_error_names_file_and_line(root: Path, kitchen: Kitchen) -> None:
    path = _with_move(root, "I moved\nto\n{% if to_place %}there.")
    with pytest.raises(TemplateError) as err:
        _narrate(root, kitchen)
    assert str(err.value).startswith(f"template {path}: syntax error: Unexpected end of template")
    assert str(err.value).endswith("(line 3)")


def test_helpers_work_inside_loops(root: Path, kitchen: Kitchen) -> None:
    _with_move(root, '{% for h in ["left", "right"] %}{{ word(h) }}{{ ", " if not loop.last }}{% endfor %}.')
    assert _narrate(root, kitchen)[0] == "left, right."


def test_the_bundled_narration_is_unchanged(kitchen: Kitchen) -> None:
    assert [s.text for s in narrate_records(example2(), kitchen, Levels(2, 2, 1))] == EXAMPLE2_TEXT


# ------------------------------------------------------------------ spatial templates: the same sandbox


def _spatial(tmp_path: Path, old: str, new: str) -> Path:
    """A copy of the bundled spatial.toml with ``old`` replaced, in a folder of its own (they are cached)."""
    good = (data_dir("templates") / "en" / "spatial.toml").read_text(encoding="utf-8")
    assert old in good
    folder = tmp_path / f"case{len(list(tmp_path.iterdir()))}" / "en"
    folder.mkdir(parents=True)
    path = folder / "spatial.toml"
    path.write_text(good.replace(old, new), encoding="utf-8")
    return path


def _bowl(path: Path, kitchen: Kitchen) -> str:
    states = {
        n: ObjectState(0.0, n, o.position, o.facility, o.characteristic, "", o.kind)
        for n, o in kitchen.objects.items()
    }
    tpl = spatial.load_spatial_templates(path)
    return spatial.describe_location(kitchen, states, "bowl", templates=tpl).text


def test_spatial_templates_are_sandboxed_and_name_table_key_and_line(
    tmp_path: Path, kitchen: Kitchen
) -> None:
    path = _spatial(tmp_path, 'on = "on {{ ref }}"', "on = \"on {{ ref }}{% include '/etc/passwd' %}\"")
    line = next(i for i, t in enumerate(path.read_text().splitlines(), 1) if t.startswith("on = "))
    with pytest.raises(TemplateSandboxError) as err:
        _bowl(path, kitchen)
    assert str(err.value).startswith(
        f"template {path} [direction].on: '/etc/passwd' is refused: an absolute path"
    )
    assert str(err.value).endswith(f"(line {line})")
    path = _spatial(tmp_path, 'on = "on {{ ref }}"', 'on = "on {{ ref }}{{ 1 / 0 }}"')
    with pytest.raises(
        TemplateError, match=rf"spatial\.toml \[direction\]\.on: division by zero \(line {line}\)"
    ):
        _bowl(path, kitchen)
    path = _spatial(tmp_path, 'on = "on {{ ref }}"', 'on = "on {{ ref * 100000000 }}"')
    with pytest.raises(TemplateSandboxError, match="would make 1,"):
        _bowl(path, kitchen)
    path = _spatial(tmp_path, 'on = "on {{ ref }}"', 'on = "on {{ ref | nosuch }}"')
    with pytest.raises(
        TemplateError, match=rf"\[direction\]\.on: no filter named 'nosuch'; .* \(line {line}\)"
    ):
        spatial.load_spatial_templates(path)


# ------------------------------------------------------------------ the command line: a message, no traceback


def _fresh(records: list[Record]) -> list[Record]:
    return [
        type(r)(**{f.name: getattr(r, f.name) for f in dataclasses.fields(r) if f.init and f.name != "id"})  # type: ignore[arg-type]
        for r in records
    ]


def test_the_cli_prints_the_message_without_a_traceback(root: Path, tmp_path: Path) -> None:
    memory = tmp_path / "mem.sqlite"
    with Memory.open(memory) as mem:
        ingest_records(
            mem, EpisodeMeta("ex2", "pr2", "armar3", "", "", T0 - 1, "UTC", "test"), _fresh(example2())
        )
    path = _with_move(root, 'I moved.\n{% include "/etc/passwd" %}')
    script = Path(sys.executable).with_name("review-app")
    command = [str(script)] if script.is_file() else [sys.executable, "-m", "review_app.cli"]
    argv = [
        "narrate",
        "--memory",
        str(memory),
        "--episode",
        "ex2",
        "--semantic",
        "2",
        "--templates",
        str(root),
    ]
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    done = subprocess.run([*command, *argv], capture_output=True, text=True, timeout=120, env=env)
    assert done.returncode == 2
    assert "Traceback" not in done.stderr and done.stdout == ""
    assert done.stderr.strip() == (
        f"review-app narrate: error: template {path}: '/etc/passwd' is refused: an absolute path; "
        f"templates may read only files inside {root / 'en'} (line 2)"
    )
    assert issubclass(TemplateSandboxError, ReviewAppError)
