"""Reading a text for the fact guard: clauses, frames with roles and negation, causal links.

Rules over words (no parser model): a text is split into clauses; each clause's
events and states (*frames*) get who did what to whom (agent, patient, place,
instrument) and whether they are negated; connectives tell which parts are
given as causes and which as effects.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from .guard_words import _ENDS, _PARTICIPLES, GuardWords, Token, WordGroup, _tokens

#: Nothing public: the reader serves :func:`review_app.ask.check_rephrasing` only.
__all__: list[str] = []


ROBOT, YOU, UNKNOWN = "<robot>", "<you>", "<?>"


@dataclass
class Frame:
    """An event or a state in a clause, with its participants by role."""

    group: WordGroup
    roles: dict[str, str]
    #: True, False, or None where the reading cannot tell (a raw step that ended in failure).
    negated: bool | None
    #: Index of the token that names it, in the reading's tokens.
    at: int
    clause: str
    passive: bool = False
    #: The frame this one depends on (an infinitive or gerund after its verb), else None.
    parent: Frame | None = field(default=None, repr=False)
    #: Part of a task's name ("my task pour milk into the bowl"), not said to have happened.
    named: bool = False

    @property
    def concept(self) -> str:
        return self.group.name

    @property
    def kind(self) -> str:
        return self.group.kind


@dataclass
class Reading:
    """What the guard reads in one text."""

    tokens: list[Token]
    frames: list[Frame]
    #: (cause span, effect span) as token index ranges, from connectives.
    links: list[tuple[tuple[int, int], tuple[int, int]]]
    #: Nouns the robot owns in the text ("my camera", "the robot's tray").
    robot_owned: set[str]


@dataclass
class _NP:
    head: str  # an entity: ROBOT, YOU, UNKNOWN, a person, a stem
    start: int
    end: int  # exclusive
    negative: bool = False  # "no persons", "nobody", "nothing"
    owner: str = ""
    at: int = 0  # the head's index


_TASK_WORDS = frozenset({"task", "job", "assignment", "mission", "chore", "duty"})
#: "There were persons in view" and "persons were in view" say one thing; "I had to be at the sink".
_EXIST = WordGroup("at", "state", frozenset({"there"}))
_AT = WordGroup("at", "state", frozenset({"be"}))
_GERUND_PREPOSITIONS = frozenset({"for", "by", "without", "after", "before", "of", "from", "about"})
#: Negation words that negate a predicate (the quantifiers "no", "nobody" negate their noun phrase).
_NEG_CUES = frozenset({"not", "never", "cannot", "unabl", "unable", "without", "neither", "nor"})


class _Reader:
    def __init__(self, words: GuardWords) -> None:
        self.w = words

    # --- token classes

    def is_function(self, t: Token) -> bool:
        return not t.literal and (
            t.text in self.w.neutral or t.stem in self.w.neutral or t.text in self.w.determiners
        )

    def entity(self, t: Token) -> str | None:
        """The participant a token names, if it can head a noun phrase."""
        if t.literal:
            return "«" + t.text + "»"
        if t.text in self.w.robot:
            return ROBOT
        if t.text in self.w.addressee:
            return YOU
        if t.text in ("nobody", "nothing", "none", "noone"):
            return "person" if t.text != "nothing" else UNKNOWN
        if t.text in self.w.unresolved:
            return UNKNOWN
        if t.stem in self.w.generic_persons:
            return "person"
        if t.text in _ENDS or t.text in (",", "(", ")", "[", "]", "'s") or t.text.isdigit():
            return None
        if t.text in self.w.prepositions or t.text in self.w.negations or t.stem in self.w.negations:
            return None
        if t.text in self.w.determiners or self.is_function(t):
            return None
        if t.stem in self.w.breaks or t.stem in self.w.copulas:
            return None
        if len(t.text) > 4 and t.text.endswith("ed") and not self.groups(t, "thing"):
            return None  # "programmed", "exploded": a verb the guard does not know, no participant
        return t.stem

    def groups(self, t: Token, kind: str) -> WordGroup | None:
        if t.literal:
            return None
        for g in self.w.by_stem.get(t.stem, ()):
            if g.kind == kind:
                return g
        return None

    def prev_index(self, toks: Sequence[Token], i: int, lo: int) -> int:
        """The index of the last token before ``i`` that is not an adverb-like neutral or a negation."""
        j = i - 1
        while j >= lo and (
            toks[j].stem in self.w.negations
            or toks[j].text in ("very", "really", "too", "still", "already", "also", "just", "again", "now")
        ):
            j -= 1
        return j

    def copula_before(self, toks: Sequence[Token], i: int, lo: int) -> bool:
        j = self.prev_index(toks, i, lo)
        return j >= lo and toks[j].stem in self.w.copulas

    def predicate(self, toks: Sequence[Token], i: int, lo: int, hi: int) -> tuple[WordGroup, bool] | None:
        """(group, passive) when token ``i`` names an event or a state."""
        t = toks[i]
        if t.literal or t.text in ("'s",):
            return None
        if i > lo and toks[i - 1].text in ("word", "words") and not t.literal:
            return None  # "the word follow": a word, not an event
        event = self.groups(t, "event")
        state = self.groups(t, "state")
        if event is None and state is None:
            return None
        if t.stem in self.w.copulas and i + 1 < hi and self.groups(toks[i + 1], "state") is not None:
            return None  # "got ready": a linking verb
        first = t.text.split()[0]
        participle = first.endswith("ed") or first in _PARTICIPLES
        copula = self.copula_before(toks, i, lo)
        if state is not None and t.text in self.w.prepositions:
            nxt = toks[i + 1].text if i + 1 < hi else "."
            at_end = nxt in _ENDS or nxt == "," or (i + 1 < hi and toks[i + 1].stem in self.w.breaks)
            if not (copula and (at_end or state.symmetric)):
                return None  # "on the tray" is a place; "the lights were on", "you were near me" are states
            return state, False
        j = self.prev_index(toks, i, lo)
        if (
            j >= lo
            and toks[j].text == "to"
            and t.text.endswith("s")
            and t.text != t.stem
            and event is not None
        ):
            return None  # "listen to commands": a noun after "to", no infinitive
        if event is not None and copula and participle:
            return event, True
        if state is not None and (copula or event is None):
            return state, False
        j = self.prev_index(toks, i, lo)
        if state is not None and j >= lo and toks[j].text in self.w.determiners:
            return state, False
        if event is not None:
            # "a step of my task", "the therapist's command": a noun with a determiner is no event,
            # unless it is a gerund or the verb after "to".
            if j >= lo and toks[j].text in ("a", "an", "the", "my", "your") and not t.text.endswith("ing"):
                return None
            return event, False
        return None

    # --- noun phrases

    def noun_phrases(self, toks: Sequence[Token], lo: int, hi: int, preds: set[int]) -> list[_NP]:
        """The noun phrases of a clause: their head entity, owner and whether a quantifier negates them."""
        out: list[_NP] = []
        i = lo
        while i < hi:
            t = toks[i]
            if i in preds or (self.entity(t) is None and t.text not in self.w.determiners):
                i += 1
                continue
            start, negative, owner = i, False, ""
            head: str | None = None
            head_at = -1
            while i < hi and i not in preds:
                t = toks[i]
                if t.text in ("no", "nobody", "nothing", "none"):
                    negative = True
                if t.text in ("my", "your"):
                    owner = ROBOT if t.text == "my" else YOU
                    i += 1
                    continue
                if t.text == "'s":
                    if head is not None:
                        owner, head = head, None
                    i += 1
                    continue
                if t.text in self.w.determiners and t.text not in self.w.unresolved:
                    if head is not None:
                        break
                    i += 1
                    continue
                e = self.entity(t)
                if e is None:
                    if head is None and self.is_function(t) and t.text not in self.w.prepositions:
                        if t.stem not in self.w.breaks and t.text not in _ENDS and t.text != ",":
                            i += 1
                            continue
                    break
                if e in (ROBOT, YOU, UNKNOWN):
                    nxt = toks[i + 1] if i + 1 < hi and i + 1 not in preds else None
                    if t.text == "robot" and nxt is not None and nxt.text == "'s":
                        owner, i = ROBOT, i + 2
                        continue
                    if (
                        t.text == "robot"
                        and nxt is not None
                        and self.entity(nxt) not in (None, ROBOT, YOU, UNKNOWN)
                    ):
                        owner, i = ROBOT, i + 1  # "the robot field of view"
                        continue
                    if head is None:
                        head, head_at = e, i
                        i += 1
                    break
                head, head_at = e, i
                i += 1
            if head is not None:
                out.append(_NP(head, start, head_at + 1, negative, owner, head_at))
            if i == start:
                i += 1
        return out

    # --- reading

    def read(self, text: str, merge: frozenset[str] = frozenset()) -> Reading:
        toks = _tokens(text, self.w, merge)
        reading = Reading(toks, [], [], set())
        bounds: list[tuple[int, int]] = []
        start = 0
        for i, t in enumerate(toks):
            if t.text in _ENDS:
                if i > start:
                    bounds.append((start, i))
                start = i + 1
        if start < len(toks):
            bounds.append((start, len(toks)))
        previous: tuple[int, int] | None = None
        for lo, hi in bounds:
            self._sentence(toks, lo, hi, reading, previous)
            previous = (lo, hi)
        return reading

    def _connective(self, toks: Sequence[Token], i: int, hi: int) -> tuple[str, int] | None:
        """("cause" or "effect", length) when a connective starts at ``i``."""
        for side, table in (("cause", self.w.cause_after), ("effect", self.w.effect_after)):
            for pattern in table:
                n = len(pattern)
                if i + n <= hi and all(toks[i + k].stem == p for k, p in enumerate(pattern)):
                    if pattern == ("so",):
                        after = [t.text for t in toks[i + 1 : i + 4]]
                        if any(a in ("could", "can", "would", "might", "that") for a in after):
                            return "cause", 1  # "so I could grasp it": a purpose
                        if i + 1 < hi and toks[i + 1].stem in ("many", "much", "far", "long"):
                            return None
                    if pattern == ("make",) and not toks[i].text.endswith("ing"):
                        continue
                    return side, n
        return None

    def _sentence(
        self,
        toks: Sequence[Token],
        lo: int,
        hi: int,
        reading: Reading,
        previous: tuple[int, int] | None,
    ) -> None:
        marks: list[tuple[int, int, str]] = []
        i = lo
        while i < hi:
            found = self._connective(toks, i, hi)
            if found:
                marks.append((i, i + found[1], found[0]))
                i += found[1]
            else:
                i += 1
        spans: list[tuple[int, int]] = []
        edge = lo
        for s, e, _ in marks:
            spans.append((edge, s))
            edge = e
        spans.append((edge, hi))
        for k, (s, _, side) in enumerate(marks):
            before, after = spans[k], spans[k + 1]
            comma = next((j for j in range(after[0], after[1]) if toks[j].text == ","), None)
            opens = before[1] <= before[0] or (
                side == "cause"
                and toks[s - 1].text in (",", "and", "but")
                and comma is not None
                and comma + 1 < after[1]
                and toks[comma + 1].stem not in self.w.breaks
            )
            if opens:  # "Because B, A" (also after "..., and"): the cause comes first
                if side == "cause":
                    if comma is not None:
                        reading.links.append(((after[0], comma), (comma + 1, after[1])))
                    elif previous is not None:
                        reading.links.append((after, previous))
                elif previous is not None:
                    reading.links.append((previous, after))
                continue
            if side == "cause":
                reading.links.append((after, before))
            else:
                reading.links.append((before, after))
        # Clauses: split at commas, connectives and breaks.
        cuts = {j for s, e, _ in marks for j in range(s, e)}
        clauses: list[tuple[int, int]] = []
        start = lo
        for j in range(lo, hi):
            t = toks[j]
            if j in cuts or t.text == "," or (t.stem in self.w.breaks and not t.literal):
                if j > start:
                    clauses.append((start, j))
                start = j + 1
        if start < hi:
            clauses.append((start, hi))
        subject: str | None = None
        named = False
        for a, b in clauses:
            subject, named = self._clause(toks, a, b, subject, named, reading)

    def _clause(
        self,
        toks: Sequence[Token],
        lo: int,
        hi: int,
        subject: str | None,
        named_before: bool,
        reading: Reading,
    ) -> tuple[str | None, bool]:
        """Frames of one clause; returns the subject the next clause may take, and whether this
        clause names a task ("my task pour milk into the bowl and wipe the table")."""
        preds: dict[int, tuple[WordGroup, bool]] = {}
        for i in range(lo, hi):
            p = self.predicate(toks, i, lo, hi)
            if p is not None:
                preds[i] = p
        nps = self.noun_phrases(toks, lo, hi, set(preds))
        for np in nps:
            if np.owner == ROBOT:
                reading.robot_owned.add(np.head)
        text = " ".join(t.text for t in toks[lo:hi])
        existential = [i for i in range(lo, hi - 1) if toks[i].text == "there" and toks[i + 1].stem == "be"]
        wheres = [
            i
            for i in range(lo, hi - 1)
            if toks[i].stem == "be"
            and self.w.prepositions.get(toks[i + 1].text) == "where"
            and i + 1 not in preds
        ]
        if not preds and not existential and not wheres:
            if nps:  # "The robot, which ...": a subject for the next clause
                return nps[-1].head, nps[-1].head in _TASK_WORDS
            return subject, False
        order = sorted(preds)
        first = min([*order, *existential, *wheres])
        before = [np for np in nps if np.at < first and toks[np.at].text != "there"]
        clause_subject, subject_negative = subject, False
        if lo > 0 and toks[lo - 1].stem in ("which", "who") and subject is not None:
            pass  # "the robot, which was ...": the relative clause is about the robot
        elif before:
            clause_subject, subject_negative = before[-1].head, before[-1].negative
        # A task's name is no statement: "it was a step of my task pour milk into the bowl".
        p0 = self.prev_index(toks, first, lo - 1)
        p1 = self.prev_index(toks, p0, lo - 1) if p0 >= lo else -1
        named = (
            bool(order)
            and first == order[0]
            and (
                (p0 >= 0 and toks[p0].stem in _TASK_WORDS)
                or (p0 >= 0 and toks[p0].text == "to" and p1 >= 0 and toks[p1].stem in _TASK_WORDS)
                or (not before and named_before)
                or (
                    not before
                    and p0 == lo - 1
                    and lo >= 2
                    and toks[lo - 1].text == ","
                    and toks[lo - 2].stem in _TASK_WORDS
                )
            )
        )
        if named:
            clause_subject = UNKNOWN
        frames: list[Frame] = []
        for x in existential:
            after = [np for np in nps if np.at > x + 1]
            theme = after[0] if after else None
            cues = sum(1 for j in range(x, theme.start if theme else hi) if toks[j].stem in _NEG_CUES)
            roles: dict[str, str] = {"theme": theme.head} if theme else {}
            if theme is not None:
                rest = [np for np in after[1:] if np.start >= theme.end]
                preps = [toks[j].text for j in range(theme.end, rest[0].start)] if rest else []
                if rest and any(self.w.prepositions.get(p) == "where" for p in preps):
                    roles["where"] = rest[0].head
            there_negated = bool(cues % 2) ^ bool(theme and theme.negative)
            frames.append(Frame(_EXIST, roles, there_negated, x, text))
        bound = lo
        for n, i in enumerate(order):
            group, passive = preds[i]
            nxt = order[n + 1] if n + 1 < len(order) else hi
            t = toks[i]
            prev = self.prev_index(toks, i, lo)
            parent = next((f for f in reversed(frames) if f.at < i and f.group is not _EXIST), None)
            infinitive = prev >= lo and toks[prev].text == "to"
            ing = t.text.split()[0].endswith("ing")
            gerund_prep = ing and prev >= lo and toks[prev].text in _GERUND_PREPOSITIONS
            gerund = ing and parent is not None and prev == parent.at
            nested = parent is not None and (infinitive or gerund or gerund_prep)
            if nested and parent is not None:
                cue_from = parent.at + 1
            elif n == 0 and before:
                cue_from = before[-1].start
            else:
                cue_from = bound
            cues = sum(1 for j in range(cue_from, i) if toks[j].stem in _NEG_CUES)
            negated: bool | None
            if nested and parent is not None and (infinitive or gerund):
                if parent.group.control and parent.passive:
                    subj = parent.roles.get("patient", UNKNOWN)
                elif parent.group.control and parent.roles.get("patient"):
                    subj = parent.roles["patient"]
                else:
                    subj = parent.roles.get("agent") or parent.roles.get("theme") or UNKNOWN
                    if not self._animate(subj):
                        subj = UNKNOWN
                own_cue = bool(cues % 2)
                if parent.negated is None:
                    negated = None
                elif parent.group.stops and gerund:  # "stopped following": no longer following
                    negated = own_cue ^ (not parent.negated)
                elif not parent.group.control:  # "did not want to follow"
                    negated = own_cue ^ parent.negated
                else:  # "asked me to come back": whether I came back is not said
                    negated = own_cue
            elif nested and parent is not None:  # "for following", "without stopping"
                subj = parent.roles.get("agent") or clause_subject or UNKNOWN
                negated = bool(cues % 2)
            else:
                parent = None
                own = [np for np in nps if bound <= np.start and np.at < i]
                if n > 0 and own:
                    subj, subj_negative = own[-1].head, own[-1].negative
                elif infinitive or gerund_prep:
                    subj = clause_subject if clause_subject and self._animate(clause_subject) else UNKNOWN
                    subj_negative = False
                else:
                    subj, subj_negative = clause_subject or UNKNOWN, subject_negative and n == 0
                negated = bool(cues % 2) ^ subj_negative
            if negated is not None and t.stem in group.opposite:
                negated = not negated
            # Participants after the word, up to the next predicate.
            roles = {}
            patient: _NP | None = None
            cursor = i + 1
            after = [np for np in nps if i < np.at < nxt]
            for np in after:
                preps = [toks[j].text for j in range(cursor, np.start)]
                cursor = np.end
                role = next((self.w.prepositions[p] for p in reversed(preps) if p in self.w.prepositions), "")
                if role == "of":
                    role = (
                        "patient"
                        if group.kind == "event" and patient is None and "patient" not in roles
                        else "other"
                    )
                if role == "agent" and not passive:
                    role = "where"
                if not role:
                    if patient is None:
                        patient = np
                        continue
                    role = "other"
                if role == "patient":
                    patient = np
                    continue
                if role != "other":
                    roles[role] = f"{roles[role]}|{np.head}" if role in roles else np.head
            if patient is not None and patient.negative and negated is not None:
                negated = not negated
            if group.kind == "state":
                if self.copula_before(toks, i, lo):
                    roles["theme"] = subj
                elif patient is not None and patient.start == i + 1:
                    roles["theme"], patient = patient.head, None
                if patient is not None and group.symmetric:
                    roles.setdefault("where", patient.head)
            elif passive:
                roles["patient"] = subj
            else:
                roles["agent"] = subj
                if patient is not None:
                    roles["patient"] = patient.head
                elif group.ergative:
                    roles["patient"] = roles.pop("agent")
            frames.append(Frame(group, roles, negated, i, text, passive, parent, named))
            bound = max(i + 1, max((np.end for np in after), default=i + 1))
        for i in wheres:  # "I had to be at the sink": where the subject was
            after = [np for np in nps if np.at > i + 1]
            if after:
                cues = sum(1 for j in range(lo, i) if toks[j].stem in _NEG_CUES)
                roles = {"theme": clause_subject or UNKNOWN, "where": after[0].head}
                frames.append(Frame(_AT, roles, bool(cues % 2), i, text))
        reading.frames.extend(frames)
        return clause_subject, named

    def _animate(self, entity: str) -> bool:
        return entity in (ROBOT, YOU, "person") or entity.rstrip("0123456789") in self.w.persons
