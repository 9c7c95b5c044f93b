"""The action domain: what each action of a plan means, read from one data file.

``data/domain.toml`` is the one place that says, per action, the meaning (role) of each
plan parameter in plan order, its preconditions, effects and demands (STRIPS-style, for the
explainer's causal links) and the verbs people use for it. The simulator (which fields a
scenario step takes), the segmenter and the log-line reader (the look-up table of the
narration paper's section III.B), the narrator and the explainer all read it through
:func:`load_domain`; the file's header documents its format.

A plan step whose action the domain lacks keeps its parameters by position:
:meth:`Domain.roles` names them ``parameter1``, ``parameter2``, ...
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from review_app.errors import DataFileError, UnknownNameError
from review_app.paths import data_dir

__all__ = [
    "ROLE_KINDS",
    "ActionSchema",
    "Condition",
    "Domain",
    "Role",
    "default_domain_path",
    "load_domain",
]

#: What a parameter may name: the robot, one of its hands, a facility of the map, an object.
ROLE_KINDS = ("agent", "hand", "facility", "object")

_CONDITION = re.compile(r"^(not\s+)?([A-Za-z_][\w\-]*)\(([^()]*)\)$")
_ACTION_KEYS = ("parameters", "preconditions", "effects", "demands", "verbs")


@dataclass(frozen=True)
class Role:
    """A meaning a plan parameter can have (``location``: the facility where it happens)."""

    name: str
    #: One of :data:`ROLE_KINDS`.
    kind: str
    #: A line for readers.
    means: str


@dataclass(frozen=True)
class Condition:
    """``predicate(arg, ...)`` (negated: ``not predicate(...)``); ``?role`` arguments are variables."""

    negated: bool
    predicate: str
    arguments: tuple[str, ...]

    def __str__(self) -> str:
        return f"{'not ' if self.negated else ''}{self.predicate}({', '.join(self.arguments)})"

    @property
    def variables(self) -> tuple[str, ...]:
        """The roles the condition names (``?hand`` -> ``hand``)."""
        return tuple(a[1:] for a in self.arguments if a.startswith("?"))

    def ground(self, bindings: Mapping[str, str]) -> str | None:
        """``"pred(a, b)"`` with every ``?role`` replaced by its value (without ``not``); None if one is unbound."""
        args = []
        for a in self.arguments:
            if a.startswith("?"):
                if a[1:] not in bindings:
                    return None
                a = bindings[a[1:]]
            args.append(a)
        return f"{self.predicate}({', '.join(args)})"


@dataclass(frozen=True)
class ActionSchema:
    """One action of the domain: parameter meanings in plan order, preconditions, effects, demands, verbs."""

    name: str
    parameters: tuple[str, ...]
    preconditions: tuple[Condition, ...]
    effects: tuple[Condition, ...]
    demands: tuple[Condition, ...]
    #: Words people use for the action, beside its name ("picked" for grasp).
    verbs: tuple[str, ...]


@dataclass(frozen=True)
class Domain:
    """The actions a plan may use and the roles of their parameters, as one data file says."""

    roles_by_name: Mapping[str, Role]
    actions: Mapping[str, ActionSchema]
    path: Path

    @property
    def names(self) -> tuple[str, ...]:
        """The action names, in the file's order."""
        return tuple(self.actions)

    def schema(self, name: str) -> ActionSchema:
        """The action ``name``.

        Raises:
            UnknownNameError: the domain has no such action (the message lists those it has).
        """
        if name not in self.actions:
            raise UnknownNameError("action", name, tuple(self.actions))
        return self.actions[name]

    def roles(self, name: str, n_parameters: int) -> tuple[str, ...]:
        """Meanings of the ``n_parameters`` parameters of action ``name``.

        Unknown actions, and parameters beyond the action's list, get ``parameter1``,
        ``parameter2``, ... (by position).
        """
        schema = self.actions.get(name)
        known = schema.parameters if schema is not None else ()
        return tuple(known[k] if k < len(known) else f"parameter{k + 1}" for k in range(n_parameters))

    def roles_of_kind(self, kind: str) -> tuple[str, ...]:
        """The roles that name a ``kind`` (one of :data:`ROLE_KINDS`): facility -> location, from, to."""
        if kind not in ROLE_KINDS:
            raise UnknownNameError("role kind", kind, ROLE_KINDS)
        return tuple(r.name for r in self.roles_by_name.values() if r.kind == kind)

    @property
    def verbs(self) -> dict[str, list[str]]:
        """Action name -> the words for it, its own name first."""
        return {a.name: [a.name, *a.verbs] for a in self.actions.values()}


def default_domain_path() -> Path:
    """The bundled ``data/domain.toml``."""
    return data_dir("data") / "domain.toml"


_CACHE: dict[tuple[str, int, int], Domain] = {}


