"""A question as a typed memory query: :func:`understand`.

Rules over the question's words (no trained model): the kind of question
(describe a period, first/last, where an object is, where the robot was,
count, rank, duration, before/after an event, what went wrong, why a step
failed, yes/no, a narration request), the things it names (through the
kitchens' display and spoken names, with the spaces people put in or leave
out of a name and small misspellings), the time window
(:func:`~review_app.ask.time_expressions.resolve_time`), the unit counted
(task, step, visit, grasp) and a confidence. A question none of the rules
fits gives None and the intent classifiers take over.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass

from .questions import Lexicon
from .time_expressions import TimeWindow, normalize_time_words, resolve_time
from .wording import load_wording, mend_calendar_slips, question_start, reword, slip_of

__all__ = ["Mention", "MemoryQuery", "find_mentions", "reworded", "understand"]

#: Kinds a :class:`MemoryQuery` can have.
KINDS = (
    "describe", "first", "last", "where_object", "where_robot", "count", "rank", "duration",
    "before", "after", "failure", "why_failure", "yesno", "narrate", "at_time", "what",
)  # fmt: skip


@dataclass(frozen=True)
class Mention:
    """Words of the question that name a thing: an object (several names it may mean) or a place."""

    phrase: str
    kind: str  # "object" or "place"
    names: tuple[str, ...]
    start: int  # word index
    end: int
    #: 1.0 for a name as known; below for a misspelling matched by similarity.
    score: float = 1.0


@dataclass(frozen=True)
class MemoryQuery:
    """What a question asks of the memory."""

    text: str
    kind: str
    #: What is counted or ranked: "task", "step", "visit", "grasp", "object", "place" or "".
    unit: str
    #: The domain action the question names ("open", "wipe"), else "".
    action: str
    objects: tuple[tuple[str, ...], ...]
    places: tuple[str, ...]
    window: TimeWindow | None
    #: "before" or "after" for a yes/no question about an order ("did you open it before you ..."), else "".
    relation: str = ""
    #: For before/after: the named event's action, objects and places.
    event_action: str = ""
    #: "failure" when the named event is a failed step ("before you missed the cup"), else "".
    event_outcome: str = ""
    event_objects: tuple[tuple[str, ...], ...] = ()
    event_places: tuple[str, ...] = ()
    #: The activity a duration or yes/no question is about ("follow", "abort"), else "".
    activity: str = ""
    #: "failure" when the question is about something failing, missing or going wrong, else "".
    outcome: str = ""
    #: How sure the parser is that it read the question right (0..1).
    confidence: float = 1.0
    #: Words in a slot that needs a name and that name nothing known ("the gizmo").
    unknown: tuple[str, ...] = ()
    #: The words that chose the kind.
    cue: str = ""
    #: The question's words as the parser read them (lower case, synonyms and slips replaced).
    words: str = ""
    #: "ok" when a failure question asks whether all went well ("did everything go smoothly?"), else "".
    polarity: str = ""
    #: The question proper: :attr:`words` after a leading time phrase or polite opener ("why you stopped").
    core: str = ""

    @property
    def object_names(self) -> tuple[str, ...]:
        return tuple(dict.fromkeys(n for names in self.objects for n in names))


# --------------------------------------------------------------------------- names


def _words(text: str) -> list[str]:
    text = re.sub(r"\b(where|what|who|how|when|it|that|there|here)['’]s\b", r"\1 is", text.lower())
    words = re.sub(r"[^\w\- ]+", " ", text.replace("'s ", " ")).split()
    return [w for w in words if w.strip("-")]  # "Monday - how many": the dash is no word


def _keys(lexicon: Lexicon) -> dict[str, tuple[str, tuple[str, ...]]]:
    """Phrase (and the phrase without spaces) -> (kind, names); places win a tie."""
    out: dict[str, tuple[str, tuple[str, ...]]] = {}
    for phrase, names in lexicon.objects.items():
        for key in (phrase, phrase.replace(" ", "")):
            out.setdefault(key, ("object", names))
    for phrase, place in lexicon.places.items():
        for key in (phrase, phrase.replace(" ", "")):
            out[key] = ("place", (place,))
    return out


_KEYS: dict[int, dict[str, tuple[str, tuple[str, ...]]]] = {}
_PROTECTED: dict[int, frozenset[str]] = {}


def _protected(lexicon: Lexicon) -> frozenset[str]:
    """Words the lexicon knows (names, verbs): never read as a slip of a question word."""
    out = _PROTECTED.get(id(lexicon))
    if out is None:
        phrases = (*lexicon.objects, *lexicon.places, *lexicon.verbs)
        out = _PROTECTED.setdefault(id(lexicon), frozenset(w for p in phrases for w in p.split()))
    return out


_STOP = frozenset(
    "the a an my your you i me it this that of on at in to from with for and or did do was were "
    "is are be been any some what which where when how why".split()
)


def find_mentions(text: str, lexicon: Lexicon) -> list[Mention]:
    """Objects and places named in ``text``, longest phrase first, in order.

    A phrase matches as known, without its spaces ("cup board" is the cupboard,
    "porridge bowl" the porridgebowl), without a plural s, or, for a word of five
    letters or more after "the", by similarity (a misspelling, "fridgee").
    """
    keys = _KEYS.get(id(lexicon))
    if keys is None:
        keys = _KEYS.setdefault(id(lexicon), _keys(lexicon))
    words = _words(text)
    taken = [False] * len(words)
    found: list[Mention] = []
    for n in (4, 3, 2, 1):
        for i in range(len(words) - n + 1):
            if any(taken[i : i + n]):
                continue
            gram = words[i : i + n]
            if gram[0] in _STOP or gram[-1] in _STOP:
                continue
            phrase = " ".join(gram)
            hit = None
            for key in (phrase, phrase.replace(" ", ""), phrase[:-1] if phrase.endswith("s") else ""):
                if key and key in keys:
                    hit = keys[key]
                    break
            if hit is None:
                continue
            found.append(Mention(phrase, hit[0], hit[1], i, i + n))
            for j in range(i, i + n):
                taken[j] = True
    for i, w in enumerate(words):  # misspellings: "the fridgee", "the spunge"
        if taken[i] or len(w) < 5 or i == 0 or words[i - 1] != "the":
            continue
        single = [k for k in keys if " " not in k]
        close = difflib.get_close_matches(w, single, n=1, cutoff=0.85)
        if not close and (slip := slip_of(w, (k for k in single if len(k) >= 5), single)):
            close = [slip]  # a typing slip: letters swapped ("frigde"), a vowel for another ("cerial")
        if close:
            kind, names = keys[close[0]]
            found.append(Mention(w, kind, names, i, i + 1, score=0.8))
            taken[i] = True
    return sorted(found, key=lambda m: m.start)


def _unknown_names(text: str, mentions: list[Mention], lexicon: Lexicon | None = None) -> tuple[str, ...]:
    """Words after "the" that name nothing known ("the gizmo"), leaving out time and question words
    and the domain's verb forms ("the pouring", "the follow")."""
    words = _words(text)
    named = {j for m in mentions for j in range(m.start, m.end)}
    out = []
    for i, w in enumerate(words[:-1]):
        if w != "the" or i + 1 in named:
            continue
        nxt = words[i + 1]
        if nxt in _NOT_NAMES or nxt.isdigit() or nxt in _STOP or re.fullmatch(r"\d+(st|nd|rd|th)", nxt):
            continue
        if lexicon is not None and (nxt in lexicon.verbs or _verb(nxt, lexicon)):
            continue
        out.append(nxt)
    return tuple(out)


