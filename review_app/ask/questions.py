"""Question understanding: the whole question, and the names in it.

:func:`parse_question` recognizes a question's event and the asker's role
(:mod:`review_app.ask.classifiers`), resolves its time expression
(:mod:`review_app.ask.time_expressions`), finds object, place, hand and action
words, and turns a request for narration in words ("briefly, what did you do
with the cereal?") into verbalization levels. Nothing here reads the memory.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

from review_app.errors import UnknownNameError
from review_app.world import default_phrases

from .classifiers import event_classifier, kind_of_label, role_classifier
from .time_expressions import TimeWindow, resolve_time

__all__ = [
    "ROLES",
    "Anchor",
    "LevelChoice",
    "Lexicon",
    "ParsedQuestion",
    "narration_levels",
    "parse_question",
]

ROLES = ("therapist", "technician", "resident", "familiar")

#: Below this probability the event classifier's best label is not trusted:
#: the question is treated as outside what the robot knows.
MIN_EVENT_CONFIDENCE = 0.2


# ---------------------------------------------------------------------------
# Names: objects, places, hands, actions
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Lexicon:
    """Words that name things the robot knows, each mapped to canonical names."""

    #: phrase -> object names it may mean ("cup" -> greencup, redcup).
    objects: dict[str, tuple[str, ...]] = field(default_factory=dict)
    #: phrase -> facility name ("control table" -> controltable).
    places: dict[str, str] = field(default_factory=dict)
    #: verb -> action name ("picked" -> grasp).
    verbs: dict[str, str] = field(default_factory=dict)

    @staticmethod
    def build(
        objects: Mapping[str, tuple[str, str]],
        places: Mapping[str, Sequence[str]] | Sequence[str],
        verbs: Mapping[str, Sequence[str]],
        *,
        object_phrases: Mapping[str, Sequence[str]] | None = None,
    ) -> Lexicon:
        """Build from {object name: (kind, characteristic)}, the places and {action: verbs}.

        Args:
            objects: each object's kind and characteristic ("cup", "green").
            places: facility name -> the phrases people say for it, strongest first (a
                kitchen's :meth:`~review_app.world.KitchenNames.spoken`); or just facility
                names, said as their words (:func:`~review_app.world.default_phrases`).
                A phrase two places share goes to the one it is stronger for.
            verbs: action -> its words.
            object_phrases: more phrases for objects (a kitchen's names), beside their
                ids' words, kinds and characteristics.
        """
        obj: dict[str, list[str]] = {}

        def add(phrase: str, name: str) -> None:
            phrase = " ".join(phrase.lower().split())
            if phrase and name not in obj.setdefault(phrase, []):
                obj[phrase].append(name)

        for name, (kind, characteristic) in objects.items():
            add(name, name)
            for phrase in (*(object_phrases or {}).get(name, ()), *default_phrases(name)):
                add(phrase, name)
            if kind:
                add(kind, name)
                for word in characteristic.split():
                    add(f"{word} {kind}", name)
                if characteristic:
                    add(f"{characteristic} {kind}", name)
        spoken = places if isinstance(places, Mapping) else {name: default_phrases(name) for name in places}
        place: dict[str, str] = {}
        strength: dict[str, int] = {}
        for name, phrases in spoken.items():
            for rank, phrase in enumerate(dict.fromkeys((name.lower(), *phrases))):
                phrase = " ".join(phrase.lower().split())
                if phrase and strength.get(phrase, rank) >= rank:  # equally strong: the later place, as ever
                    place[phrase], strength[phrase] = name, rank
        verb = {}
        for action, vs in verbs.items():
            for v in vs:
                v = v.lower()
                verb[v] = action
                if " " not in v and "-" not in v and not v.endswith(("ed", "ing")):
                    stem = v[:-1] if v.endswith("e") and len(v) > 3 else v
                    verb[stem + "ing"] = action
                    if re.search(r"[^aeiou][aeiou][ptgbrnm]$", v):  # "stirring", "grabbing"
                        verb[v + v[-1] + "ing"] = action
        verb.update(
            {"pick up": "grasp", "picked up": "grasp", "put down": "put-down", "set down": "put-down"}
        )
        return Lexicon({k: tuple(v) for k, v in obj.items()}, place, verb)

    @staticmethod
    def _find(text: str, phrases: list[str]) -> list[tuple[int, str]]:
        """Non-overlapping matches, longest phrase first, as (position, phrase)."""
        s = " " + re.sub(r"[^\w\- ]+", " ", text.lower().replace("'s", "")) + " "
        taken = [False] * len(s)
        found: list[tuple[int, str]] = []
        for phrase in sorted(phrases, key=len, reverse=True):
            for m in re.finditer(rf"(?<=[ ]){re.escape(phrase)}s?(?=[ ])", s):
                if not any(taken[m.start() : m.end()]):
                    found.append((m.start(), phrase))
                    for i in range(m.start(), m.end()):
                        taken[i] = True
        return sorted(found)

    def objects_in(self, text: str) -> tuple[tuple[str, ...], ...]:
        """Object mentions in order; each is the tuple of names the words may mean."""
        phrases = [p for p in self.objects if p not in self.places]
        return tuple(self.objects[p] for _, p in self._find(text, phrases))

    def places_in(self, text: str) -> tuple[str, ...]:
        return tuple(dict.fromkeys(self.places[p] for _, p in self._find(text, list(self.places))))

    def actions_in(self, text: str) -> tuple[str, ...]:
        s = re.sub(r"\bleft hand\b|\bright hand\b|\bto the (left|right)\b", " ", text.lower())
        return tuple(self.verbs[p] for _, p in self._find(s, list(self.verbs)))


def hands_in(text: str) -> tuple[str, ...]:
    s = text.lower()
    return tuple(h for h in ("left", "right") if re.search(rf"\b{h} (hand|arm|gripper)\b", s))


# ---------------------------------------------------------------------------
# Requests for narration in words
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class LevelChoice:
    """Verbalization levels (E, A, S) chosen from a request's words, and why."""

    semantic: int
    abstraction: int
    specificity: int
    #: One phrase per level saying which words set it ("'briefly' -> specificity 1").
    reasons: tuple[str, ...]


def narration_levels(text: str) -> LevelChoice:
    """Choose semantic level, abstraction and specificity from a request's words.

    Semantic 1 (task) for summaries, 2 (actions) for what was done, 3 (primitive
    motions) for how a hand or the base moved. Abstraction 1 for coordinates or
    exact positions, 3 for rough descriptions, else 2. Specificity 1 for brief
    requests, 3 for detailed ones, else 2.
    """
    # a level word said not to be wanted is no cue: "not the exact spot", "without coordinates"
    s = _NEGATED_CUE.sub(" ", re.sub(r"[^\w ]+", " ", text.lower()))
    reasons: list[str] = []

    def hit(pattern: str) -> str | None:
        m = re.search(pattern, s)
        return m.group(0) if m else None

    if w := hit(
        r"\bsumm?ari[sz]e\w*|\boverview\b|\bstory\b|\bmy day\b|\bsummary\b|\bbig picture\b|\bgist\b|"
        r"\bin a nutshell\b|\bhigh level\b|\bmain points\b|\boutline\b|\bhighlights\b|\bkey events\b|"
        r"\btasks? level\b|\blevel of (the |my )?tasks?\b|\bin (one|a single|a) sentence\b|\bin (a )?few words\b"
    ):
        semantic = 1
    elif w := hit(
        r"\bhow (did )?you moved?\b|\bmov(ed|ing) your\b|\bmotions?\b|\bhand\b|\barm\b|\bbase\b|\bplatform\b|"
        r"\bwhere you went\b|\bmoves\b|\bmovements?\b|\bblow by blow\b|\bevery (single )?move\b|"
        r"\blevel of (the )?(motions?|movements?)\b"
    ):
        semantic = 3
    else:
        w = hit(r"\bwhat (did|have) you (do|done)\b|\bsteps?\b|\bactions?\b|\bwhat you did\b")
        semantic = 2
    semantic_cue = w
    reasons.append("")

    if w := hit(
        r"\bcoordinates?\b|\bexact(ly)?\b|\bprecise(ly)?\b|\bin (milli|centi)?met\w+|\bxyz\b|\bx y z\b|\bx and y\b"
    ):
        abstraction = 1
    elif w := hit(r"\blandmarks?\b"):
        abstraction = 2  # "near the landmarks": places, however it is worded around them
    elif w := hit(r"\brough(ly)?\b|\bgeneral(ly)?\b|\bvaguely\b|\b(?<!facing )(?<!heading )directions?\b"):
        abstraction = 3
    else:
        abstraction = 2
    reasons.append(f"'{w}' -> abstraction {abstraction}" if w else "no cue -> abstraction 2 (places)")

    if w := hit(
        r"\bbrief(ly)?\b|\bshort\b|\bquick(ly)?\b|\bsumm?ar\w+|\boverview\b|\bin a nutshell\b|\bgist\b|"
        r"\bconcise(ly)?\b|\bsuccinct(ly)?\b|\bhighlights\b|\bin (one|a single|a) sentence\b|\bin (a )?few words\b|"
        r"\bonly (say|tell|give|mention|state)\b|\bnothing (but|except)\b"
    ):
        specificity = 1
    elif w := hit(
        r"\bin detail\b|\bdetail(s|ed)?\b|\beverything\b|\bstep by step\b|\bprecise(ly)?\b|\bexact(ly)?\b|"
        r"\bblow by blow\b|\bevery single\b|\bspecific(ally)?\b|\bas (detailed|much detail) as\b"
    ):
        specificity = 3
    else:
        specificity = 2
    reasons.append(f"'{w}' -> specificity {specificity}" if w else "no cue -> specificity 2")
    generic = semantic_cue is None or re.fullmatch(
        r"what (did|have) you (do|done)|what you did", semantic_cue
    )
    if generic and abstraction == 1 and specificity == 3:
        # "in full detail, with coordinates": positions in full detail are the movements themselves
        semantic = 3
        reasons[0] = "coordinates in full detail -> semantic level 3 (movements)"
    else:
        reasons[0] = (
            f"'{semantic_cue}' -> semantic level {semantic}"
            if semantic_cue
            else "no cue -> semantic level 2 (actions)"
        )
    return LevelChoice(semantic, abstraction, specificity, tuple(reasons))


#: A level word after "not", "no", "without" ... ("not the exact spot"): the asker does not want it.
_NEGATED_CUE = re.compile(
    r"\b(?:not|no|without|nor|never|don t need|don t want|rather than|instead of)"
    r"(?: (?:the|any|an?|too|so|very|in|with|all|those|that|much))* "
    r"(?:exact\w*|precise\w*|coordinates?|detail\w*|rough\w*|brief\w*|short|summar\w*|overview|"
    r"steps?|actions?|motions?|movements?|millimet\w+)\b"
)


# ---------------------------------------------------------------------------
# The whole question
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class Anchor:
    """ "before/after <action> the <object>": a time relative to an earlier step."""

    relation: str  # "before" or "after"
    action: str  # action name, "" if only an object was named
    objects: tuple[str, ...]


@dataclass(frozen=True)
class ParsedQuestion:
    """Everything question understanding found in one question."""

    text: str
    #: Event label (a causal-log pattern, "action", "fact.*", "where", "narrate", "unknown").
    event: str
    event_confidence: float
    #: "why", "fact", "narrate", "where" or "unknown".
    kind: str
    role: str
    role_confidence: float
    #: True when the role came from the caller, not the classifier.
    role_given: bool
    window: TimeWindow | None
    #: Object mentions, each the names the words may mean.
    objects: tuple[tuple[str, ...], ...]
    places: tuple[str, ...]
    hands: tuple[str, ...]
    actions: tuple[str, ...]
    #: "first" or "last" when asked ("when did you first ..."), else "".
    order: str
    #: "success", "failure" or "" for how-often questions.
    outcome: str
    #: "see" when the question is about seeing/noticing an object, else "".
    perceive: str
    anchor: Anchor | None


def parse_question(
    text: str,
    *,
    at: float,
    tz: str = "UTC",
    role: str = "auto",
    lexicon: Lexicon | None = None,
) -> ParsedQuestion:
    """Recognize the event and role of ``text`` and find its times and names."""
    if role != "auto" and role not in ROLES:
        raise UnknownNameError("role", role, ("auto", *ROLES))
    lexicon = lexicon or Lexicon()
    event, p_event = event_classifier().predict(text)
    if p_event < MIN_EVENT_CONFIDENCE:
        event = "unknown"
    if role == "auto":
        role, p_role, given = (*role_classifier().predict(text), False)
    else:
        p_role, given = 1.0, True
    s = text.lower()
    order = "first" if re.search(r"\bfirst\b|\bearliest\b", s) else ""
    if re.search(r"\blast\b(?! (night|week|hour|minute|day))|\blatest\b|\bmost recent", s):
        order = "last"
    outcome = ""
    if re.search(r"\bfail\w*|\bunsuccessful|\bretr(y|ies)", s):
        outcome = "failure"
    elif re.search(r"\bsucce\w*|\bsuccessful", s):
        outcome = "success"
    perceive = "see" if re.search(r"\b(see|saw|seen|notice\w*|spot\w*|observe\w*)\b", s) else ""
    anchor = None
    if m := re.search(r"\b(before|after)\b(.+)$", s):
        rest = m.group(2)
        if not re.match(r"\s*(noon|lunch)\b", rest):
            acts = lexicon.actions_in(rest)
            objs = lexicon.objects_in(rest)
            if acts or objs:
                anchor = Anchor(m.group(1), acts[0] if acts else "", objs[0] if objs else ())
    head = s[: m.start()] if m and anchor else s
    # "how long did it take", "it took me": not the action take (grasp).
    head = re.sub(
        r"\b(did|does|will|would|should) (it|that|this) take\b|\btake (you|me)\b|\b(it|that) took\b|"
        r"\b(did|do|does) (you|i) take to\b",
        " ",
        head,
    )
    # "how long did the whole day take": no grasp; the words between stay ("did the grasp take": a grasp)
    head = re.sub(r"\b((?:did|does|will|would) (?:the|your|my|all the) (?:\w+ ){0,3}?)take\b", r"\1", head)
    return ParsedQuestion(
        text=text,
        event=event,
        event_confidence=p_event,
        kind=kind_of_label(event),
        role=role,
        role_confidence=p_role,
        role_given=given,
        window=resolve_time(text, at=at, tz=tz),
        objects=lexicon.objects_in(head),
        places=lexicon.places_in(head),
        hands=hands_in(text),
        actions=lexicon.actions_in(head),
        order=order,
        outcome=outcome,
        perceive=perceive,
        anchor=anchor,
    )
