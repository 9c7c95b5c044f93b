"""The memory the question set is asked about: four days in two kitchens, a failed grasp, a follow run.

Mon 2017-04-03 .. Wed 2017-04-05 in the paper's kitchen (armar3), Thu 2017-04-06 in the loft, all
Europe/Berlin. A failed grasp (the red cup misses, the retry succeeds) on Monday and Wednesday
afternoon, the CORTEX follow run (battery low, path unsafe, following aborted) on Tuesday afternoon.
The question is asked on Thursday evening.
"""

from __future__ import annotations

from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from zoneinfo import ZoneInfo

from review_app.episode import write_episode
from review_app.memory import Memory, ingest_episode
from review_app.simulate import simulate

TZ = "Europe/Berlin"


def local(y: int, mo: int, d: int, h: int, mi: int = 0) -> float:
    """Epoch seconds of a wall-clock time in the memory's zone."""
    return datetime(y, mo, d, h, mi, tzinfo=ZoneInfo(TZ)).timestamp()


#: The time of asking: Thursday 2017-04-06, 20:00.
AT = local(2017, 4, 6, 20, 0)


@dataclass(frozen=True)
class EpisodeSpec:
    scenario: str
    start_time: float
    seed: int
    hours: float | None = None
    kitchen: str | None = None


def episode_specs(hours: float) -> tuple[EpisodeSpec, ...]:
    """The episodes of the memory; ``hours`` is the length of each generated day's work."""
    return (
        EpisodeSpec("day", local(2017, 4, 3, 8, 0), 11, hours, "armar3"),
        EpisodeSpec("failed_grasp", local(2017, 4, 3, 16, 40), 1),
        EpisodeSpec("day", local(2017, 4, 4, 9, 0), 12, hours, "armar3"),
        EpisodeSpec("cortex_follow", local(2017, 4, 4, 15, 0), 2),
        EpisodeSpec("day", local(2017, 4, 5, 7, 30), 13, hours, "armar3"),
        EpisodeSpec("failed_grasp", local(2017, 4, 5, 14, 20), 3),
        EpisodeSpec("day", local(2017, 4, 6, 10, 0), 14, hours, "loft"),
    )


def build(directory: Path, *, hours: float = 0.5) -> tuple[Path, list[Path]]:
    """Simulate the episodes into ``directory``/episodes and ingest them; returns (memory, episode files)."""
    episodes_dir = directory / "episodes"
    episodes_dir.mkdir(parents=True, exist_ok=True)
    memory_path = directory / "memory.sqlite"
    files: list[Path] = []
    memory = Memory.open(memory_path)
    try:
        for k, spec in enumerate(episode_specs(hours)):
            episode = simulate(
                spec.scenario,
                seed=spec.seed,
                start_time=spec.start_time,
                hours=spec.hours,
                kitchen=spec.kitchen,
            )
            path = episodes_dir / f"{k:02d}-{episode.meta.episode_id}.mcap"
            write_episode(episode, path)
            files.append(path)
            ingest_episode(memory, episode, replace=True, source_path=path)
    finally:
        memory.close()
    return memory_path, files