_NOT_NAMES = frozenset(
    "first last final next day morning afternoon evening night week moment time way most therapist "
    "following alarm path battery robot kitchen world same other previous whole end start beginning "
    "thing things place spot object objects step steps task tasks action actions one ones number count "
    "total general big nearby exact precise area jobs job chores chore errands trips trip visits visit "
    "times grasps grasp items item stuff work day days shift failed missed unsuccessful successful second "
    "very only first second third fourth fifth sixth seventh eighth ninth tenth eleventh twelfth "
    "follow person therapist patient resident user alarm session job whole rest kitchen loft "
    "destination location landmark landmarks motion motions direction directions batteries charge entire "
    "memory history full complete".split()
)


# --------------------------------------------------------------------------- kinds

_YESNO = r"^(did|was|were|have|has|had|do|does|is|are|could|can)\b"
_GRASP_WORDS = r"\b(grasp\w*|grab\w*|pick\w*|picked|grip\w*|hold\w*|held|handle\w*|lift\w*)\b"
_VISIT_WORDS = (
    r"\b(visit\w*|trips?|go|went|gone|been|drive|drove|move[sd]?|travel\w*|arriv\w*|head\w*|"
    r"stop(ped|s)? (at|by)|come|came|reach\w*|return\w*|got to|get to|navigat\w*|journeys?)\b"
)
_TASK_WORDS = r"\b(tasks?|jobs?|chores?|errands?|assignments?)\b"
_FAIL_WORDS = r"\b(fail\w*|miss\w*|wrong|problems?|trouble|errors?|unsuccessful\w*|go wrong)\b"
#: A question whether all went well: a failure question whose "yes" means nothing went wrong.
_ALL_WELL = (
    r"\b(did|has|have) (everything|it all|all|things|your work|the work|the day)( \w+)? (go|gone|went|run|work) "
    r"(ok|okay|well|smoothly|fine|alright|all right|right|to plan|as planned|according to plan|without (a )?hitch)\b|"
    r"\b(trouble|problem|error|issue|failure|hassle)[ -]free\b|\bflawless\w*\b|\bwithout (any )?(problems?|issues?|"
    r"errors?|failures?|trouble|hiccups?|mistakes?)\b|\bwas (everything|it all|all) (ok|okay|fine|alright|good)\b"
)
_LEVEL_CUES = (
    r"\boverview\b|\bstep by step\b|\bin (full |great |every |as much )?detail\b|"
    r"\bdetailed\b|\bprecise(ly)?\b|\bexact(ly)?\b|\brough(ly)?\b|\bcoordinates?\b|\bbrief(ly)?\b|"
    r"\bin general\b|\bvaguely\b|\bbig picture\b|\bgist\b|\bin a nutshell\b|\bkeep it short\b|"
    r"\bblow by blow\b|\bblow-by-blow\b|\bmovements?\b|\bxyz\b|^(narrate|recount|retell)\b|"
    r"\bconcise(ly)?\b|\bsuccinct(ly)?\b|\bmotions?\b|"
    r"\bhighlights\b|\bin (one|a single|a) sentence\b|\bin (a )?few words\b|\blevel of\b|\btask level\b"
)


