"""Which spatial relations people use (ALFRED step descriptions) vs which ours use.

Counts relation words in the human annotations of the ALFRED samples in
``tests/data/alfred/`` (goal sentences and one sentence per plan step)
and the directions of the RDT chains our describer produces for every object
in random layouts of the bundled kitchens. Figures are shares of all relation
mentions, in percent, plus how many relations a description carries. Turning
instructions ("turn left") are navigation, not spatial relations between
things, and are counted apart. Set ``REVIEW_APP_REALDATA`` to another folder
of recordings (with an ``alfred/`` inside) to count those instead.
"""

from __future__ import annotations

import json
import random
import re
from collections import Counter
from pathlib import Path

from benchmarks.spatial_speed import KINDS
from review_app.episode import ObjectState
from review_app.paths import realdata_dir
from review_app.spatial import DIRECTIONS, describe_location
from review_app.world import Kitchen, available_kitchens, load_kitchen

#: Relation patterns, tried in this order on lower-case text; each match is blanked out.
PATTERNS: tuple[tuple[str, str], ...] = (
    (
        "navigation",
        r"\bturn(?:s|ing)? (?:to the )?(?:left|right|around)\b|\bgo (?:left|right)\b|\bhead (?:left|right)\b",
    ),
    ("front", r"\bin front of\b|\bfacing\b"),
    ("left", r"\b(?:to the |on the )?left (?:of|side of)\b"),
    ("right", r"\b(?:to the |on the )?right (?:of|side of)\b|\bimmediately to the right\b|\bon the right\b"),
    ("behind", r"\bbehind\b|\bin back of\b"),
    ("next_to", r"\bnext to\b|\bbeside\b"),
    ("near", r"\bnear\b|\bclose to\b|\bnearby\b"),
    ("between", r"\bbetween\b"),
    ("against", r"\bagainst\b"),
    ("on", r"\bon top of\b|\bonto\b|\bon\b"),
    ("in", r"\binto\b|\binside\b|\bin\b"),
    ("from", r"\bfrom\b|\boff of\b"),
)
RELATIONS = tuple(name for name, _ in PATTERNS if name != "navigation")


def count_relations(text: str) -> Counter[str]:
    """Relation mentions in one sentence (navigation counted under 'navigation')."""
    rest = text.lower()
    counts: Counter[str] = Counter()
    for name, pattern in PATTERNS:
        found = re.findall(pattern, rest)
        if found:
            counts[name] += len(found)
            rest = re.sub(pattern, " ", rest)
    return counts


def alfred_sentences(folder: Path) -> list[str]:
    out: list[str] = []
    for path in sorted(folder.glob("*.json")):
        doc = json.loads(path.read_text())
        for ann in doc.get("turk_annotations", {}).get("anns", []):
            out.append(ann.get("task_desc", ""))
            out.extend(ann.get("high_descs", []))
    return [s for s in out if s.strip()]


def _layout(kitchen: Kitchen, rng: random.Random, n_objects: int) -> dict[str, ObjectState]:
    tops = [f for f in kitchen.facilities.values()]
    states: dict[str, ObjectState] = {}
    for _ in range(2000):
        if len(states) >= n_objects:
            break
        f = rng.choice(tops)
        x = f.center[0] + rng.uniform(-f.size[0] / 2 + 0.06, f.size[0] / 2 - 0.06)
        y = f.center[1] + rng.uniform(-f.size[1] / 2 + 0.06, f.size[1] / 2 - 0.06)
        if any(abs(x - s.position[0]) < 0.12 and abs(y - s.position[1]) < 0.12 for s in states.values()):
            continue
        kind = rng.choice(KINDS[:6])
        name = f"{kind}{len(states)}"
        z = 0.4 * f.height + 0.05 if f.container else f.height + 0.05
        states[name] = ObjectState(0.0, name, (x, y, z), f.name, "", "", kind)
    return states


def ours(*, layouts: int, seed: int = 0) -> tuple[Counter[str], int]:
    """Direction counts of our descriptions, and how many descriptions."""
    counts: Counter[str] = Counter()
    n = 0
    rng = random.Random(seed)
    for name in available_kitchens():
        kitchen = load_kitchen(name)
        for _ in range(layouts):
            states = _layout(kitchen, rng, rng.randint(4, 12))
            for target in states:
                d = describe_location(kitchen, states, target)
                n += 1
                counts.update(node.direction for node in d.chain)
    return counts, n


def run(*, quick: bool = False) -> dict[str, float | str]:
    figures: dict[str, float | str] = {}
    folder = realdata_dir() / "alfred"
    sentences = alfred_sentences(folder) if folder.is_dir() else []
    human: Counter[str] = Counter()
    with_relation = 0
    for s in sentences:
        c = count_relations(s)
        human.update(c)
        with_relation += any(c[r] for r in RELATIONS if r != "from")
    static = tuple(r for r in RELATIONS if r != "from")
    total_h = sum(human[r] for r in static)
    mine, n_ours = ours(layouts=3 if quick else 40)
    total_o = sum(mine.values())
    if sentences:
        figures["alfred_sentences"] = float(len(sentences))
        figures["alfred_sentences_with_a_static_relation_pct"] = 100.0 * with_relation / len(sentences)
        figures["alfred_static_relations_per_sentence_with_one"] = total_h / max(with_relation, 1)
        figures["alfred_navigation_mentions"] = float(human["navigation"])
        figures["alfred_source_from_mentions"] = float(human["from"])
    else:
        figures["alfred_note"] = f"no ALFRED samples at {folder}; set REVIEW_APP_REALDATA"
    figures["ours_descriptions"] = float(n_ours)
    figures["ours_relations_per_description"] = total_o / max(n_ours, 1)
    # Shares of static relations (where a thing is), in percent.
    for r in (*DIRECTIONS, "against"):
        if sentences:
            figures[f"alfred_share_{r}_pct"] = 100.0 * human[r] / max(total_h, 1)
        figures[f"ours_share_{r}_pct"] = 100.0 * mine[r] / max(total_o, 1)
    return figures
