"""Golden outputs: the CLI prints the same bytes for every bundled scenario.

For each bundled scenario (``review-app scenarios``) the module simulates it once,
ingests the episode into a fresh memory and runs, in process through
:func:`review_app.cli.program.main`: ``simulate``, ``ingest``, ``info``, ``episodes``,
``records --format log``, ``narrate`` at the levels in :data:`NARRATIONS` (English
and German, text and JSON), ``where OBJECT`` and ``ask "WHY-QUESTION"`` (at a fixed
``--at``). Each output is compared with ``tests/golden/<scenario>/<name>.txt``,
whose first line is the command that made it; a mismatch shows a unified diff.

Normalised before comparing: the temporary folder (``<tmp>``), the checkout
(``<repo>``) and the wall-clock timings ``simulate`` and ``ingest`` print. The
episode file itself is pinned by its size and SHA-256 in ``simulate.txt``:
simulation is deterministic byte for byte (same seed, same file), so a change
there means the episode changed, even where no printed output shows it (the digest
also moves with the ``mcap`` library's version or numpy's floating-point results
on another CPU; the text goldens say whether anything a user sees moved).

A change that is meant to alter an output (new narration wording, a new field)
regenerates the goldens deliberately::

    REVIEW_APP_UPDATE_GOLDEN=1 .venv/bin/python -m pytest -q tests/test_golden.py
    git diff tests/golden/    # read every change, then commit it with its cause

Update mode writes what changed, deletes goldens no case produces any more and
passes; without it a missing or stale golden file fails. A new bundled scenario
needs an entry in :data:`SCENARIOS` (its object for ``where``, its why-question).
"""

from __future__ import annotations

import contextlib
import difflib
import hashlib
import io
import os
import re
import shlex
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

from review_app.cli.program import main

GOLDEN_DIR = Path(__file__).resolve().parent / "golden"
REPO = Path(__file__).resolve().parent.parent
UPDATE = os.environ.get("REVIEW_APP_UPDATE_GOLDEN", "") not in ("", "0")

#: A time of asking after every bundled scenario's date, so ``ask`` knows the whole episode.
ASK_AT = "2030-01-01T00:00:00"


@dataclass(frozen=True)
class Case:
    """What to ask of one bundled scenario."""

    where: str  #: an object the scenario moves (or looks at), for ``where``
    why: str  #: a why-question the scenario's plan or causal log answers
    simulate_args: tuple[str, ...] = ()


SCENARIOS: dict[str, Case] = {
    "cafe_latte": Case(where="espressoCup", why="Why did you go to the coffee machine?"),
    "cortex_follow": Case(where="greencup", why="Why did you stop following me?"),
    # a quarter of an hour keeps the module quick; the generator is the same as for a whole day
    "day": Case(where="sponge", why="Why did you go to the sink?", simulate_args=("--hours", "0.25")),
    "failed_grasp": Case(where="redcup", why="Why did you go to the stove?"),
    "green_cup": Case(where="greencup", why="Why did you go to the sink?"),
    "loft_breakfast": Case(where="jam", why="Why did you open the larder?"),
    "pick_and_place": Case(where="vitaliscereal", why="Why did you go to the sideboard?"),
    "table_setting": Case(where="milk", why="Why did you open the fridge?"),
}

#: Narration levels (semantic, abstraction, specificity), language and format.
NARRATIONS: tuple[tuple[int, int, int, str, str], ...] = (
    (1, 2, 2, "en", "txt"),
    (2, 2, 2, "en", "txt"),
    (2, 3, 1, "en", "txt"),
    (3, 1, 1, "en", "txt"),
    (3, 2, 2, "en", "txt"),
    (3, 3, 3, "en", "txt"),
    (3, 1, 3, "en", "txt"),
    (3, 3, 1, "en", "txt"),
    (2, 2, 2, "de", "txt"),
    (3, 2, 2, "de", "txt"),
    (2, 2, 2, "en", "json"),
)

