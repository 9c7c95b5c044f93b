"""Semantic level E = 1: the task rules of ``data/task_rules.toml`` and the tasks they name.

A rule is an action pattern (steps, optional or repeated, binding parameters
to variables; actions allowed between them); the executed steps are matched
left to right, the first rule that matches names the task, and a step no rule
covers is told on its own (``task/default.j2``).
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from review_app.errors import DataFileError
from review_app.paths import data_dir
from review_app.world import ObjectMap

from .content import _Item, _levels_slots, _span, _Step, _step_highlight
from .language import _TASK_SLOTS, _Language
from .levels import Levels

__all__ = [
    "TaskRule",
    "load_task_rules",
]


@dataclass(frozen=True)
class TaskStep:
    """One step of a task rule: an action pattern."""

    action: str
    optional: bool = False
    repeat: bool = False
    #: role -> "?var" (binds at the first match) or a literal the parameter must equal.
    bind: Mapping[str, str] = field(default_factory=dict)
    #: role -> "?var" bound at the last match of a repeated step.
    bind_last: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class TaskRule:
    """A rule of ``data/task_rules.toml``: an action pattern that names a task."""

    task: str
    steps: tuple[TaskStep, ...]
    #: Actions that may come between the steps (they belong to the task).
    between: tuple[str, ...] = ("move", "move-hand")
    #: Pairs of variables that must differ.
    distinct: tuple[tuple[str, str], ...] = ()
    #: Variables (without "?") the rule binds; the task's template slots.
    variables: tuple[str, ...] = ()
    #: variable -> the facility names it may take (a trailing number ignored).
    names: Mapping[str, frozenset[str]] = field(default_factory=dict)


def load_task_rules(path: Path | None = None) -> tuple[TaskRule, ...]:
    """Read and validate the task rules file."""
    path = path or data_dir("data") / "task_rules.toml"
    if not path.is_file():
        raise DataFileError(f"task rules file not found: {path}")
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise DataFileError(f"{path}: not valid TOML ({exc})") from None
    rules = []
    for i, table in enumerate(doc.get("rules", [])):
        where = f"{path}: rules[{i}]"
        if "task" not in table or "steps" not in table or not table["steps"]:
            raise DataFileError(f"{where}: a rule needs 'task' and a non-empty 'steps' list")
        steps = []
        variables: list[str] = []
        for j, st in enumerate(table["steps"]):
            if "action" not in st:
                raise DataFileError(f"{where}.steps[{j}]: missing field 'action'")
            unknown = set(st) - {"action", "optional", "repeat", "bind", "bind_last"}
            if unknown:
                raise DataFileError(f"{where}.steps[{j}]: unknown field {sorted(unknown)[0]!r}")
            bind = {str(k): str(v) for k, v in st.get("bind", {}).items()}
            bind_last = {str(k): str(v) for k, v in st.get("bind_last", {}).items()}
            for v in (*bind.values(), *bind_last.values()):
                if v.startswith("?") and v[1:] not in variables:
                    variables.append(v[1:])
            steps.append(
                TaskStep(
                    str(st["action"]),
                    bool(st.get("optional", False)),
                    bool(st.get("repeat", False)),
                    bind,
                    bind_last,
                )
            )
        distinct = tuple((str(a), str(b)) for a, b in table.get("distinct", []))
        names_table = table.get("names", {})
        if not isinstance(names_table, dict) or not all(
            isinstance(v, list) and all(isinstance(n, str) for n in v) for v in names_table.values()
        ):
            raise DataFileError(f"{where}: 'names' must map a variable to a list of facility names")
        for var in names_table:
            if var not in variables:
                raise DataFileError(
                    f"{where}: 'names' names variable {var!r} no step binds; bound: {', '.join(variables)}"
                )
        rules.append(
            TaskRule(
                task=str(table["task"]),
                steps=tuple(steps),
                between=tuple(str(b) for b in table.get("between", ["move", "move-hand"])),
                distinct=distinct,
                variables=tuple(variables),
                names={str(k): frozenset(v) for k, v in names_table.items()},
            )
        )
    return tuple(rules)


_RULES_CACHE: dict[str, tuple[float, tuple[TaskRule, ...]]] = {}


def _rules(path: Path | None = None) -> tuple[TaskRule, ...]:
    path = path or data_dir("data") / "task_rules.toml"
    stamp = path.stat().st_mtime if path.is_file() else -1.0
    hit = _RULES_CACHE.get(str(path))
    if hit is not None and hit[0] == stamp:
        return hit[1]
    rules = load_task_rules(path)
    _RULES_CACHE[str(path)] = (stamp, rules)
    return rules


def _match_rule(rule: TaskRule, steps: Sequence[_Step], start: int) -> tuple[int, dict[str, str]] | None:
    """Match ``rule`` at ``steps[start]``; return (end index, bindings) or None."""

    def bind(
        step: TaskStep, s: _Step, env: dict[str, str], table: Mapping[str, str]
    ) -> dict[str, str] | None:
        out = dict(env)
        for role, pattern in table.items():
            value = s.params.get(role, "")
            if pattern.startswith("?"):
                var = pattern[1:]
                if var in out and out[var] != value:
                    return None
                out[var] = value
            elif value != pattern:
                return None
        return out

    def go(k: int, i: int, env: dict[str, str], first: bool) -> tuple[int, dict[str, str]] | None:
        if k == len(rule.steps):
            for a, b in rule.distinct:
                if env.get(a.lstrip("?")) == env.get(b.lstrip("?")):
                    return None
            for var, allowed in rule.names.items():
                if env.get(var, "").rstrip("0123456789") not in allowed:
                    return None
            return i, env
        st = rule.steps[k]
        j = i
        while True:
            if j < len(steps) and steps[j].name == st.action:
                env1 = bind(st, steps[j], env, st.bind)
                if env1 is not None:
                    if st.repeat:
                        m = j + 1
                        last = steps[j]
                        while m < len(steps) and steps[m].name == st.action:
                            last = steps[m]
                            m += 1
                        env2 = bind(st, last, env1, st.bind_last) if st.bind_last else env1
                        if env2 is not None:
                            res = go(k + 1, m, env2, False)
                            if res is not None:
                                return res
                    else:
                        res = go(k + 1, j + 1, env1, False)
                        if res is not None:
                            return res
            if first or j >= len(steps) or steps[j].name not in rule.between:
                break
            j += 1
        if st.optional:
            return go(k + 1, i, env, first)
        return None

    return go(0, start, {}, True)


def _task_items(
    steps: Sequence[_Step], levels: Levels, objects: ObjectMap, lang: _Language, rules: Sequence[TaskRule]
) -> list[_Item]:
    known = set(objects.names)
    items = []
    #: hand -> the object it holds, from the grasps and put-downs told so far.
    held: dict[str, str] = {}
    i = 0
    while i < len(steps):
        found: tuple[TaskRule, int, dict[str, str]] | None = None
        for rule in rules:
            res = _match_rule(rule, steps, i)
            if res is not None and res[0] > i:
                found = (rule, res[0], res[1])
                break
        if found is None:
            rule_vars: tuple[str, ...] = (
                "action",
                "hand",
                "object",
                "location",
                "target",
                "from_place",
                "to_place",
            )
            s = steps[i]
            env = {
                "action": s.name,
                "hand": s.params.get("hand", ""),
                "object": s.params.get("object", ""),
                "location": s.params.get("location", ""),
                "target": s.params.get("target", ""),
                "from_place": s.params.get("from", ""),
                "to_place": s.params.get("to", ""),
            }
            task, end = "default", i + 1
        else:
            rule, end, env = found
            task, rule_vars = rule.task, rule.variables
        chunk = steps[i:end]
        t0, t1 = chunk[0].t_start, max(s.t_stop for s in chunk)
        outcome = next((s.outcome for s in chunk if s.outcome != "success"), "success")
        carrying: tuple[str, ...] = ()
        if task == "go":  # what a hand held on the way: the grasps told, and the objects map
            on_the_way = objects.at((t0 + t1) / 2)
            carrying = tuple(
                dict.fromkeys([*held.values(), *(n for n, o in on_the_way.items() if o.held_by)])
            )
        for s in chunk:
            if s.name == "grasp" and s.outcome == "success" and s.params.get("object"):
                held[s.params.get("hand", "")] = s.params["object"]
            elif s.name == "put-down" and s.outcome == "success":
                held.pop(s.params.get("hand", ""), None)
        values = {
            **_levels_slots(levels),
            "carrying": carrying,
            "count": 1,
            "duration_s": t1 - t0,
            "task": task,
            "outcome": outcome,
            "steps": len(chunk),
            **{v: env.get(v, "") for v in rule_vars},
        }
        base = hand = tcp = None
        objs: tuple[str, ...] = ()
        for s in chunk:
            b, h, t, o = _step_highlight(s, known)
            base, tcp = _span(base, b), _span(tcp, t)
            hand = hand or h
            objs = tuple(dict.fromkeys(objs + o))
        objs = tuple(dict.fromkeys(objs + tuple(v for v in env.values() if v in known)))
        ids = [x for s in chunk for x in s.ids]
        it = _Item("task", f"task/{task}.j2", values, t0, t1, ids, base, hand, tcp, objs)
        it.slots = _TASK_SLOTS | set(rule_vars) | {"carrying"}
        items.append(it)
        i = end
    return items