#: Words after which a verb's form is a noun ("the place", "your shift").
_DETERMINERS = frozenset(
    "the a an this that which what first last final most every each your my favourite same other many few "
    "several all different distinct".split()
)


def _action(text: str, lexicon: Lexicon, mentions: list[Mention]) -> str:
    """The first domain action the words name, outside the names ("place setting" is no verb)."""
    words = _words(text)
    named = {j for m in mentions for j in range(m.start, m.end)}
    nouns = load_wording().noun_senses
    rest = " ".join(
        "_"
        if j in named
        or (w in nouns and j and words[j - 1] in _DETERMINERS)
        or (w in ("get", "got", "gets", "getting") and words[j + 1 : j + 2] and words[j + 1] in lexicon.verbs)
        else w
        for j, w in enumerate(words)
    )  # "the first place you went to": a noun, not the verb place; "did the fridge get opened": opened
    rest = re.sub(
        r"\bhow come\b|\b(did|does|will|would) (it|that|this) take\b|"
        r"(?<=\bdid the )(\w+ ){0,3}?take\b|(?<=\bdid your )(\w+ ){0,3}?take\b|\b(did|do|does) (you|i) take to\b|"
        r"\btake (you|me)\b|\b(it|that) took\b|"
        r"\b(?<=steps )(did you |you )?take\b|\b(?<=actions )(did you |you )?take\b|\b(go|goes|went|gone|going) wrong\b",
        "_",
        rest,
    )
    acts = lexicon.actions_in(rest)
    return acts[0] if acts else ""


