"""Content selection: the reference-direction-target chain that pins an object down.

The candidate nodes' memberships, weighted by the reference's salience and
the direction's prior, give each a probability; the chain always names the
target's support when it has one and is otherwise the shortest one that tells
the target apart from every other entity of its kind (each distractor ruled
out by a node that clearly does not hold for it), the best of its length by
the paper's objective (eq. 2). A reference that is not unique itself is
pinned down by a nested node; "the other cup" is a reference too.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from review_app.errors import QueryError

from .environment import Environment
from .relations import PROJECTIVE_ZERO_M, _between, _frame_axes, _frame_of, _memberships, _View
from .templates import _D, DIRECTIONS, PAIR_DIRECTIONS, PROJECTIVE, SUPPORT, SpatialTemplates

__all__ = [
    "Description",
    "RDTNode",
]

#: A node is a candidate when its membership is at least this.
CANDIDATE_MIN = 0.5
#: A distractor is ruled out by a node whose membership for it is below this
#: (well below CANDIDATE_MIN, so that a listener with other thresholds agrees) ...
EXCLUDE_MAX = 0.15
#: ... and when its joint score is at most this fraction of the target's.
RATIO_MAX = 0.3


@dataclass(frozen=True)
class RDTNode:
    """One reference-direction-target node: ``target`` is ``direction`` of ``reference``."""

    reference: str
    direction: str
    target: str
    #: What the listener hears for the reference and the target ("the sink").
    reference_noun: str
    target_noun: str
    #: "listener", "robot", "intrinsic" for projective directions, "" otherwise.
    frame: str
    #: Gap between target and reference footprints, metres.
    distance_m: float
    #: Membership of the target in this node, [0, 1].
    probability: float
    #: Second reference (only for "between").
    reference2: str = ""
    reference2_noun: str = ""
    #: -1 when the node locates the described object; i when it pins down the
    #: reference of node i (a nested chain: "the cup on the stove").
    describes: int = -1


@dataclass(frozen=True)
class Description:
    """A spatial description: the sentence, its RDT chain and how sure it is."""

    text: str
    #: The location phrase alone ("on the sink, to the left of the stove"), for
    #: sentences of others ("I put down the cup " + location).
    location: str
    chain: tuple[RDTNode, ...]
    target: str
    #: Whether no other entity of the target's kind fits the chain.
    unambiguous: bool
    viewpoint: str
    #: Nouns of the other entities a listener could have taken for the target.
    distractors: tuple[str, ...] = field(default=())


@dataclass(frozen=True)
class _Candidate:
    ref: int
    direction: str
    membership: float
    ref2: int = -1
    #: Nested node pinning the reference down, or None when its noun is unique.
    nested: tuple[int, str, float] | None = None
    #: The reference is the one other entity of the target's noun ("the other cup").
    other: bool = False

    @property
    def cost(self) -> int:
        return 1 + (self.nested is not None)


def _the_other(env: Environment, target: int, rows: list[int]) -> int | None:
    """The entity "the other <kind>" means: the only other one, or the only other one on the same support."""
    mates = rows[1:]
    if len(mates) == 1:
        return mates[0]
    support = env.support[target]
    if support < 0:
        return None
    beside = [j for j in mates if env.support[j] == support]
    return beside[0] if len(beside) == 1 else None


def _identify(
    env: Environment, ref: int, *, avoid: set[int], view: _View, tpl: SpatialTemplates
) -> tuple[int, str, float] | None:
    """A single node (reference, direction, membership) that tells ``ref`` from its noun-mates."""
    mates = env.same_noun(ref)
    if not mates:
        return None
    rows = [ref, *mates]
    mem, _ = _memberships(env, rows, view)
    m = mem[0]  # (N, D)
    others = mem[1:]  # (mates, N, D)
    ok = (m >= CANDIDATE_MIN) & ((others < EXCLUDE_MAX) & (others <= RATIO_MAX * m[None])).all(0)
    ok[list(avoid | {ref})] = False
    ok[env.noun_shared] = False
    if not ok.any():
        return None
    prior = np.array([tpl.prior[d] for d in PAIR_DIRECTIONS])
    score = np.where(ok, m * env.salience[:, None] * prior[None, :], -1.0)
    j, k = np.unravel_index(int(np.argmax(score)), score.shape)
    return int(j), PAIR_DIRECTIONS[int(k)], float(m[j, k])


def _candidates(
    env: Environment, target: int, rows: list[int], view: _View, tpl: SpatialTemplates, *, nested: bool
) -> tuple[list[_Candidate], np.ndarray, np.ndarray]:
    """Candidate nodes for ``target``, their memberships for ``rows`` (target first), their p.

    With ``nested``, references whose noun is shared get a nested node that
    pins them down (near ones only); without, they are left out.
    """
    mem, gap = _memberships(env, rows, view)
    n = len(env.entities)
    carried = {j for j in range(n) if env.support[j] == target}
    target_noun = env.entities[target].noun
    usable = [
        j
        for j in range(n)
        if j != target
        and j not in carried
        and env.entities[j].noun != target_noun
        and gap[0, j] < PROJECTIVE_ZERO_M
    ]
    cands: list[_Candidate] = []
    columns: list[np.ndarray] = []
    other = _the_other(env, target, rows)
    if other is not None and other not in carried:
        # "The other cup": the one other of its kind (on the same support). For that
        # one, "the other cup" is the target: only relations that are not symmetric help.
        back, _ = _memberships(env, [other], view)
        k_other = rows.index(other)
        for d in PAIR_DIRECTIONS:
            m = float(mem[0, other, _D[d]])
            if m >= CANDIDATE_MIN and d not in SUPPORT:
                column = mem[:, other, _D[d]].copy()
                column[k_other] = back[0, target, _D[d]]
                cands.append(_Candidate(other, d, m, other=True))
                columns.append(column)
    nested_cache: dict[int, tuple[int, str, float] | None] = {}

    def nested_for(j: int) -> tuple[bool, tuple[int, str, float] | None]:
        if not env.noun_shared[j]:
            return True, None
        if not nested or gap[0, j] > PROJECTIVE_ZERO_M:
            return False, None
        if j not in nested_cache:
            nested_cache[j] = _identify(env, j, avoid={target, *carried}, view=view, tpl=tpl)
        return nested_cache[j] is not None, nested_cache[j]

    usable_mask = np.zeros(n, dtype=bool)
    usable_mask[usable] = True
    hits = np.argwhere((mem[0] >= CANDIDATE_MIN) & usable_mask[:, None])
    if nested:
        # One batch for every row the nested identifications will read.
        shared = {j for j, _ in hits.tolist() if env.noun_shared[j] and gap[0, j] <= PROJECTIVE_ZERO_M}
        _memberships(env, sorted({r for j in shared for r in (j, *env.same_noun(j))}), view)
    for j, k in hits.tolist():
        ok, pin = nested_for(j)
        if ok:
            cands.append(_Candidate(j, PAIR_DIRECTIONS[k], float(mem[0, j, k]), nested=pin))
            columns.append(mem[:, j, k])
    # "between": pairs of unique, fixed-or-near references around the target.
    unique_near = [j for j in usable if not env.noun_shared[j] and gap[0, j] < 1.5]
    pairs = np.array(list(itertools.combinations(unique_near, 2)), dtype=int).reshape(-1, 2)
    if len(pairs):
        bet = _between(env, rows, pairs)
        bet[1:] = _between(env, rows[1:], pairs, lenient=True)
        for q in np.nonzero(bet[0] >= CANDIDATE_MIN)[0]:
            j1, j2 = (int(v) for v in pairs[q])
            if mem[0, j1, _D["on"]] or mem[0, j2, _D["on"]] or mem[0, j1, _D["in"]] or mem[0, j2, _D["in"]]:
                continue
            cands.append(_Candidate(j1, "between", float(bet[0, q]), ref2=j2))
            columns.append(bet[:, q])
    matrix = np.array(columns).reshape(len(cands), len(rows))
    sal = np.array(
        [
            env.salience[c.ref] if c.ref2 < 0 else 0.5 * (env.salience[c.ref] + env.salience[c.ref2])
            for c in cands
        ]
    )
    prior = np.array([tpl.prior[c.direction] for c in cands])
    p = matrix[:, 0] * sal * prior if len(cands) else np.zeros(0)
    return cands, matrix, p


def _combinations(pool: np.ndarray, r: int) -> np.ndarray:
    if r == 0:
        return np.zeros((1, 0), dtype=int)
    if len(pool) < r:
        return np.zeros((0, r), dtype=int)
    picks = np.array(list(itertools.combinations(range(len(pool)), r)), dtype=int).reshape(-1, r)
    return pool[picks]


def _landmark(env: Environment, cands: list[_Candidate], support: int, p: np.ndarray) -> int | None:
    """The best projective or next-to relation to an object on the same support, if one is clear."""
    best: int | None = None
    for i, c in enumerate(cands):
        if c.direction not in (*PROJECTIVE, "next_to") or c.nested is not None or c.other or c.ref2 >= 0:
            continue
        if env.fixed[c.ref] or env.support[c.ref] != cands[support].ref or c.membership < 0.7:
            continue
        if best is None or p[i] > p[best]:
            best = i
    return best


def _far_candidate(
    env: Environment, target: int, rows: list[int], view: _View
) -> tuple[list[_Candidate], np.ndarray, np.ndarray]:
    """Nothing is near: the side of the nearest facility it is on, however far ("in front of the fridge")."""
    fixed = np.nonzero(env.fixed)[0]
    if not len(fixed):
        raise QueryError(f"the scene has no facility to say where {env.entities[target].label} is")
    _, gap = _memberships(env, rows, view)
    j = int(fixed[np.argmin(gap[0, fixed])])
    los, front = _frame_axes(env, view)
    axes = {
        "left": los[j] + np.pi / 2,
        "right": los[j] - np.pi / 2,
        "front": front[j],
        "behind": front[j] + np.pi,
    }
    v = env.centroids[rows] - env.centroids[j]
    angle = np.arctan2(v[:, 1], v[:, 0])
    m = {d: np.maximum(np.cos(angle - a), 0.0) ** 2 for d, a in axes.items()}
    d = max(m, key=lambda k: m[k][0])
    return [_Candidate(j, d, float(m[d][0]))], m[d][None, :], np.array([float(m[d][0])])


def _select(
    cands: list[_Candidate], matrix: np.ndarray, p: np.ndarray, tpl: SpatialTemplates
) -> tuple[tuple[int, ...], bool]:
    """The shortest unambiguous combination of candidates with the best objective.

    A combination names the target's support (on/in) whenever it has one, as
    people do (Table I of the paper; ALFRED's "on the counter"); every other
    node must help rule out a distractor or the combination is not shortest.
    """
    if not cands:
        return (), False
    dir_index = {d: i for i, d in enumerate(DIRECTIONS)}
    dirs = np.array([dir_index[c.direction] for c in cands])
    cost = np.array([c.cost for c in cands])
    is_support = np.array([c.direction in SUPPORT for c in cands])
    k_total = len(cands)
    order = np.argsort(-p, kind="stable")
    supports = order[is_support[order]][:3]
    others = order[~is_support[order]]
    anchors = [np.array([s], dtype=int) for s in supports] if len(supports) else [np.zeros(0, dtype=int)]
    fallback: tuple[float, tuple[int, ...]] | None = None
    for length in range(1, max(1, tpl.max_nodes) + 1):
        best: tuple[float, tuple[int, ...]] | None = None
        for anchor in anchors:
            budget = length - int(cost[anchor].sum())
            if budget < 0:
                continue
            for r in range(0, budget + 1):
                pool = others if r <= 1 else others[:24]
                combos = _combinations(pool, r)
                if not len(combos) or (r == 0 and len(anchor) == 0):
                    continue
                idx = np.concatenate([np.broadcast_to(anchor, (len(combos), len(anchor))), combos], axis=1)
                idx = idx[cost[idx].sum(axis=1) == length]
                if not len(idx):
                    continue
                rows = matrix[idx]  # (C, r, R)
                score = rows.prod(axis=1)  # (C, R)
                s_target = score[:, 0]
                if matrix.shape[1] > 1:
                    excluded = rows[:, :, 1:].min(axis=1) < EXCLUDE_MAX
                    clear = (score[:, 1:] <= RATIO_MAX * s_target[:, None]) & excluded
                    unambiguous = clear.all(axis=1)
                    margin = (s_target[:, None] - score[:, 1:]).min(axis=1)
                else:
                    unambiguous = np.ones(len(idx), dtype=bool)
                    margin = s_target
                pk = p[idx]
                objective = pk.mean(axis=1) - tpl.alpha * length / k_total
                for a, b in itertools.combinations(range(idx.shape[1]), 2):
                    objective = objective + tpl.pair[dirs[idx[:, a]], dirs[idx[:, b]]] * pk[:, a] * pk[:, b]
                if unambiguous.any():
                    i = int(np.argmax(np.where(unambiguous, objective, -np.inf)))
                    if best is None or objective[i] > best[0]:
                        best = (float(objective[i]), tuple(int(v) for v in idx[i]))
                j = int(np.argmax(margin))
                if fallback is None or margin[j] > fallback[0]:
                    fallback = (float(margin[j]), tuple(int(v) for v in idx[j]))
        if best is not None:
            return best[1], True
    return (fallback[1] if fallback else (int(order[0]),)), False


def _order(cands: list[_Candidate], chosen: tuple[int, ...], p: np.ndarray) -> list[int]:
    """Support node first, then by falling probability, as people order them."""
    return sorted(chosen, key=lambda i: (cands[i].direction not in SUPPORT, -p[i]))


def _chain(
    env: Environment,
    target: int,
    cands: list[_Candidate],
    chosen: list[int],
    matrix_row0: np.ndarray,
    view: _View,
    tpl: SpatialTemplates,
) -> tuple[RDTNode, ...]:
    nodes: list[RDTNode] = []
    t_ent = env.entities[target]
    nested_nodes: list[tuple[int, tuple[int, str, float]]] = []
    for i in chosen:
        c = cands[i]
        ref = env.entities[c.ref]
        ref2 = env.entities[c.ref2] if c.ref2 >= 0 else None
        nodes.append(
            RDTNode(
                reference=ref.name,
                direction=c.direction,
                target=t_ent.name,
                reference_noun=(
                    tpl.render(tpl.sentence["other"], "[sentence].other", kind=t_ent.kind)
                    if c.other
                    else ref.noun
                ),
                target_noun=t_ent.noun,
                frame=_frame_of(env, c.ref, c.direction, view),
                distance_m=_gap(env, target, c.ref, view),
                probability=float(matrix_row0[i]),
                reference2=ref2.name if ref2 else "",
                reference2_noun=ref2.noun if ref2 else "",
            )
        )
        if c.nested is not None:
            nested_nodes.append((len(nodes) - 1, c.nested))
    for parent, (j, d, m) in nested_nodes:
        ref_ent = env.entities[env.index[nodes[parent].reference]]
        inner = env.entities[j]
        nodes.append(
            RDTNode(
                reference=inner.name,
                direction=d,
                target=ref_ent.name,
                reference_noun=inner.noun,
                target_noun=ref_ent.noun,
                frame=_frame_of(env, j, d, view),
                distance_m=_gap(env, ref_ent.id, j, view),
                probability=m,
                describes=parent,
            )
        )
    return tuple(nodes)


def _gap(env: Environment, a: int, b: int, view: _View) -> float:
    return float(_memberships(env, [a], view)[1][0, b])
