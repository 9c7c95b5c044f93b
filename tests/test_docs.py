"""The README and docs/architecture.md stay true to the tree: every package named, in layer order."""

from __future__ import annotations

import re
from pathlib import Path

from test_architecture import LAYERS

from benchmarks import BENCH_MODULES

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()
ARCHITECTURE = (ROOT / "docs" / "architecture.md").read_text()
PACKAGES = sorted(p.parent.name for p in (ROOT / "review_app").glob("*/__init__.py"))
FOUNDATION = sorted(p.stem for p in (ROOT / "review_app").glob("*.py") if p.stem != "__init__")


def _table(text: str, heading: str) -> list[list[str]]:
    """The rows (cells stripped) of the first table under ``heading``, without its header."""
    lines = text.split(heading, 1)[1].splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("| "))
    rows = []
    for line in lines[start + 2 :]:
        if not line.startswith("| "):
            break
        rows.append([cell.strip() for cell in line.strip().strip("|").split("|")])
    return rows


def test_every_package_is_a_layer():
    assert sorted(LAYERS) == PACKAGES, "a package missing from test_architecture.LAYERS, or one gone"


def test_the_readme_names_every_package_in_layer_order_and_the_foundation():
    rows = _table(README, "## Where things are")
    assert [row[0].strip("`/") for row in rows[1:]] == list(LAYERS)
    assert sorted(re.findall(r"`(\w+)`", rows[0][0])) == FOUNDATION


def test_the_architecture_names_every_package_in_layer_order_and_the_foundation():
    rows = _table(ARCHITECTURE, "## Layers and the rules that keep them")
    assert rows[0][0] == "foundation"
    assert sorted(re.findall(r"`(\w+)`", rows[0][1])) == FOUNDATION
    assert [row[1].strip("`") for row in rows[1:]] == list(LAYERS)
    assert [row[0] for row in rows[1:]] == [str(k) for k in range(1, len(LAYERS) + 1)]


def test_the_budget_table_names_real_benchmarks():
    names = {
        n for row in _table(ARCHITECTURE, "## Performance budget") for n in re.findall(r"`(\w+)`", row[2])
    }
    assert len(names) >= 10, "the budget table names the benchmark of each row"
    assert names <= set(BENCH_MODULES), names - set(BENCH_MODULES)


def test_the_readme_stands_on_its_own():
    assert "(docs/architecture.md)" in README
    assert "DESIGN.md" not in README and "shared folder" not in README
    for link in re.findall(r"\]\(([^)#]+)\)", README):
        if not link.startswith("http"):
            assert (ROOT / link).exists(), f"README links {link}, which is not in the repository"


def test_the_readmes_sentences_are_what_the_demo_says(tmp_path):
    """Every sentence the README quotes in its table of levels is said by narrating the bundled demo."""
    from review_app.cli import main
    from review_app.paths import demo_episode_path

    rows = _table(README, "The three levels, on the demo")
    quoted = [re.search(r'"(.+)"', row[2]).group(1) for row in rows]  # type: ignore[union-attr]
    memory = tmp_path / "demo.sqlite"
    assert main(["ingest", str(demo_episode_path()), "--memory", str(memory)]) == 0
    said = []
    for e in (1, 2, 3):
        for a in (1, 2, 3):
            for s in (1, 2, 3):
                out = tmp_path / f"n{e}{a}{s}.txt"
                argv = ["narrate", "--memory", str(memory), "--semantic", str(e)]
                argv += ["--abstraction", str(a), "--specificity", str(s), "--out", str(out)]
                assert main(argv) == 0
                said.append(out.read_text())
    text = "\n".join(said)
    missing = [q for q in quoted if q not in text]
    assert len(quoted) == 9 and not missing, f"the README quotes sentences the demo no longer says: {missing}"