def _verb(word: str, lexicon: Lexicon) -> str:
    """The action a verb form names, trying its stems ("stirring" -> stir, "wiping" -> wipe)."""
    stems = [word]
    for suffix in ("ing", "ed", "s"):
        if word.endswith(suffix) and len(word) > len(suffix) + 2:
            base = word[: -len(suffix)]
            stems += [base, base + "e"]
            if len(base) > 2 and base[-1] == base[-2]:
                stems.append(base[:-1])
    return next((lexicon.verbs[w] for w in stems if w in lexicon.verbs), "")


def _event_clause(s: str) -> tuple[str, str] | None:
    """("before"|"after", the words naming the event) of a sequence question."""
    patterns = (
        r"\b(?:just|right|immediately|directly)? ?(before|after) (?:you|i|it|the robot) (.+)$",
        r"\b(?:came|happened|was) (?:just |right |immediately |directly )?(before|after) (?:you |it |the robot )?(.+)$",
        r"\bnext (?:step|thing|action) (after) (?:you |it |the robot )?(.+)$",
        r"\b(after) (?:(?:you|it|the robot) (?:had )?)?(.+?),? what did you do(?: next)?\b",
        r"\bonce (?:you|it|the robot) had (.+?),? what (?:did you do|came) next\b",
        r"\bwhen (?:you|it|the robot) had (.+?),? what did you do next\b",
        r"\b(before|after) (grasping|picking|putting|pouring|wiping|stirring|opening|closing|moving)\b(.*)$",
        # an event named by a noun: "after your grasp of the cloth", "before the failed grasp"
        r"\b(?:just |right |immediately |directly |straight )?(before|after) (?:your|my|the) "
        r"(?!(?:day|days|morning|afternoon|evening|night|noon|lunch|start|beginning|end|week|\w+day)\b|\d)(.+)$",
    )
    for k, p in enumerate(patterns):
        if m := re.search(p, s):
            if k in (4, 5):
                return "after", m.group(1)
            if k == 6:
                return m.group(1), m.group(2) + m.group(3)
            return m.group(1), m.group(2)
    if re.search(r"\bwhat did you do next\b|\bwhat came next\b", s):
        return "after", s
    return None


#: A word of a day phrase ("your", "the day before yesterday", "Tuesday", "the 4th of April").
_DAY_WORD = (
    r"(?:on|the|your|my|this|that|day|days|before|after|yesterday|today|tonight|morning|afternoon|"
    r"evening|night|week|ago|back|last|\w+day|\d+\w*|jan\w*|feb\w*|mar\w*|apr\w*|may|jun\w*|jul\w*|"
    r"aug\w*|sep\w*|oct\w*|nov\w*|dec\w*|mon|tues?|weds?|thu\w*|fri|sat|sun|two|three|four|five|"
    r"six|seven|start|beginning|of|at|in|earlier|so far)"
)


#: A word of a day or clock phrase: a leading one ("On Thursday around 10 01 am, where ...") is skipped.
_TIME_TOKEN = (
    rf"(?:{_DAY_WORD}|am|pm|noon|midnight|lunch|around|about|o|clock|quarter|half|past|to|a|an|and|"
    r"later|so|far|ago|hours?|minutes?|[\d:\-]+|one|eight|nine|ten|eleven|twelve|twenty|thirty|forty|fifty)"
)