_TIMINGS = (
    (re.compile(r"simulated in [0-9.,]+ s \([0-9.,]+x real time\)"), "simulated in <t> s (<n>x real time)"),
    (re.compile(r"\[segment [0-9.,]+ s, write [0-9.,]+ s\]"), "[segment <t> s, write <t> s]"),
)


def _commands(scenario: str, case: Case) -> dict[str, list[str]]:
    """Golden name -> review-app arguments, in the order they run (``<tmp>`` is the work folder)."""
    episode, memory = f"<tmp>/{scenario}.mcap", "<tmp>/memory.db"
    commands = {
        "simulate": ["simulate", scenario, "--out", episode, *case.simulate_args],
        "ingest": ["ingest", "--quiet", "--memory", memory, episode],
        "info": ["info", episode],
        "episodes": ["episodes", "--memory", memory],
        "records_log": ["records", "--memory", memory, "--format", "log"],
    }
    for e, a, s, lang, fmt in NARRATIONS:
        name = (
            f"narrate_E{e}_A{a}_S{s}"
            + ("" if lang == "en" else f"_{lang}")
            + ("" if fmt == "txt" else f"_{fmt}")
        )
        commands[name] = [
            "narrate", "--memory", memory, "--semantic", str(e), "--abstraction", str(a),
            "--specificity", str(s), "--lang", lang, "--format", fmt,
        ]  # fmt: skip
    commands[f"where_{case.where}"] = ["where", "--memory", memory, case.where]
    commands["ask_why"] = ["ask", "--memory", memory, "--at", ASK_AT, case.why]
    if scenario == "pick_and_place":  # the bookmark list's format, on one scenario
        commands["bookmarks_add"] = [
            "bookmarks", "add", "--memory", memory, "--from", "1", "--to", "0:04.5",
            "--name", "the first drive", "--note", "slow start", "--by", "golden",
        ]  # fmt: skip
        commands["bookmarks"] = ["bookmarks", "--memory", memory]
    return commands


def _golden_names() -> list[tuple[str, str]]:
    return [(scenario, name) for scenario, case in SCENARIOS.items() for name in _commands(scenario, case)]


def _run_cli(argv: list[str], *, keep_stderr: bool = True) -> str:
    """Run ``review-app ARGV`` in process; its stdout (and stderr, marked) as one text.

    Both streams are byte streams behind text wrappers, as a terminal's are: some commands
    write encoded bytes to ``sys.stdout.buffer``.
    """
    raw_out, raw_err = io.BytesIO(), io.BytesIO()
    out = io.TextIOWrapper(raw_out, encoding="utf-8", write_through=True)
    err = io.TextIOWrapper(raw_err, encoding="utf-8", write_through=True)
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main(argv)
        except SystemExit as exc:  # argparse refusing the arguments
            rc = exc.code if isinstance(exc.code, int) else 2
    out.flush()
    err.flush()
    stdout, stderr = raw_out.getvalue().decode("utf-8"), raw_err.getvalue().decode("utf-8")
    if rc != 0:
        pytest.fail(f"review-app {shlex.join(argv)} exited {rc}:\n{stderr}{stdout}")
    if keep_stderr and stderr:
        stdout += "[stderr]\n" + stderr
    return stdout


def _normalise(text: str, tmp: Path | None = None) -> str:
    folders = ((tmp, "<tmp>"),) if tmp is not None else ()
    for folder, mark in (*folders, (REPO, "<repo>")):
        for spelling in {str(folder), str(folder.resolve())}:
            text = text.replace(spelling, mark)
    for pattern, replacement in _TIMINGS:
        text = pattern.sub(replacement, text)
    return text


