"""Asking through every channel: the command line stays light, the app and the voice give one answer.

The command line answers a template question without loading scikit-learn, numpy or
Pinocchio (the package faces are lazy and the classifiers' cache holds plain numbers);
its speed is measured by ``benchmarks/ask_speed.py``, not here.
"""

from __future__ import annotations

import ast
import importlib
import json
import pickle
import subprocess
import sys
from pathlib import Path

import ask_days
import pytest

from review_app.ask import event_classifier, load_examples

PACKAGE = Path(__file__).resolve().parent.parent / "review_app"

#: Packages the ask command has no use for when it answers a why-question.
HEAVY = ("numpy", "sklearn", "scipy", "pinocchio", "review_app.robot.model", "review_app.narrate")


@pytest.fixture(scope="module")
def days(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("channels") / "memory.sqlite"
    memory, _ = ask_days.build(path)
    memory.close()
    return path


def _lazy_faces() -> list[Path]:
    return [p for p in sorted(PACKAGE.glob("*/__init__.py")) if "lazy_face(" in p.read_text()]


def test_lazy_faces_offer_every_name_they_declare() -> None:
    faces = _lazy_faces()
    assert {p.parent.name for p in faces} >= {"ask", "memory", "episode", "robot", "world", "voice"}
    for init in faces:
        tree = ast.parse(init.read_text())
        typed: dict[str, str] = {}  # name -> module, from the TYPE_CHECKING imports type checkers see
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.If)
                and isinstance(node.test, ast.Name)
                and node.test.id == "TYPE_CHECKING"
            ):
                for imp in node.body:
                    assert isinstance(imp, ast.ImportFrom) and imp.level == 1, ast.unparse(imp)
                    typed.update({a.asname or a.name: f".{imp.module}" for a in imp.names})
        call = next(
            n for n in ast.walk(tree) if isinstance(n, ast.Call) and getattr(n.func, "id", "") == "lazy_face"
        )
        sources = ast.literal_eval(call.args[1])
        lazy = {name: module for module, names in sources.items() for name in names}
        assert typed == lazy, f"{init}: the TYPE_CHECKING imports and the lazy face disagree"
        package = importlib.import_module(f"review_app.{init.parent.name}")
        assert sorted(package.__all__) == sorted(lazy)
        for name in package.__all__:
            value = getattr(package, name)
            module = importlib.import_module(lazy[name], package.__name__)
            assert value is getattr(module, name), f"review_app.{init.parent.name}.{name}"
        assert set(package.__all__) <= set(dir(package))


def test_a_lazy_face_names_what_it_lacks() -> None:
    import review_app.memory as memory

    with pytest.raises(AttributeError, match="module 'review_app.memory' has no attribute 'Memroy'"):
        _ = memory.Memroy  # type: ignore[attr-defined]


def test_ask_command_answers_a_why_question_without_the_heavy_packages(days: Path) -> None:
    code = (
        "import json, sys\n"
        "from review_app.cli import main\n"
        f"rc = main(['ask', '--memory', {str(days)!r}, 'Why did you stop following me?', "
        f"'--at', '{ask_days.AT}', '--format', 'json'])\n"
        f"print(json.dumps({{'rc': rc, 'loaded': [m for m in {HEAVY!r} if m in sys.modules]}}))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    answer_json, _, tail = done.stdout.rpartition("\n{")
    report = json.loads("{" + tail)
    assert report == {"rc": 0, "loaded": []}, done.stderr
    answer = json.loads(answer_json)
    assert answer["text"].startswith("I stopped following because the path was unsafe")


def test_cached_classifier_answers_as_scikit_learn_does() -> None:
    fresh = event_classifier()
    stored = pickle.dumps(fresh)
    assert b"sklearn" not in stored and b"numpy" not in stored  # loading it imports neither
    cached = pickle.loads(stored)
    for q, _ in load_examples("events").eval[::5]:
        reference = cached.predict_proba_reference(q)  # refits scikit-learn's pipeline
        assert cached.probabilities(q) == pytest.approx(reference, abs=1e-12)
        assert cached.predict(q)[0] == fresh.predict(q)[0]
