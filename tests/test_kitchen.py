"""The kitchens: the paper's maps in metres, the second kitchen, bad files."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import pytest

from review_app.errors import DataFileError, UnknownNameError
from review_app.paths import data_dir
from review_app.world.kitchen import available_kitchens, load_kitchen


def test_paper_static_kitchen_map_in_metres() -> None:
    k = load_kitchen("armar3")
    expected = {
        "dishwasher": (2.5, 9.0),
        "fridge": (4.05, 9.26),
        "sideboard": (3.4, 7.0),
        "sink": (2.6, 9.5),
        "stove": (3.11, 9.5),
    }
    for name, xy in expected.items():
        assert k.facility(name).position == pytest.approx(xy)
    assert {"controltable", "placesetting1", "sideboard2"} <= set(k.facilities)


def test_paper_static_marks() -> None:
    k = load_kitchen("armar3")
    assert k.marks["tableCenter"].position == pytest.approx((4.3, 7.165, 1.032))
    assert k.marks["tableCenter"].facility == "sideboard"
    assert k.marks["tableCorner1"].position == pytest.approx((3.8, 6.54, 1.032))
    assert k.marks["refrigeratorHandle"].position == pytest.approx((4.15, 9.36, 1.1))
    assert k.marks["refrigeratorHandle"].facility == "fridge"


def test_dynamic_objects_have_facility_and_characteristic() -> None:
    k = load_kitchen("armar3")
    cereal = k.object("vitaliscereal")
    assert cereal.facility == "sideboard" and cereal.characteristic and cereal.kind == "cereal"
    cup = k.object("greencup")
    assert cup.facility == "sink" and cup.characteristic == "green"
    for o in k.objects.values():
        assert o.facility in k.facilities
        assert all(s > 0 for s in o.size)


@pytest.mark.parametrize("name", ["armar3", "loft", "cafe"])
def test_objects_lie_on_or_in_their_facility(name: str) -> None:
    k = load_kitchen(name)
    for o in k.objects.values():
        f = k.facility(o.facility)
        assert f.contains(o.position[0], o.position[1]), (o.name, f.name)
        assert 0 < o.position[2] <= f.height + o.size[2] + 0.05, o.name


def test_second_kitchen_has_another_layout_and_other_names() -> None:
    a, b = load_kitchen("armar3"), load_kitchen("loft")
    assert not set(a.facilities) & set(b.facilities)
    assert not set(a.objects) & set(b.objects)
    assert b.floor != a.floor
    assert any(f.container for f in b.facilities.values())
    kinds = [o.kind for o in b.objects.values()]
    assert kinds.count("mug") >= 2  # two objects of one kind, for the spatial describer
    assert set(available_kitchens()) >= {"armar3", "loft"}


@pytest.mark.parametrize("name", ["armar3", "loft", "cafe"])
def test_facility_boxes_do_not_overlap_and_fit_the_floor(name: str) -> None:
    k = load_kitchen(name)
    xmin, ymin, xmax, ymax = k.floor
    boxes = list(k.facilities.values())
    for f in boxes:
        for x, y in f.footprint():
            assert xmin - 1e-9 <= x <= xmax + 1e-9 and ymin - 1e-9 <= y <= ymax + 1e-9, f.name
    for i, f in enumerate(boxes):
        for g in boxes[i + 1 :]:
            # axis-aligned boxes in both bundled kitchens: interiors are disjoint
            dx = abs(f.center[0] - g.center[0]) - (f.size[0] + g.size[0]) / 2
            dy = abs(f.center[1] - g.center[1]) - (f.size[1] + g.size[1]) / 2
            assert dx >= -1e-9 or dy >= -1e-9, (f.name, g.name)


def test_footprint_and_contains() -> None:
    k = load_kitchen("armar3")
    f = k.facility("sideboard")
    corners = f.footprint()
    assert len(corners) == 4
    xs, ys = [c[0] for c in corners], [c[1] for c in corners]
    assert (min(xs), max(xs)) == pytest.approx((3.8, 4.9))
    assert (min(ys), max(ys)) == pytest.approx((6.5, 7.7))
    assert f.contains(4.35, 7.1)
    assert not f.contains(3.7, 7.1)
    assert f.contains(3.7, 7.1, margin=0.11)
    assert math.degrees(f.front) == pytest.approx(180)


def test_unknown_names_list_the_known_ones() -> None:
    k = load_kitchen("armar3")
    with pytest.raises(UnknownNameError, match="unknown facility 'oven'; known facilities: controltable"):
        k.facility("oven")
    with pytest.raises(UnknownNameError, match="unknown object 'spoon'"):
        k.object("spoon")
    with pytest.raises(UnknownNameError, match="unknown kitchen 'mars'; known kitchens: armar3, cafe, loft"):
        load_kitchen("mars")


# ------------------------------------------------------------ bad files
@pytest.fixture()
def copied(tmp_path: Path) -> tuple[Path, Path]:
    maps = tmp_path / "maps"
    scenes = tmp_path / "scenes"
    shutil.copytree(data_dir("maps") / "armar3", maps / "armar3")
    scenes.mkdir()
    shutil.copy(data_dir("scenes") / "armar3.toml", scenes / "armar3.toml")
    return maps, scenes


def _load(copied: tuple[Path, Path]):
    return load_kitchen("armar3", maps_dir=copied[0], scenes_dir=copied[1])


def test_copied_kitchen_loads(copied: tuple[Path, Path]) -> None:
    assert set(_load(copied).facilities) == set(load_kitchen("armar3").facilities)


def test_bad_unit(copied: tuple[Path, Path]) -> None:
    p = copied[0] / "armar3" / "static_kitchen.toml"
    p.write_text(p.read_text().replace('unit = "mm"', 'unit = "furlong"'))
    with pytest.raises(
        DataFileError, match="static_kitchen.toml: field 'unit' must be one of mm, cm, m, got 'furlong'"
    ):
        _load(copied)


def test_bad_vector(copied: tuple[Path, Path]) -> None:
    p = copied[0] / "armar3" / "static_marks.toml"
    p.write_text(p.read_text().replace("position = [4300, 7165, 1032]", 'position = [4300, "x"]'))
    with pytest.raises(DataFileError, match=r"\[marks.tableCenter\]: expected a list of 3 numbers"):
        _load(copied)


def test_mark_on_unknown_facility(copied: tuple[Path, Path]) -> None:
    p = copied[0] / "armar3" / "static_marks.toml"
    p.write_text(p.read_text().replace('facility = "fridge"', 'facility = "icebox"'))
    with pytest.raises(UnknownNameError, match="unknown facility 'icebox'"):
        _load(copied)


def test_facility_without_shape(copied: tuple[Path, Path]) -> None:
    p = copied[1] / "armar3.toml"
    p.write_text(p.read_text().replace("[facilities.stove]", "[facilities.oven]"))
    with pytest.raises(DataFileError, match="facility 'stove' of .* has no shape"):
        _load(copied)


def test_missing_field_and_not_toml(copied: tuple[Path, Path]) -> None:
    p = copied[0] / "armar3" / "dynamic_objects.toml"
    text = p.read_text()
    p.write_text(
        text.replace('facility = "sink"\nposition = [2450, 10000, 980]', "position = [2450, 10000, 980]")
    )
    with pytest.raises(DataFileError, match=r"\[objects.greencup\]: missing field 'facility'"):
        _load(copied)
    p.write_text("objects = [[")
    with pytest.raises(DataFileError, match="dynamic_objects.toml: not valid TOML"):
        _load(copied)
    p.unlink()
    with pytest.raises(DataFileError, match="data file not found: .*dynamic_objects.toml"):
        _load(copied)


def test_map_folder_by_path(copied: tuple[Path, Path]) -> None:
    k = load_kitchen(str(copied[0] / "armar3"), scenes_dir=copied[1])
    assert k.name == "armar3" and "fridge" in k.facilities
