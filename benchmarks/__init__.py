"""Benchmarks run by ``review-app bench``.

Each module listed in :data:`BENCH_MODULES` has ``run(*, quick: bool) -> dict``
returning named figures (numbers with the unit in the key, e.g. ``fk_us_per_frame``,
plus ``budget_*`` keys and strings for notes). ``quick`` shrinks the workload so
the suite can smoke-test every benchmark; the printed figures come from full runs.
"""

__all__ = ["BENCH_MODULES"]

#: Benchmark modules, in the order they run.
BENCH_MODULES: tuple[str, ...] = (
    "robot_fk",
    "simulate_speed",
    "mcap_read",
    "stream_open",
    "app_step",
    "app_browser",
    "app_seek_load",
    "segmentation",
    "memory_query",
    "fleet_memory",
    "spatial_speed",
    "spatial_usage",
    "narrate_speed",
    "import_speed",
    "voice_speed",
    "ask_speed",
    "fact_guard",
    "clip_speed",
)
