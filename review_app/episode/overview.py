"""An episode's overview: what the viewer shows of the whole episode, computed once (at ingest) and stored.

The base path and the joints downsampled to at most a few thousand points
(for the drawn paths and the speed plots), the timeline's items (plan steps,
object states, causal events, base targets) and the whole turns of the base
yaw (so an :class:`~review_app.episode.mcap.stream.EpisodeStream` gives the
full reader's yaw in any window). Stored as one ``.npz`` next to the memory
(:func:`overview_path`); opening a long episode then reads this file and the
chunks around the playhead only.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from urllib.parse import quote, urlsplit

import numpy as np

from review_app.episode.mcap.format import _YAW_TURN
from review_app.episode.mcap.units import _wrap_steps, _yaw_steps, seconds_to_ns
from review_app.episode.model import BaseTarget, CausalEvent, Episode, ObjectState, PlanStep, readonly
from review_app.errors import EpisodeFileError

__all__ = [
    "OVERVIEW_VERSION",
    "EpisodeOverview",
    "ObjectColumns",
    "episode_overview",
    "overview_path",
    "path_indices",
    "read_overview",
    "write_overview",
]

OVERVIEW_VERSION = 2
#: The most points kept of the base path and the joints.
PATH_POINTS = 4000


def path_indices(n_samples: int, points: int = PATH_POINTS) -> np.ndarray:
    """Sample indices kept for the drawn paths: every ``n // points``-th, and the last."""
    stride = max(1, n_samples // points)
    index = np.arange(0, n_samples, stride)
    if index[-1] != n_samples - 1:
        index = np.append(index, n_samples - 1)
    return index


_TEXT_COLUMNS = ("name", "facility", "characteristic", "held_by", "kind")
_OBJECT_COLUMNS = ("object_t", "object_position", *(f"object_{c}" for c in _TEXT_COLUMNS))


@dataclass(frozen=True)
class ObjectColumns:
    """An episode's object states as columns (a day holds hundreds of thousands: one Python
    object each would take seconds to build); arrays read-only, in the episode's order."""

    #: (N,) times, epoch s; (N, 3) positions in the map frame, metres.
    t: np.ndarray
    position: np.ndarray
    #: (N,) strings each: the :class:`~review_app.episode.model.ObjectState` fields of that name.
    name: np.ndarray
    facility: np.ndarray
    characteristic: np.ndarray
    held_by: np.ndarray
    kind: np.ndarray

    @classmethod
    def of(cls, objects: tuple[ObjectState, ...]) -> ObjectColumns:
        """The columns of ``objects``."""
        texts = {c: readonly(np.array([getattr(o, c) for o in objects], dtype=str)) for c in _TEXT_COLUMNS}
        return cls(
            t=readonly(np.array([o.t for o in objects], dtype=np.float64)),
            position=readonly(np.array([o.position for o in objects], dtype=np.float64).reshape(-1, 3)),
            **texts,
        )

    def __post_init__(self) -> None:
        n = self.t.shape[0]
        shapes = {c: getattr(self, c).shape for c in ("position", *_TEXT_COLUMNS)}
        if self.t.ndim != 1 or shapes["position"] != (n, 3) or any(shapes[c] != (n,) for c in _TEXT_COLUMNS):
            shown = ", ".join(f"{c} {s}" for c, s in {"t": self.t.shape, **shapes}.items())
            raise ValueError(f"object state columns of unequal lengths ({shown})")

    def __len__(self) -> int:
        return int(self.t.size)

    def states(self) -> tuple[ObjectState, ...]:
        """The states as :class:`~review_app.episode.model.ObjectState` values (slow for a day's)."""
        texts = [getattr(self, c).tolist() for c in _TEXT_COLUMNS]
        positions = map(tuple, self.position.tolist())
        return tuple(
            ObjectState(t, n, p, f, c, h, k)
            for t, p, n, f, c, h, k in zip(self.t.tolist(), positions, *texts, strict=True)
        )


def _no_objects() -> ObjectColumns:
    return ObjectColumns.of(())


@dataclass(frozen=True)
class EpisodeOverview:
    """The whole episode at a glance (see the module docs); arrays read-only."""

    episode_id: str
    n_samples: int
    t_start: float
    t_stop: float
    joint_names: tuple[str, ...]
    #: (M,) times of the kept samples, epoch s; (M, J) their joints; (M, 3) their base pose.
    path_t: np.ndarray
    path_joints: np.ndarray
    path_base: np.ndarray
    #: From ``yaw_turn_ns[k]`` on, the yaw is its wrapped value plus ``yaw_turns[k]`` whole turns.
    yaw_turn_ns: np.ndarray
    yaw_turns: np.ndarray
    plan: tuple[PlanStep, ...] = ()
    #: The object states, as columns (:attr:`objects` gives them as values).
    object_columns: ObjectColumns = field(default_factory=_no_objects)
    causal: tuple[CausalEvent, ...] = ()
    base_targets: tuple[BaseTarget, ...] = ()

    @cached_property
    def objects(self) -> tuple[ObjectState, ...]:
        """The object states as values (built on first use: slow for a day's)."""
        return self.object_columns.states()


def episode_overview(episode: Episode, *, points: int = PATH_POINTS) -> EpisodeOverview:
    """The overview of ``episode`` (one pass over its arrays)."""
    if episode.n_samples == 0:
        raise ValueError("an episode with no samples has no overview")
    index = path_indices(episode.n_samples, points)
    steps = _yaw_steps(episode.base_poses[:, 2])
    turns = (steps - _wrap_steps(steps)) // _YAW_TURN
    change = np.flatnonzero(np.diff(turns, prepend=turns[0] - 1))
    return EpisodeOverview(
        episode_id=episode.meta.episode_id,
        n_samples=episode.n_samples,
        t_start=episode.t_start,
        t_stop=episode.t_stop,
        joint_names=episode.joint_names,
        path_t=readonly(episode.t[index]),
        path_joints=readonly(episode.joint_positions[index]),
        path_base=readonly(episode.base_poses[index]),
        yaw_turn_ns=readonly(seconds_to_ns(episode.t[change])),
        yaw_turns=readonly(turns[change]),
        plan=episode.plan,
        object_columns=ObjectColumns.of(episode.objects),
        causal=episode.causal,
        base_targets=episode.base_targets,
    )


_URL_SCHEMES = ("postgresql:", "postgres:")


def overview_path(memory: str | Path, episode_id: str) -> Path:
    """Where the overview of ``episode_id`` in ``memory`` lives.

    Beside a memory file: ``<memory>.overview/<episode id>.npz``. A PostgreSQL memory
    (``postgresql://...``) is not a path: its overviews are kept on this machine, in
    ``$REVIEW_APP_OVERVIEW_DIR``, else ``$REVIEW_APP_CACHE`` (else ``~/.cache/review_app``)
    ``/overviews``, then ``/<database>/<episode id>.npz``,
    the database named by its host, port and name (never its user or password), so every
    user of one database on this machine shares them; another machine builds its own.
    """
    name = f"{quote(episode_id, safe='')}.npz"
    text = str(memory)
    if text.lower().startswith(_URL_SCHEMES):
        root = os.environ.get("REVIEW_APP_OVERVIEW_DIR")
        return (Path(root) if root else _cache_root() / "overviews") / _database_key(text) / name
    memory = Path(memory)
    return memory.with_name(memory.name + ".overview") / name


def _cache_root() -> Path:
    root = os.environ.get("REVIEW_APP_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "review_app"
    )
    return Path(root)


def _database_key(url: str) -> str:
    """A folder name for the database ``url`` names: host, port and database, user and password left out."""
    parts = urlsplit(url)
    host = parts.hostname or ""
    try:
        port = parts.port or 5432
    except ValueError:
        port = 5432
    query = "&".join(sorted(q for q in parts.query.split("&") if q and not q.lower().startswith("password=")))
    place = f"{host}:{port}{parts.path}" + (f"?{query}" if query else "")
    digest = hashlib.sha256(place.encode()).hexdigest()[:12]
    shown = re.sub(r"[^A-Za-z0-9._-]+", "_", f"{host or 'local'}-{port}-{parts.path.strip('/') or 'db'}")
    return f"{shown[:60]}-{digest}"


def write_overview(overview: EpisodeOverview, path: str | Path) -> None:
    """Store ``overview`` as one ``.npz`` (written beside ``path``, renamed into place)."""
    path = Path(path)
    events = {
        "plan": [[s.name, list(s.parameters), s.t_start, s.t_stop, s.outcome] for s in overview.plan],
        "causal": [[c.t, c.event, list(c.causes)] for c in overview.causal],
        "base_targets": [[b.t, b.x, b.y, b.theta] for b in overview.base_targets],
    }
    head = {
        "version": OVERVIEW_VERSION,
        "episode_id": overview.episode_id,
        "n_samples": overview.n_samples,
        "t_start": overview.t_start,
        "t_stop": overview.t_stop,
        "joint_names": list(overview.joint_names),
    }
    part = path.with_name(path.name + ".part")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with part.open("wb") as f:
            arrays = {
                "head": np.array(json.dumps(head)),
                "events": np.array(json.dumps(events)),
                "path_t": overview.path_t,
                "path_joints": overview.path_joints,
                "path_base": overview.path_base,
                "yaw_turn_ns": overview.yaw_turn_ns,
                "yaw_turns": overview.yaw_turns,
                **_object_arrays(overview.object_columns),
            }
            np.savez(f, allow_pickle=False, **arrays)
        os.replace(part, path)
    except OSError as exc:
        with contextlib.suppress(OSError):  # e.g. its folder could not be made
            part.unlink(missing_ok=True)
        raise EpisodeFileError(f"cannot write the episode overview {path}: {exc.strerror or exc}") from None


def _object_arrays(columns: ObjectColumns) -> dict[str, np.ndarray]:
    out = {"object_t": columns.t, "object_position": columns.position}
    for c in _TEXT_COLUMNS:
        out[f"object_{c}"] = getattr(columns, c)
    return out


def read_overview(path: str | Path) -> EpisodeOverview:
    """Read an overview :func:`write_overview` stored.

    Raises:
        EpisodeFileError: the file is missing, not an overview, or of another version.
    """
    path = Path(path)
    try:
        with np.load(path, allow_pickle=False) as z:
            head = json.loads(str(z["head"]))
            events = json.loads(str(z["events"]))
            arrays = {k: z[k] for k in ("path_t", "path_joints", "path_base", "yaw_turn_ns", "yaw_turns")}
            objects = {k: z[k] for k in _OBJECT_COLUMNS}
    except FileNotFoundError:
        raise EpisodeFileError(f"episode overview not found: {path}") from None
    except (OSError, ValueError, KeyError) as exc:
        raise EpisodeFileError(f"{path} is not an episode overview: {exc}") from None
    if head.get("version") != OVERVIEW_VERSION:
        raise EpisodeFileError(
            f"{path}: overview version {head.get('version')!r}, this review_app reads version {OVERVIEW_VERSION}"
        )
    try:
        return EpisodeOverview(
            episode_id=str(head["episode_id"]),
            n_samples=int(head["n_samples"]),
            t_start=float(head["t_start"]),
            t_stop=float(head["t_stop"]),
            joint_names=tuple(head["joint_names"]),
            **{k: readonly(v) for k, v in arrays.items()},
            plan=tuple(PlanStep(n, tuple(p), a, b, o) for n, p, a, b, o in events["plan"]),
            object_columns=ObjectColumns(
                t=readonly(objects["object_t"].astype(np.float64, copy=False)),
                position=readonly(objects["object_position"].astype(np.float64, copy=False).reshape(-1, 3)),
                **{c: readonly(objects[f"object_{c}"].astype(str, copy=False)) for c in _TEXT_COLUMNS},
            ),
            causal=tuple(CausalEvent(t, e, tuple(c)) for t, e, c in events["causal"]),
            base_targets=tuple(BaseTarget(*b) for b in events["base_targets"]),
        )
    except (KeyError, TypeError, ValueError) as exc:
        raise EpisodeFileError(f"{path}: the overview's contents are malformed: {exc}") from None
