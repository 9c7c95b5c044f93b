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


# --------------------------------------------------------------------------- the app and the voice

#: Questions asked in the app's ask box and aloud (Piper's voice, heard by PocketSphinx), with
#: what PocketSphinx hears ("where is" may be heard contracted). "What did you do?" is left out:
#: it is heard as "what did you did".
SPOKEN = (
    ("Why did you stop following me?", "why did you stop following me"),
    ("Why did you start following me?", "why did you start following me"),
    ("Why was the path unsafe?", "why was the path unsafe"),
    ("Why did you raise an alarm?", "why did you raise an alarm"),
    ("Why did you open the fridge?", "why did you open the fridge"),
    ("Why did you grasp the milk?", "why did you grasp the milk"),
    ("Where is the red cup?", "where is the red cup"),
    ("Where did you put the milk?", "where did you put the milk"),
    ("When did you last grasp the red cup?", "when did you last grasp the red cup"),
    ("How often did grasping fail?", "how often did grasping fail"),
    ("Did anything go wrong?", "did anything go wrong"),
)


@pytest.fixture(scope="module")
def scenarios_memory(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    """The CORTEX follow run, breakfast and the missed grasp, simulated and ingested into one memory."""
    from review_app.cli import main

    tmp = tmp_path_factory.mktemp("scenarios")
    memory = tmp / "m.sqlite"
    for name, start in (("cortex_follow", None), ("table_setting", 1490780000), ("failed_grasp", 1490790000)):
        out = tmp / f"{name}.mcap"
        argv = ["simulate", name, "--out", str(out)] + ([] if start is None else ["--start-time", str(start)])
        assert main(argv) == 0
        assert main(["ingest", str(out), "--memory", str(memory)]) == 0
    return memory, "table_setting-armar3-seed0-1490780000"


def _app_answers(memory: Path, episode_id: str, questions: list[str]) -> list[str]:
    """Each question typed into the ask box of one tab of the app serving ``episode_id``."""
    import time

    from app_clients import HeadlessClient, free_port

    from review_app.viewer import load_review, md, serve

    inputs = load_review(episode_file=None, memory_path=memory, episode_id=episode_id)
    running = serve(inputs, host="127.0.0.1", port=free_port())
    client = None
    try:
        client = HeadlessClient(running.server.get_port())
        deadline = time.monotonic() + 120.0
        while not running.sessions:
            assert time.monotonic() < deadline, "the tab's session was never built"
            time.sleep(0.02)
        (session,) = running.sessions.values()
        texts = []
        for q in questions:
            session.ask(q)
            assert session.last_answer is not None
            assert md(session.last_answer.text) in session.panels.ask.answer.content  # what the tab shows
            texts.append(session.last_answer.text)
        return texts
    finally:
        if client is not None:
            client.close()
        running.stop()


@pytest.mark.slow
def test_the_app_and_a_spoken_question_give_the_same_answer(
    scenarios_memory: tuple[Path, str], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from review_app import voice
    from review_app.cli import main

    memory, episode_id = scenarios_memory
    in_app = _app_answers(memory, episode_id, [q for q, _ in SPOKEN])
    capsys.readouterr()  # the app's banner
    for (question, said), app_text in zip(SPOKEN, in_app, strict=True):
        samples, rate = voice.synthesize(question)
        wav = voice.write_wav(tmp_path / "question.wav", samples, rate)
        assert main(["ask", "--memory", str(memory), "--audio", str(wav), "--format", "json"]) == 0
        out = capsys.readouterr()
        answer = json.loads(out.out)
        assert answer["heard"]["text"].replace("where's", "where is") == said, question
        assert answer["text"] == app_text, question
        assert main(["ask", "--memory", str(memory), question, "--format", "json"]) == 0
        assert json.loads(capsys.readouterr().out)["text"] == app_text, question  # typed on the command line


# --------------------------------------------------------------------------- ranking places by time


def _seconds_at_places(path: Path) -> dict[str, float]:
    """Seconds the robot stood at each place in one episode file: from arriving to leaving again."""
    from review_app.episode import read_episode

    ep = read_episode(path)
    moves = [s for s in ep.plan if s.name == "move" and s.outcome == "success"]
    spent: dict[str, float] = {}
    if moves:  # where it stood before its first move
        spent[moves[0].parameters[1]] = moves[0].t_start - float(ep.t[0])
    for i, move in enumerate(moves):
        leave = moves[i + 1].t_start if i + 1 < len(moves) else float(ep.t[-1])
        place = move.parameters[-1]
        spent[place] = spent.get(place, 0.0) + leave - move.t_stop
    return spent


def test_where_the_robot_spent_most_time_is_ranked_by_time_there(scenarios_memory: tuple[Path, str]) -> None:
    from collections import Counter

    from review_app.ask import ask
    from review_app.memory import Memory

    memory_path, _ = scenarios_memory
    spent: Counter[str] = Counter()
    visits: Counter[str] = Counter()
    for name in ("cortex_follow", "table_setting", "failed_grasp"):
        path = memory_path.parent / f"{name}.mcap"
        spent.update(_seconds_at_places(path))
    with Memory.open(memory_path, create=False) as memory:
        for step in memory.plan_steps():
            if step.name == "move" and step.outcome == "success":
                visits[step.parameter("to") or ""] += 1
        longest = spent.most_common(1)[0][0]
        assert longest not in {p for p, n in visits.items() if n == max(visits.values())}, (
            "the test needs a place where the robot stayed longest that it did not visit most often"
        )
        for question in ("Where did you spend most of your time?", "Where did you spend the most time?"):
            text = ask(memory, question).text
            first_place = min((text.find(p), p) for p in spent if p in text)[1]
            assert first_place == longest, (question, text, spent.most_common(3))
