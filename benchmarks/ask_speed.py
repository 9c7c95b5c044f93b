"""Asking the robot: answer latency, recognition accuracy, fact-guard rejections.

Budgets (docs/architecture.md): a why-question answered by template under 20 ms inside
the process, and under 300 ms as a whole ``review-app ask`` command (start, imports,
answer, exit: what a user waits for); one rephrased by the default local model
(SmolLM2-135M GGUF) under 2 s. The memory is the two-day fixture of
:mod:`benchmarks.ask_days`. Recognition accuracy is measured on the held-out
questions of ``data/questions``.

The command is timed as an installed package runs it, with its bytecode cached (a
private ``PYTHONPYCACHEPREFIX``, filled by one untimed run first), and also with
``PYTHONDONTWRITEBYTECODE`` set, where Python compiles every module it imports on
each start (``cli_*_nobytecode_ms``: what an editable checkout that never writes
``__pycache__`` pays).
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from benchmarks import ask_days
from review_app.ask import LlamaRefiner, ask, default_threads, evaluate, llama_available, load_refiner

#: The paper's three questions, then why-questions about plan steps.
WHY_QUESTIONS = (
    "Why did you stop following me?",
    "Why did you start following me?",
    "Why was the path unsafe?",
    "Why did you open the fridge?",
    "Why did you close the fridge?",
    "Why did you grasp the milk?",
    "Why did you raise an alarm?",
    "Why did you move to the fridge?",
)
#: Asked as whole ``review-app ask`` commands: a why-question, a fact, a where-question.
CLI_QUESTIONS = (
    ("why", "Why did you stop following me?"),
    ("fact", "How often did grasping fail today?"),
    ("where", "Where is the milk now?"),
)
FACT_QUESTIONS = (
    "What did you do yesterday morning?",
    "When did you last grasp the green cup?",
    "How often did grasping fail today?",
    "How far did you move yesterday?",
    "Did anything go wrong today?",
)


def _cli_ms(
    memory: Path, question: str, at: float, *, runs: int, env: dict[str, str]
) -> tuple[list[float], list[float]]:
    """Wall and CPU times (ms) of ``runs`` whole ``review-app ask`` processes, after one untimed run.

    The CPU time (user + system of the process) shows what the command costs when other
    work shares the machine's cores and stretches the wall time.
    """
    command = [sys.executable, "-m", "review_app.cli", "ask", "--memory", str(memory), question]
    command += ["--at", str(at)]
    wall, cpu = [], []
    for i in range(runs + 1):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        done = subprocess.run(command, env=env, capture_output=True, text=True, check=False)
        elapsed = (time.perf_counter() - t0) * 1e3
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if done.returncode != 0:
            raise RuntimeError(f"review-app ask {question!r} failed: {done.stderr.strip()}")
        if i:
            wall.append(elapsed)
            cpu.append((after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime) * 1e3)
    return wall, cpu


def cli_figures(memory: Path, at: float, *, runs: int) -> dict[str, float | str]:
    """Median wall time of whole ``review-app ask`` commands, beside the 300 ms budget."""
    out: dict[str, float | str] = {}
    with tempfile.TemporaryDirectory() as pyc:
        cached = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
        cached["PYTHONPYCACHEPREFIX"] = pyc
        plain = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1"}
        plain.pop("PYTHONPYCACHEPREFIX", None)
        bare = [sys.executable, "-c", "pass"]
        start = []
        for _ in range(runs):
            t0 = time.perf_counter()
            subprocess.run(bare, env=cached, check=True)
            start.append((time.perf_counter() - t0) * 1e3)
        out["cli_python_start_ms_median"] = statistics.median(start)
        out["cli_load_average_1min"] = os.getloadavg()[0]
        for kind, question in CLI_QUESTIONS:
            wall, cpu = _cli_ms(memory, question, at, runs=runs, env=cached)
            out[f"cli_{kind}_answer_ms_median"] = statistics.median(wall)
            out[f"cli_{kind}_answer_ms_max"] = max(wall)
            out[f"cli_{kind}_answer_cpu_ms_median"] = statistics.median(cpu)
            wall, cpu = _cli_ms(memory, question, at, runs=runs, env=plain)
            out[f"cli_{kind}_answer_nobytecode_ms_median"] = statistics.median(wall)
            out[f"cli_{kind}_answer_nobytecode_cpu_ms_median"] = statistics.median(cpu)
    out["budget_cli_template_answer_ms"] = 300.0
    out["cli_runs_per_question"] = float(runs)
    return out


class _Counting:
    """Wraps a refiner and adds up its calls, tokens and generation time."""

    def __init__(self, refiner: LlamaRefiner) -> None:
        self.refiner = refiner
        self.calls = 0
        self.tokens = 0
        self.seconds = 0.0
        self.decode_tokens = 0
        self.decode_s = 0.0
        self.prompt_tokens = 0
        self.first_token_s = 0.0

    def __call__(self, system: str, prompt: str) -> str:
        text = self.refiner(system, prompt)
        self.calls += 1
        last = self.refiner.last
        self.tokens += last.completion_tokens
        self.seconds += last.seconds
        self.decode_tokens += max(0, last.completion_tokens - 1)
        self.decode_s += last.seconds - last.first_token_s
        self.prompt_tokens += last.prompt_tokens
        self.first_token_s += last.first_token_s
        return text


def run(*, quick: bool = False) -> dict[str, float | str]:
    events = evaluate("events")
    roles = evaluate("roles")
    out: dict[str, float | str] = {
        "event_recognition_accuracy": events.accuracy,
        "event_recognition_eval_questions": float(events.n_eval),
        "role_recognition_accuracy": roles.accuracy,
        "role_recognition_eval_questions": float(roles.n_eval),
    }
    with tempfile.TemporaryDirectory() as tmp:
        memory, _ = ask_days.build(Path(tmp) / "memory.sqlite")
        at = ask_days.AT
        ask(memory, WHY_QUESTIONS[0], at=at)  # train the classifiers, open the memory
        reps = 1 if quick else 20
        times = []
        for _ in range(reps):
            for q in WHY_QUESTIONS:
                t0 = time.perf_counter()
                ask(memory, q, at=at)
                times.append(time.perf_counter() - t0)
        out["template_answer_ms_median"] = statistics.median(times) * 1e3
        out["template_answer_ms_p95"] = sorted(times)[int(0.95 * (len(times) - 1))] * 1e3
        out["budget_template_answer_ms"] = 20.0
        fact_times = []
        for q in FACT_QUESTIONS:
            t0 = time.perf_counter()
            ask(memory, q, at=at)
            fact_times.append(time.perf_counter() - t0)
        out["fact_answer_ms_median"] = statistics.median(fact_times) * 1e3
        out.update(cli_figures(Path(tmp) / "memory.sqlite", at, runs=3 if quick else 9))

        if not llama_available():
            out["llm"] = "skipped: llama_cpp is not importable"
            return out
        refiner = load_refiner("default")
        out["llm_model"] = refiner.name
        out["llm_threads"] = float(default_threads())
        questions = WHY_QUESTIONS[:2] if quick else WHY_QUESTIONS
        llm_times: list[float] = []
        tokens = decode_tokens = prompt_tokens = generations = 0
        gen_s = decode_s = first_s = 0.0
        accepted = rejected_once = rejected = 0
        for q in questions:
            counted = _Counting(refiner)
            t0 = time.perf_counter()
            a = ask(memory, q, at=at, refiner=counted, refiner_name=refiner.name)
            llm_times.append(time.perf_counter() - t0)
            tokens += counted.tokens
            gen_s += counted.seconds
            decode_tokens += counted.decode_tokens
            decode_s += counted.decode_s
            prompt_tokens += counted.prompt_tokens
            first_s += counted.first_token_s
            generations += counted.calls
            if a.refined_by.startswith("llm:"):
                accepted += 1
                rejected_once += counted.calls > 1
            else:
                rejected += 1
        out["llm_answer_s_median"] = statistics.median(llm_times)
        out["llm_answer_s_max"] = max(llm_times)
        out["budget_llm_answer_s"] = 2.0
        out["llm_tokens_per_s"] = decode_tokens / decode_s if decode_s > 0 else 0.0
        out["llm_prompt_tokens_per_s"] = prompt_tokens / first_s if first_s > 0 else 0.0
        out["llm_tokens_per_s_overall"] = tokens / gen_s if gen_s > 0 else 0.0
        out["llm_generations"] = float(generations)
        out["fact_guard_questions"] = float(len(questions))
        out["fact_guard_accepted_first_try"] = float(accepted - rejected_once)
        out["fact_guard_accepted_after_retry"] = float(rejected_once)
        out["fact_guard_rejected_raw_answer"] = float(rejected)
    return out