#: Level cues that only ask for a short answer ("briefly"): with "tell me about" a summary.
_BRIEF = r"brief(ly)?|concise(ly)?|succinct(ly)?|in a nutshell|keep it short|in (a )?few words|gist"
#: Words asking to be told about a period
#: ("briefly, what did you do with the cereal" stays a narration request: its levels chosen).
_TOLD = r"\btell me (\w+ )?about\b|\brecap\b|^summ?ari[sz]e\b"

#: "take" as the time something took, not a grasp: "how long did the work take (from start to finish)".
_TAKE_AS_LAST = (
    r"\b(take|took|taken)\b(?! (the|a|an|your|my|it|them|up|out|off|hold|\w+ (from|off|out of)\b))"
)


def _kind(s: str, has_point: bool, has_day: bool = False) -> tuple[str, str]:
    """(kind, cue) from the question's words, or ("", "") when no rule fits."""

    def hit(p: str) -> str:
        m = re.search(p, s)
        return m.group(0) if m else ""

    if (w := hit(r"^(why|how come|what (made|caused|led to)|explain)\b")) and re.search(
        r"\b(fail\w*|miss\w*|second (try|attempt|go|time)|retr(y|ied|ies)|again|twice|not work|didn t work|"
        r"go wrong|went wrong|unsuccessful\w*)\b|\b(didn t|did not|wasn t|was not|couldn t|could not) .*\b(work|"
        r"succeed\w*|hold|manage)\b",
        s,
    ):
        return "why_failure", w
    if (
        (w := hit(r"^(why|how come)\b"))
        and re.search(
            r"\b(couldn t|could not|wasn t|was not|weren t|didn t|did not|not manage\w*|unable|can t|cannot)\b",
            s,
        )
        and re.search(_GRASP_WORDS, s)
    ):
        return (
            "why_failure",
            w,
        )  # "why couldn't you pick up the red cup": the failed grasp, not why it grasped
    if w := hit(r"^(why|how come|what (made|caused|led)( to)?)\b|\bwhat for\b|\bfor what reason\b"):
        return "why", w
    if w := hit(r"\bwhat did you \w+ (the )?[\w ]+ for\b|^what (was|is) (\w+ing) [\w ]+ for$"):
        return "why", w
    if w := hit(
        r"^where( \w+){0,4}? (were you|was the robot|did you stand|have you been)\b|"
        r"^(at |in |near |by )?(which|what) (place|spot|location|facility|part of the kitchen|area|station)"
        r"( \w+){0,2}? (were you|was the robot)\b|"
        r"^where (was|were) (your|the robot s|the) (base|platform|robot)\b|"
        r"^where did (you|the robot) (stand|stay|wait|park|be)\b|"
        r"\bwhere were you\b|\bwhere was the robot\b"
    ):
        return "where_robot", w
    # a yes/no question starts with an auxiliary (the leading "Tuesday:" is gone), "what did you" does not
    yesno = bool(re.match(_YESNO, s))
    if yesno and re.search(_GRASP_WORDS, s) and re.search(_FAIL_WORDS, s):
        return "yesno", "yes/no: " + hit(_FAIL_WORDS)
    if w := hit(_ALL_WELL):
        return "failure", w
    if (
        w := hit(
            r"\bwhat went wrong\b|\bwhich problems?\b|\bwhat (failed|problems?)\b|"
            r"\b(any|the|what|which) (failures?|problems?|errors?|issues?|mistakes?|hiccups?|glitches?|mishaps?|"
            r"troubles?|faults?)\b(?! (code|message|log|rate|number|type)s?\b)"
        )
    ) or (yesno and (w := hit(r"\b(anything|something) (go wrong|went wrong|gone wrong|fail\w*)\b"))):
        return "failure", w
    if w := hit(r"\bhow many (seconds|minutes|hours)\b|\bhow much\b.*\bspen[dt]\b"):
        return "duration", w
    if w := hit(r"\bhow (many|often)\b|\bnumber of\b|\bhow much\b(?! time)|^(count|total|tally)\b"):
        return "count", w
    if w := hit(
        r"\bmost (often|visited|used|frequent\w*|times)\b|\b(the )?most\b(?! recent)|\btop\b|\b(the )?(least|fewest|rarest)\b"
    ):
        if re.search(
            r"^(which|what|where|most|top)\b|\b(which|what) (\w+ )?(did|have|had) you\b|\bwhere (did|have) you\b",
            s,
        ):
            return "rank", w
    if w := hit(
        r"\bhow long\b|\bhow much time\b|\bfor how long\b|\bwhat was the duration\b|\btotal( \w+)? time\b|"
        r"\btime (did )?you spen[dt]\b|\b\w+ing time\b"
    ):
        return "duration", w
    # the step next to the event: "just before", "the step after", "what came after you ..."; "what did
    # you do after you grasped the cereal" without "just" or "next": the steps after it, the facts' what
    near = r"\b(just|right|immediately|directly|straight|next)\b|\b(the|a|one) (step|thing|action|move)\b"
    if _event_clause(s) is not None and not re.search(near, s) and re.search(r"\bwhat did you do\b", s):
        return "", ""
    if _event_clause(s) is not None and re.search(
        r"^(what|which|where|how|once|when|right|just|immediately|directly|straight|after|before)\b", s
    ):
        relation = _event_clause(s)
        assert relation is not None
        return relation[0], relation[0]
    if w := hit(
        r"^where (is|are|was|were|did you( last| first| most recently)? (leave|put|place|set|drop)|can i find|"
        r"would i find)\b(?! (you|your|my|i)\b)|"
        r"\bwhere the \w[\w ]* (is|are)\b|"
        r"\bwhere (you|i) (put|left|placed|set|dropped|stored|kept)\b"
    ):
        return "where_object", w
    if yesno:
        return "yesno", "yes/no"
    if re.match(r"when\b", s):
        return "when", "when"
    if w := hit(
        r"^(at |around |about |roughly )?(what|which) (time|hour)\b(?=.*\b(did|were|was) (you|i|the robot)\b)"
    ):
        return "when", w  # "at what time on Tuesday did you ...": a time phrase between

    if w := hit(
        r"\bfirst\b|\bearliest\b|\bhow did (you|(\w+ ){1,4}?)(start|begin)\b|\bto (start|begin) with\b"
    ):
        return "first", w
    if w := hit(
        r"\blast\b(?! (night|week|hour|minute|day|few))|\bfinal\b|\blatest\b|\bhow did (you|(\w+ ){1,4}?)(end|finish)\b"
    ):
        return "last", w
    if (w := hit(r"\bday[- ]by[- ]day\b|\b(each|every|per) day\b|\bday after day\b")) and not hit(
        r"^(narrate|recount|retell)\b"
    ):
        return "describe", w  # "an overview of the week, day by day": each day summed up
    if (w := hit(_LEVEL_CUES)) and re.fullmatch(_BRIEF, w) and (d := hit(_TOLD)):
        return "describe", d  # "tell me briefly about Monday": a short summary, no narration
    if w := hit(_LEVEL_CUES):
        return "narrate", w
    if has_point and (w := hit(r"^(what|which)\b")) and not re.search(r"\b(where|why|reason|purpose)\b", s):
        return "at_time", w  # "what was going on at 10:15": the step at that time
    described = hit(
        r"^describe\b|\bwhat did you do\b|\btell me about\b|\brundown\b|\bhow did (your|the) day go\b|"
        r"\bhow was your day\b|\bwhat have you (done|been doing)\b|\bwhat happened\b(?! at)|\brecap\b|"
        r"^summ?ari[sz]e\b|\bsumm?ary of\b|\bwhat you did\b|\bwhat were you (up to|doing)\b"
    )
    if re.search(r"\b(when|while) (you|it|the)\b", s):
        described = ""  # "what were you doing when the alarm went off": a moment, no day summary
    day_went = (
        hit(
            rf"^how (did |has |have |was )?({_DAY_WORD} |things |it |everything |stuff |work ){{1,5}}"
            r"(go|went|gone|turn(ed)? out)\b|"
            rf"^how (was|were)( {_DAY_WORD}){{1,5}}$|^what (was|were)( {_DAY_WORD}){{1,5}} like$|"
            rf"^what did( {_DAY_WORD}){{1,5}} look like$"
        )
        if has_day
        else ""
    )
    if w := described or day_went:
        if not has_point:
            return "describe", w
    return "", ""