def _check(relative: str, command: list[str], actual: str) -> None:
    """Compare one output with its golden file (or write it, in update mode)."""
    text = f"$ review-app {shlex.join(command)}\n{actual}"
    path = GOLDEN_DIR / relative
    if UPDATE:
        if not path.is_file() or path.read_bytes() != text.encode("utf-8"):
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(text.encode("utf-8"))
        return
    if not path.is_file():
        pytest.fail(
            f"no golden file {path}; make it with REVIEW_APP_UPDATE_GOLDEN=1 (see {__name__}'s docstring)"
        )
    expected = path.read_bytes().decode("utf-8")  # bytes: no newline translation hides a change
    if expected != text:
        diff = "".join(
            difflib.unified_diff(
                expected.splitlines(keepends=True),
                text.splitlines(keepends=True),
                fromfile=f"golden/{relative}",
                tofile="now",
            )
        )
        pytest.fail(
            f"review-app {shlex.join(command)} no longer prints its golden output "
            f"(if the change is meant, regenerate with REVIEW_APP_UPDATE_GOLDEN=1):\n{diff}",
            pytrace=False,
        )


def _scenario_outputs(scenario: str, tmp: Path) -> dict[str, tuple[list[str], str]]:
    """Simulate one scenario, ingest it into a fresh memory, run every command: name -> (argv, text)."""
    results: dict[str, tuple[list[str], str]] = {}
    for name, command in _commands(scenario, SCENARIOS[scenario]).items():
        argv = [arg.replace("<tmp>", str(tmp)) for arg in command]
        text = _normalise(_run_cli(argv, keep_stderr=name != "simulate"), tmp)  # simulate: progress bar
        if name == "simulate":
            data = (tmp / f"{scenario}.mcap").read_bytes()
            text += f"[episode file] {len(data)} bytes, sha256 {hashlib.sha256(data).hexdigest()}\n"
        results[name] = (command, text)
    return results


@pytest.fixture(scope="module")
def outputs(tmp_path_factory: pytest.TempPathFactory) -> Callable[[str], dict[str, tuple[list[str], str]]]:
    """Each scenario's outputs, made once per module run (the tests run scenario by scenario)."""
    made: dict[str, dict[str, tuple[list[str], str]]] = {}

    def of(scenario: str) -> dict[str, tuple[list[str], str]]:
        if scenario not in made:
            made.clear()  # the previous scenario's tests are done
            made[scenario] = _scenario_outputs(scenario, tmp_path_factory.mktemp(f"golden-{scenario}"))
        return made[scenario]

    return of


@pytest.mark.parametrize(("scenario", "name"), _golden_names(), ids=[f"{s}-{n}" for s, n in _golden_names()])
def test_output_matches_golden(
    outputs: Callable[[str], dict[str, tuple[list[str], str]]], scenario: str, name: str
) -> None:
    command, text = outputs(scenario)[name]
    _check(f"{scenario}/{name}.txt", command, text)


def test_scenario_list_matches_golden_and_every_scenario_has_a_case() -> None:
    text = _normalise(_run_cli(["scenarios"]))
    bundled = sorted(line.split()[0] for line in text.splitlines() if line and not line.startswith("("))
    assert bundled == sorted(SCENARIOS), (
        f"bundled scenarios {bundled} but golden cases for {sorted(SCENARIOS)}: "
        "give each new scenario a Case in tests/test_golden.py SCENARIOS"
    )
    _check("scenarios.txt", ["scenarios"], text)


def test_no_stale_golden_files() -> None:
    wanted = {GOLDEN_DIR / "scenarios.txt"} | {GOLDEN_DIR / s / f"{n}.txt" for s, n in _golden_names()}
    stale = sorted(p for p in GOLDEN_DIR.rglob("*") if p.is_file() and p not in wanted)
    if UPDATE:
        for path in stale:
            path.unlink()
        return
    assert not stale, (
        f"golden files no case produces: {[str(p.relative_to(GOLDEN_DIR)) for p in stale]}; "
        "delete them or regenerate with REVIEW_APP_UPDATE_GOLDEN=1"
    )
