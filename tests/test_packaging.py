"""A plain (non-editable) install finds the bundled robots, scenes, maps, templates and data."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "-q",
            "-w",
            str(out),
            str(ROOT),
        ],
        check=True,
        capture_output=True,
        timeout=600,
    )
    (path,) = out.glob("review_app-*.whl")
    return path


def test_wheel_packs_every_data_folder(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    for needed in (
        "review_app/_data/robots/urdf/pr2.urdf",
        "review_app/_data/robots/pr2.toml",
        "review_app/_data/robots/pr2_description/LICENSE-example-robot-data",
        "review_app/_data/maps/armar3/static_kitchen.toml",
        "review_app/_data/scenes/armar3.toml",
        "review_app/_data/scenes/demo/pick_and_place.mcap",
        "review_app/_data/templates/en/lang.toml",
        "review_app/_data/data/domain.toml",
        "review_app/_data/maps/armar3/names.toml",
    ):
        assert needed in names, needed
    meshes = [n for n in names if n.startswith("review_app/_data/robots/pr2_description/meshes/")]
    assert len(meshes) >= 20


def test_installed_layout_runs_without_the_checkout(wheel, tmp_path):
    """Unpack the wheel away from the checkout and use it: data comes from review_app/_data."""
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    script = (
        "import review_app.paths as p, sys\n"
        "from review_app.robot.model import load_robot\n"
        "from review_app.world.kitchen import load_kitchen\n"
        "from review_app.simulate.run import simulate\n"
        "assert '_data' in str(p.data_dir('maps')), p.data_dir('maps')\n"
        "assert str(p.data_dir('maps')).startswith(sys.argv[1]), p.data_dir('maps')\n"
        "r = load_robot(); k = load_kitchen('armar3')\n"
        "e = simulate('green_cup', seed=1)\n"
        "print(len(r.joint_names), len(k.facilities), e.n_samples > 0)\n"
    )
    env = {"PYTHONPATH": str(site), "PATH": "/usr/bin:/bin"}
    out = subprocess.run(
        [sys.executable, "-c", script, str(site)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["30", "8", "True"]
