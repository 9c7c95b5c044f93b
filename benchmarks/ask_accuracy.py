"""Ask accuracy on the question set of tests/ask_truth: per kind, confidently wrong, refused.

A four-day memory in two kitchens (generated days, failed grasps, a follow run) is simulated,
written as MCAP files and ingested; every question's truth is computed from the MCAP files alone
(tests/ask_truth/truth.py), never from the parser or the memory. ``--hours`` sets each day's work;
``--set heldout`` asks the held-out set (tests/ask_truth/heldout.toml, wording nobody tuned the
parser for) instead of the tuned one; ``--set blind`` the blind set (tests/ask_truth/blind.toml,
written apart from the parser, every kind, its figure never fed back into the wording); ``--set fresh``
the fresh set (tests/ask_truth/fresh.toml, written apart from the parser and the other three sets after
the blind set had been used to tune the parser).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from tests.ask_truth.run import SETS, evaluate, report


def run(hours: float = 1.0, show_failures: int = 0, question_set: str = "tuned") -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        summary, rows = evaluate(Path(tmp), hours=hours, question_set=question_set)
        elapsed = time.perf_counter() - t0
    print(f"question set: {question_set}")
    print(report(summary, rows, show_failures=show_failures))
    print(f"({elapsed:.1f} s including simulating {hours:g} h per day)")
    return summary


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--hours", type=float, default=1.0)
    p.add_argument("--show-failures", type=int, default=0)
    p.add_argument("--set", dest="question_set", choices=sorted(SETS), default="tuned")
    a = p.parse_args()
    run(a.hours, a.show_failures, a.question_set)


if __name__ == "__main__":
    main()
