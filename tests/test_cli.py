"""The command line's program: every subcommand listed, only the one being run imported."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from review_app.cli import COMMANDS, main

COMMANDS_DIR = Path(__file__).resolve().parent.parent / "review_app" / "cli" / "commands"


def _python(code: str) -> str:
    return subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout


def test_help_lists_every_command_without_importing_any():
    out = _python(
        "import sys, contextlib, io\n"
        "from review_app.cli import main\n"
        "buf = io.StringIO()\n"
        "with contextlib.redirect_stdout(buf), contextlib.suppress(SystemExit):\n"
        "    main(['--help'])\n"
        "loaded = sorted(m for m in sys.modules if m.startswith('review_app.cli.commands.') or m in "
        "('numpy', 'pinocchio', 'viser', 'review_app.memory', 'review_app.simulate'))\n"
        "print(repr(loaded)); print(buf.getvalue())"
    )
    loaded, help_text = out.split("\n", 1)
    assert loaded == "[]", f"review-app --help imported {loaded}"
    listed = [line.split()[0] for line in help_text.splitlines() if re.match(r"    \S", line)]
    assert listed == list(COMMANDS), "every command, in order"
    flat = "".join(help_text.split())  # argparse wraps lines, also at hyphens
    for summary in (summary for _module, summary in COMMANDS.values()):
        assert "".join(summary.split()) in flat, summary


def test_a_command_imports_its_own_module_only():
    out = _python(
        "import sys, contextlib, io\n"
        "from review_app.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()), contextlib.suppress(SystemExit):\n"
        "    main(['scenarios', '--help'])\n"
        "print(sorted(m for m in sys.modules if m.startswith('review_app.cli.commands.')))"
    )
    assert out.strip() == "['review_app.cli.commands.scenarios']"


def test_every_command_module_is_listed_and_registers_its_name():
    modules = {p.stem for p in COMMANDS_DIR.glob("*.py") if p.stem != "__init__"}
    assert modules == {module for module, _ in COMMANDS.values()}, "a module in commands/ not in COMMANDS"


@pytest.mark.parametrize("name", list(COMMANDS))
def test_each_command_shows_its_own_options(name, capsys):
    with pytest.raises(SystemExit) as done:
        main([name, "--help"])
    assert done.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: review-app {name}")
    assert "options:" in out


def test_an_unknown_command_lists_the_valid_ones(capsys):
    with pytest.raises(SystemExit) as done:
        main(["narate", "--memory", "m.sqlite"])
    assert done.value.code == 2
    err = capsys.readouterr().err
    assert "invalid choice: 'narate'" in err
    for name in COMMANDS:
        assert f"'{name}'" in err