def _unit(s: str, kind: str, action: str, mentions: list[Mention]) -> str:
    if kind == "rank":
        if re.search(
            r"^where\b|\b(place|spot|location|facility|where|destination|station)s?\b|" + _VISIT_WORDS, s
        ):
            return "place"
        return "object"
    if kind not in ("count", "yesno"):
        return ""
    if re.search(_TASK_WORDS, s):
        return "task"
    if re.search(r"\b(steps?|actions?)\b", s):
        return "step"
    places = [m for m in mentions if m.kind == "place"]
    if places and re.search(r"\b(visits?|trips?|journeys?)\b", s):
        return "visit"  # "how many visits did the island get": the noun says it, whatever the verb
    if (
        places
        and (re.search(_VISIT_WORDS, s) or re.search(r"\bwere you (at|in|by)\b", s))
        and action in ("", "move")
    ):
        return "visit"
    if action == "grasp" or re.search(_GRASP_WORDS, s):
        return "grasp"
    return "step"


def reworded(text: str, *, lexicon: Lexicon) -> str:
    """``text`` as the parser reads its words (lower case, no punctuation, slips and synonyms replaced)."""
    return " ".join(reword(_words(text), protected=_protected(lexicon), verbs=frozenset(lexicon.verbs)))


def understand(text: str, *, lexicon: Lexicon, at: float, tz: str = "UTC") -> MemoryQuery | None:
    """Read ``text`` as a :class:`MemoryQuery`, or None where no rule fits it.

    The words are first put in the parser's vocabulary (:func:`~review_app.ask.wording.reword`:
    contractions, typing slips of question words, synonyms from ``data/questions/wording.toml``);
    the kind is read from where the question proper starts, after a leading time phrase or a
    polite opener (:func:`~review_app.ask.wording.question_start`).
    """
    original = text
    words = reword(_words(text), protected=_protected(lexicon), verbs=frozenset(lexicon.verbs))
    text = " ".join(words)
    s = text
    window = resolve_time(mend_calendar_slips(original), at=at, tz=tz)
    start = question_start(
        words,
        is_time=lambda p: (
            bool(re.fullmatch(rf"(?:{_TIME_TOKEN} ?)+", normalize_time_words(p)))
            and resolve_time(p, at=at, tz=tz) is not None
        ),
    )
    core = " ".join(words[start:])
    if original.rstrip().endswith("?") and re.match(r"(you|any|anything|something|anyone) ", core):
        core = "did " + core  # "Any grasps fail on Tuesday?", "You went to the sink?": a yes/no question
    kind, cue = _kind(core, window is not None and window.point is not None, window is not None)
    if kind in ("", "where_robot", "describe") and (
        m := re.search(r"\b(when|while|as) (the |an )?alarm\w*\b", s)
    ):
        # "where were you when the alarm went off", "what were you doing when ...": at the alarm's time
        kind, cue = ("where_robot" if kind == "where_robot" else "at_time"), m.group(0)
    if not kind and (
        m := re.match(r"(what|which)( (objects?|things?|items?|stuff|places?))? (did|have|had) you \w+", core)
    ):
        # "what did you open on Tuesday", "which objects did you pick up": the steps of that action
        if _action(core, lexicon, find_mentions(core, lexicon)) not in ("", "move") and not re.search(
            r"\b(before|after|when|while|first|last|most|why)\b", core
        ):
            kind, cue = "what", m.group(0)
    if not kind:
        return None
    mentions = find_mentions(text, lexicon)
    head_mentions, event_mentions = mentions, []
    event_action = event_outcome = ""
    clause = _event_clause(s) if kind in ("before", "after", "yesno") else None
    if kind == "where_robot" and (m := re.search(r"\b(when|while|as) (?:you|i|the robot) (.+)$", s)):
        clause = (m.group(1), m.group(2))  # "where were you when you grasped the teapot"
    if clause is not None:
        offset = len(s[: s.rfind(clause[1])].split()) if clause[1] in s else 0
        event_mentions = [m for m in mentions if m.start >= offset]
        head_mentions = [m for m in mentions if m.start < offset]
        event_action = _action(clause[1], lexicon, find_mentions(clause[1], lexicon))
        event_outcome = "failure" if re.search(_FAIL_WORDS, clause[1]) else ""
    action = _action(text, lexicon, mentions)
    if kind == "duration" and action == "grasp" and re.search(_TAKE_AS_LAST, s):
        # "how long did the morning's work take": the time taken, no grasp
        action = _action(re.sub(_TAKE_AS_LAST, "", s), lexicon, mentions)
    if kind in ("first", "last") and not action:
        # "which place did you visit first", "your last stop": a move; "the last object you handled": a grasp
        if re.search(r"\b(place|spot|location|where|stop|destination)s?\b|" + _VISIT_WORDS, s):
            action = "move"
        elif re.search(_GRASP_WORDS, s):
            action = "grasp"
    if kind == "duration":
        action = next((a for w in s.split() if w.endswith("ing") and (a := _verb(w, lexicon))), action)
    activity = ""
    if re.search(r"\bfollow\w*\b", s):
        activity = "following"
    elif re.search(r"\babort\w*|\bcancel\w*|\bg(a|i)ve up\b|\babandon\w*", s):
        activity = "abort"
    elif re.search(r"\balarm\w*\b", s):
        activity = "alarm"
    objects = tuple(m.names for m in head_mentions if m.kind == "object")
    places = tuple(dict.fromkeys(m.names[0] for m in head_mentions if m.kind == "place"))
    confidence = min([1.0, *(m.score for m in mentions)])
    unknown = _unknown_names(text, mentions, lexicon)
    if unknown and kind in (
        "where_object", "why_failure", "yesno", "count", "before", "after", "when", "what", "duration",
        "where_robot", "first", "last", "rank",
    ):  # fmt: skip
        confidence = min(confidence, 0.3)
    return MemoryQuery(
        text=original,
        kind=kind,
        unit=_unit(s, kind, action, head_mentions),
        action=action,
        objects=objects,
        places=places,
        window=window,
        event_action=event_action,
        event_outcome=event_outcome,
        event_objects=tuple(m.names for m in event_mentions if m.kind == "object"),
        event_places=tuple(dict.fromkeys(m.names[0] for m in event_mentions if m.kind == "place")),
        activity=activity,
        outcome="failure" if re.search(_FAIL_WORDS, s) else "",
        confidence=confidence,
        unknown=unknown,
        cue=cue,
        words=text,
        polarity="ok" if kind == "failure" and re.search(_ALL_WELL, s) else "",
        core=core,
        relation=clause[0]
        if kind == "yesno" and clause is not None and clause[0] in ("before", "after")
        else "",
    )