def load_domain(path: str | Path | None = None) -> Domain:
    """Read the action domain (default: the bundled ``data/domain.toml``); cached while the file is unchanged.

    Raises:
        DataFileError: the file is missing, not TOML, or a table or field is malformed; the
            message names the file, the table and the field, and what is valid.
    """
    file = Path(path) if path is not None else default_domain_path()
    try:
        stat = file.stat()
    except OSError:
        raise DataFileError(f"action domain file not found: {file}") from None
    key = (str(file.resolve()), stat.st_mtime_ns, stat.st_size)
    if key not in _CACHE:
        if len(_CACHE) > 8:
            _CACHE.clear()
        _CACHE[key] = _parse(_read(file), file)
    return _CACHE[key]


def _read(file: Path) -> dict[str, Any]:
    if not file.is_file():
        raise DataFileError(f"action domain file not found: {file}")
    try:
        return tomllib.loads(file.read_text(encoding="utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise DataFileError(f"{file}: not valid TOML ({exc})") from None


def _parse(doc: dict[str, Any], file: Path) -> Domain:
    roles = _roles(doc.get("roles"), file)
    raw_actions = doc.get("actions")
    if not isinstance(raw_actions, dict) or not raw_actions:
        raise DataFileError(f"{file}: needs an [actions.NAME] table per action")
    actions = {name: _action(name, table, roles, file) for name, table in raw_actions.items()}
    return Domain(roles, actions, file)


def _roles(raw: Any, file: Path) -> dict[str, Role]:
    if not isinstance(raw, dict) or not raw:
        raise DataFileError(
            f"{file}: needs a [roles] table: each parameter meaning with its kind ({', '.join(ROLE_KINDS)})"
        )
    out = {}
    for name, table in raw.items():
        where = f"{file}: [roles] {name}"
        if not isinstance(table, dict):
            raise DataFileError(f"{where}: must be a table {{ kind = ..., means = ... }}")
        kind = table.get("kind")
        if kind not in ROLE_KINDS:
            raise DataFileError(f"{where}: field 'kind' must be one of {', '.join(ROLE_KINDS)}, got {kind!r}")
        means = table.get("means", "")
        if not isinstance(means, str):
            raise DataFileError(f"{where}: field 'means' must be a string, got {means!r}")
        unknown = sorted(set(table) - {"kind", "means"})
        if unknown:
            raise DataFileError(f"{where}: unknown field(s) {', '.join(unknown)}; valid: kind, means")
        out[name] = Role(name, kind, means)
    return out


def _strings(table: dict[str, Any], key: str, where: str) -> tuple[str, ...]:
    value = table.get(key, [])
    if not isinstance(value, list) or not all(isinstance(v, str) and v.strip() for v in value):
        raise DataFileError(f"{where}: field {key!r} must be a list of non-empty strings, got {value!r}")
    return tuple(v.strip() for v in value)


def _action(name: str, table: Any, roles: Mapping[str, Role], file: Path) -> ActionSchema:
    where = f"{file}: [actions.{name}]"
    if not isinstance(table, dict):
        raise DataFileError(f"{where}: must be a table")
    unknown = sorted(set(table) - set(_ACTION_KEYS))
    if unknown:
        raise DataFileError(
            f"{where}: unknown field(s) {', '.join(unknown)}; valid: {', '.join(_ACTION_KEYS)}"
        )
    if "parameters" not in table:
        raise DataFileError(f"{where}: needs 'parameters', the meaning of each plan parameter in order")
    params = _strings(table, "parameters", where)
    if not params:
        raise DataFileError(f"{where}: field 'parameters' must name at least one role")
    for p in params:
        if p not in roles:
            raise DataFileError(
                f"{where}: parameter {p!r} is not a role of [roles]; roles: {', '.join(roles)}"
            )
    if len(set(params)) != len(params):
        raise DataFileError(f"{where}: field 'parameters' names a role twice: {', '.join(params)}")
    conditions: dict[str, tuple[Condition, ...]] = {}
    for key in ("preconditions", "effects", "demands"):
        parsed = []
        for text in _strings(table, key, where):
            condition = _condition(text, f"{where} {key}", negation=key == "effects")
            for var in condition.variables:
                if var not in params:
                    raise DataFileError(
                        f"{where} {key}: {text!r} uses ?{var}; the parameters are {', '.join(params)}"
                    )
            parsed.append(condition)
        conditions[key] = tuple(parsed)
    return ActionSchema(
        name,
        params,
        conditions["preconditions"],
        conditions["effects"],
        conditions["demands"],
        _strings(table, "verbs", where),
    )


def _condition(text: str, where: str, *, negation: bool) -> Condition:
    m = _CONDITION.match(text)
    if not m:
        raise DataFileError(
            f"{where}: bad condition {text!r}; write predicate(?role, ...) as in at(?location)"
        )
    if m.group(1) and not negation:
        raise DataFileError(f"{where}: {text!r}: only effects may say 'not'")
    args = tuple(a.strip() for a in m.group(3).split(",") if a.strip())
    return Condition(bool(m.group(1)), m.group(2), args)
