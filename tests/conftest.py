"""Fixtures the tests share.

The real recordings the tests read live in ``tests/data/`` (sources and licences in
``tests/data/README.md``), so a fresh clone runs every test with nothing beside it.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

DATA_DIR = Path(__file__).resolve().parent / "data"
PR2_BAG = "pr2_pr1012_sensors.bag"
ALFRED_SAMPLES = (
    "alfred/pick_and_place_simple-Kettle-None-Shelf-1.traj_data.json",
    "alfred/pick_and_place_simple-Pot-None-SinkBasin-2.traj_data.json",
)


@pytest.fixture(scope="session", autouse=True)
def _overviews_in_a_temporary_folder(tmp_path_factory):
    """Overviews of the tests' PostgreSQL memories go to pytest's temporary folder, not the user's
    cache (in the environment, so ingest's worker processes see it too)."""
    os.environ["REVIEW_APP_OVERVIEW_DIR"] = str(tmp_path_factory.mktemp("overviews"))


def _data_file(relative: str) -> Path:
    """The test data file ``relative`` under ``tests/data/``; a missing one fails the test, loudly."""
    path = DATA_DIR / relative
    if not path.is_file():
        pytest.fail(
            f"test data file {path} is missing: it ships with the repository "
            "(see tests/data/README.md for its source)"
        )
    return path


@pytest.fixture(scope="session")
def pr2_bag() -> Path:
    """The real PR2 ROS 1 bag (13.45 s, 45 joints, grippers open all the time)."""
    return _data_file(PR2_BAG)


@pytest.fixture(scope="session")
def alfred_samples() -> tuple[Path, Path]:
    """The two real ALFRED trajectories: the kettle to the shelf, then the pot to the sink."""
    kettle, pot = (_data_file(name) for name in ALFRED_SAMPLES)
    return kettle, pot


@pytest.fixture(scope="session", params=ALFRED_SAMPLES, ids=lambda name: name.split("-")[1])
def alfred_sample(request: pytest.FixtureRequest) -> Path:
    """Each real ALFRED trajectory in turn (ids ``Kettle``, ``Pot``)."""
    return _data_file(request.param)


@pytest.fixture(scope="session")
def pg_server():  # tests.pg.PgServer
    """A real PostgreSQL server for the session (Debian's binaries; fails loudly if it cannot start)."""
    import shutil

    from tests.pg import start_server

    server = start_server()
    yield server
    from review_app.memory.postgres import _close_pools

    _close_pools()
    server.stop()
    shutil.rmtree(server.data_dir.parent, ignore_errors=True)


@pytest.fixture(params=["sqlite", "postgresql"])
def memory_url(request: pytest.FixtureRequest, tmp_path: Path) -> str:
    """A new memory's location in each backend: an SQLite file, then an empty PostgreSQL database."""
    if request.param == "sqlite":
        return str(tmp_path / "m.sqlite")
    return request.getfixturevalue("pg_server").new_database()
