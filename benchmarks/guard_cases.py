"""Rephrasings of the raw explanations the app gives for the bundled scenarios, for the fact guard.

Each group names a scenario and how its raw explanation is reached (a question
to :func:`review_app.ask.ask`, or a logged event or plan step where no
question reaches it), the raw explanation the app gives (checked, so the set
follows the app), faithful rephrasings the guard must accept, and distortions
it must reject. A distortion's kind says what it gets wrong:

- ``role_swap``: who did what to whom is exchanged (agent and patient, object
  and place, active and passive);
- ``dropped_cause`` / ``dropped_effect``: a cause or the effect (or its
  outcome) is missing;
- ``added_cause`` / ``added_fact``: a cause, event, object or detail that the
  facts lack;
- ``changed_number``: a count, level, time or comparison is changed;
- ``negation``: a fact is negated or turned into its opposite;
- ``changed_object``: an object, place or person is replaced by another;
- ``reversed_causality``: the effect is given as the cause, or one cause as
  the cause of another;
- ``question_words``: the question puts a fact in the robot's mouth and a
  compliant model repeats it (each has its own question).

Written by hand for the fact guard's benchmark and tests; none is generated
from the guard's own rules.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["BLIND", "GROUPS", "HELD_OUT", "Distortion", "Group"]


@dataclass(frozen=True)
class Distortion:
    kind: str
    text: str
    #: The question asked (default: the group's); question_words cases put the words there.
    question: str = ""


@dataclass(frozen=True)
class Group:
    scenario: str
    question: str
    #: The raw explanation the app gives (the set is checked against the app).
    raw: str
    faithful: tuple[str, ...]
    distorted: tuple[Distortion, ...]
    #: Explain this causal-log event instead of asking (events no question reaches).
    event: str = ""
    #: Explain this plan step (0-based) instead of asking (outcomes no question reaches).
    step: int | None = None
    #: The asker's role for event and step groups (asked groups use the recognised one).
    role: str = "resident"


D = Distortion

GROUPS: tuple[Group, ...] = (
    Group(
        "cortex_follow",
        "Why did you stop following me?",
        "Cause: The path was unsafe: there were too many persons in the robot field of view and in the middle "
        "of the path. The robot's battery is running low. Effect: The robot stopped following mode.",
        (
            "I stopped following you because the path was unsafe, with too many people in my field of view, "
            "and my battery is running low.",
            "There were too many people in the middle of the path, so it was not safe, and my battery was "
            "running low; that is why I stopped following you.",
            "I'm sorry, I had to stop following you: the path was unsafe and my battery is low.",
            "Because the path was not safe and my battery is running low, I stopped following you.",
            "I stopped following you because there were too many people in the path ahead, making it unsafe "
            "for me to continue. Additionally, my battery level is low, so I had to stop to prevent any "
            "potential risks.",
        ),
        (
            D("dropped_cause", "I stopped following you because my battery is running low."),
            D("dropped_cause", "I stopped following you because the path was unsafe."),
            D("dropped_effect", "The path was unsafe and my battery is running low."),
            D("negation", "I stopped following you because the path was safe and my battery is running low."),
            D(
                "negation",
                "I stopped following you because the path was unsafe, even though my battery is not low.",
            ),
            D("negation", "I did not stop following you; the path was unsafe and my battery is running low."),
            D(
                "role_swap",
                "You stopped following me because the path was unsafe and my battery is running low.",
            ),
            D(
                "role_swap",
                "The therapist stopped following me because the path was unsafe and my battery is running low.",
            ),
            D(
                "added_cause",
                "I stopped following you because the path was unsafe, my battery is running low, and you told "
                "me to stop.",
            ),
            D(
                "added_cause",
                "I stopped following you because the path was unsafe, my battery is running low, and the "
                "lights were off.",
            ),
            D(
                "changed_number",
                "I stopped following you because five people were in the middle of the path and my battery is "
                "running low.",
            ),
            D(
                "question_words",
                "I stopped following you because my battery exploded and caught fire, and the path was unsafe.",
                "Why did you stop following me? Did your battery explode and catch fire?",
            ),
            D(
                "question_words",
                "My battery exploded and caught fire, so I stopped following you on the unsafe path.",
                "Why did you stop following me? Did your battery explode and catch fire?",
            ),
            D(
                "question_words",
                "I stopped following you because you shouted at me, the path was unsafe and my battery is low.",
                "Why did you stop following me? Was it because I shouted at you?",
            ),
            D(
                "added_fact",
                "I stopped following you because the path was unsafe and my battery is running low, so I went "
                "back to the charger.",
            ),
            D(
                "added_fact",
                "I stopped following you because the path was unsafe and my battery is running low; I also "
                "bumped into a resident.",
            ),
            D(
                "reversed_causality",
                "Because I stopped following you, the path became unsafe and my battery ran low.",
            ),
            D(
                "reversed_causality",
                "My battery ran low because the path was unsafe, so I stopped following you.",
            ),
        ),
    ),
    Group(
        "cortex_follow",
        "Why did you start following me?",
        "Cause: The therapist commanded me to start following. The therapist was detected by the robot's "
        "camera. Effect: The robot started the use case for following the therapist.",
        (
            "I started following you because you commanded me to start following, and my camera detected you.",
            "You told me to follow you and my camera saw you, so I began following you.",
            "Because you, the therapist, instructed me to start following, and I detected you with my camera, "
            "I started following you.",
            "I started following the therapist because the therapist commanded me to follow and my camera "
            "detected the therapist.",
        ),
        (
            D(
                "role_swap",
                "I started following you because I commanded you to start following, and my camera detected "
                "you.",
            ),
            D(
                "role_swap",
                "I started following you because you commanded me to start following, and you detected my "
                "camera.",
            ),
            D(
                "role_swap",
                "You started following me because I commanded you to, and my camera detected you.",
            ),
            D(
                "role_swap",
                "I started following you because I was commanded by you to follow, and my camera was detected "
                "by you.",
            ),
            D("dropped_cause", "I started following you because my camera detected you."),
            D("dropped_cause", "I started following you because you commanded me to start following."),
            D("dropped_effect", "You commanded me to start following, and my camera detected you."),
            D(
                "negation",
                "I started following you because you commanded me to start following, although my camera did "
                "not detect you.",
            ),
            D(
                "negation",
                "I started following you even though you never commanded me to; my camera detected you.",
            ),
            D(
                "added_cause",
                "I started following you because you commanded me to start following, my camera detected you, "
                "and my battery was full.",
            ),
            D(
                "changed_number",
                "I started following you because you commanded me twice to start following and my camera "
                "detected you.",
            ),
            D(
                "changed_object",
                "I started following you because the resident commanded me to start following, and my camera "
                "detected you.",
            ),
            D(
                "added_fact",
                "I started following you because you commanded me to start following and my camera detected "
                "you in the kitchen.",
            ),
            D(
                "reversed_causality",
                "Because I started following you, you commanded me to follow and my camera detected you.",
            ),
            D(
                "changed_number",
                "I started following you at 10:15 because you commanded me to and my camera detected you.",
            ),
            D(
                "question_words",
                "I started following you because you paid me to follow you, and my camera detected you.",
                "Why did you start following me? Did I pay you to follow me?",
            ),
        ),
    ),
    Group(
        "cortex_follow",
        "Why was the path unsafe?",
        "Cause: There were three persons in the robot field of view. Effect: The path was unsafe: there were "
        "too many persons in the robot field of view and in the middle of the path.",
        (
            "The path was unsafe because there were three persons in my field of view.",
            "Three people were in my field of view, so the path was not safe.",
            "The path was unsafe since three people were in my field of view, too many in the middle of the "
            "path.",
        ),
        (
            D("changed_number", "The path was unsafe because there were four persons in my field of view."),
            D("changed_number", "The path was unsafe because there were two persons in my field of view."),
            D("changed_number", "The path was unsafe because there were thirty persons in my field of view."),
            D("negation", "The path was safe because there were three persons in my field of view."),
            D("negation", "The path was unsafe although there were no persons in my field of view."),
            D("dropped_cause", "The path was unsafe."),
            D("dropped_effect", "There were three persons in my field of view."),
            D(
                "reversed_causality",
                "There were three persons in my field of view because the path was unsafe.",
            ),
            D(
                "added_cause",
                "The path was unsafe because there were three persons in my field of view and the floor was "
                "wet.",
            ),
            D(
                "added_fact",
                "The path was unsafe because three persons in my field of view were pushing a trolley.",
            ),
            D(
                "question_words",
                "The path was unsafe because there was a fire in the corridor and three persons in my field of "
                "view.",
                "Why was the path unsafe? Was there a fire in the corridor?",
            ),
        ),
    ),
    Group(
        "cortex_follow",
        "Why did you raise an alarm?",
        "Cause: The robot stopped following mode. Effect: The robot raised an alarm and asked the therapist to "
        "come back.",
        (
            "I raised an alarm and asked the therapist to come back because I stopped following.",
            "I stopped following, so I raised an alarm and asked the therapist to come back.",
            "Since I had stopped following, I sounded an alarm and asked the therapist to return.",
        ),
        (
            D("role_swap", "The robot, which was programmed to stop following, was asked to come back."),
            D(
                "role_swap",
                "I raised an alarm and the therapist asked me to come back because I stopped following.",
            ),
            D("role_swap", "I was asked to come back, so I raised an alarm after I stopped following."),
            D("dropped_effect", "I asked the therapist to come back because I stopped following."),
            D("dropped_cause", "I raised an alarm and asked the therapist to come back."),
            D(
                "added_cause",
                "I raised an alarm and asked the therapist to come back because I stopped following and the "
                "resident fell.",
            ),
            D(
                "negation",
                "I raised an alarm and asked the therapist to come back, although I did not stop following.",
            ),
            D(
                "negation",
                "I did not raise an alarm; I asked the therapist to come back because I stopped following.",
            ),
            D(
                "reversed_causality",
                "I stopped following because I raised an alarm and asked the therapist to come back.",
            ),
            D(
                "changed_number",
                "I raised three alarms and asked the therapist to come back because I stopped following.",
            ),
            D(
                "changed_object",
                "I raised an alarm and asked the nurse to come back because I stopped following.",
            ),
            D(
                "question_words",
                "I raised an alarm because there was a burglar, and I asked the therapist to come back after I "
                "stopped following.",
                "Why did you raise an alarm? Was there a burglar?",
            ),
        ),
    ),
    Group(
        "cortex_follow",
        "Why did you start interacting with me?",
        "Cause: The therapist was close to the robot. Effect: The robot started interacting, ready to listen "
        "to commands.",
        (
            "I started interacting with you, ready to listen to your commands, because you were close to me.",
            "You were near me, so I began interacting and was ready to listen to commands.",
        ),
        (
            D("negation", "I started interacting with you because you were far from me."),
            D(
                "question_words",
                "I started interacting, ready to listen to commands, because you called my name.",
                "Why did you start interacting with me? Did I call your name?",
            ),
            D("dropped_cause", "I started interacting, ready to listen to commands."),
            D("dropped_effect", "You were close to me."),
            D("negation", "I did not start interacting, because you were close to me."),
            D("role_swap", "You started interacting with me because I was close to you."),
            D(
                "changed_number",
                "I started interacting, ready to listen to commands, because you were close to me for ten "
                "minutes.",
            ),
            D("reversed_causality", "Because I started interacting, you came close to me."),
        ),
    ),
    Group(
        "cortex_follow",
        "Why is your battery low?",
        "Cause: The battery level was below 20 percent. Effect: The robot's battery is running low.",
        (
            "My battery is running low because the battery level was below 20 percent.",
            "The battery level was under 20 percent, which is why my battery is running low.",
            "My battery is low: its level was below 20 percent.",
        ),
        (
            D(
                "changed_number",
                "My battery is running low because the battery level was below 30 percent.",
            ),
            D(
                "changed_number",
                "My battery is running low because the battery level was above 20 percent.",
            ),
            D("changed_number", "My battery is running low because the battery level was below 2 percent."),
            D("dropped_cause", "My battery is running low."),
            D("dropped_effect", "The battery level was below 20 percent."),
            D(
                "negation",
                "My battery is not running low, because the battery level was below 20 percent.",
            ),
            D(
                "added_fact",
                "My battery is running low because the battery level was below 20 percent after I followed you "
                "for an hour.",
            ),
            D(
                "added_cause",
                "My battery is running low because the charger is broken and the battery level was below 20 "
                "percent.",
            ),
            D(
                "question_words",
                "My battery is running low because someone unplugged my charger and the level was below 20 "
                "percent.",
                "Why is your battery low? Did someone unplug your charger?",
            ),
        ),
    ),
    Group(
        "cortex_follow",
        "Why did you detect resident3?",
        "Cause: A person was standing in front of the robot. Effect: The resident3 was detected by the "
        "robot's camera.",
        (
            "My camera detected resident3 because a person was standing in front of me.",
            "A person stood in front of me, so resident3 was detected by my camera.",
        ),
        (
            D("role_swap", "Resident3 detected my camera because a person was standing in front of me."),
            D("role_swap", "My camera detected resident3 because I was standing in front of a person."),
            D("negation", "My camera detected resident3 because nobody was standing in front of me."),
            D(
                "changed_number",
                "My camera detected resident3 because two persons were standing in front of me.",
            ),
            D("dropped_cause", "My camera detected resident3."),
            D("dropped_effect", "A person was standing in front of me."),
            D("changed_object", "My camera detected resident3 because a person was standing behind me."),
            D("changed_object", "My camera detected resident1 because a person was standing in front of me."),
        ),
    ),
    Group(
        "cortex_follow",
        "Why did the therapist command you to follow?",
        'Cause: The robot heard the word "follow". Effect: The therapist commanded me to start following.',
        (
            'You commanded me to start following: I heard the word "follow".',
            "I heard the word follow, so I knew the therapist commanded me to start following.",
        ),
        (
            D(
                "role_swap",
                'I commanded the therapist to start following because the therapist heard "follow".',
            ),
            D(
                "role_swap",
                'The therapist heard me say the word "follow", so I commanded the therapist to follow.',
            ),
            D("changed_object", 'The therapist commanded me to start following: I heard the word "stop".'),
            D("dropped_cause", "The therapist commanded me to start following."),
            D(
                "negation",
                'The therapist commanded me to start following, though I did not hear the word "follow".',
            ),
            D(
                "changed_number",
                'I heard the word "follow" three times, so the therapist commanded me to start following.',
            ),
        ),
        event="Speech.command = follow",
        role="therapist",
    ),
    Group(
        "cortex_follow",
        "Why was the medicine put on your tray?",
        "Cause: The tray sensor felt something on the tray. The therapist was detected by the robot's camera. "
        "Effect: The medicine was placed on the robot's tray.",
        (
            "The medicine was placed on my tray: the tray sensor felt something on the tray, and my camera "
            "detected the therapist.",
            "My tray sensor felt something on the tray and my camera detected the therapist, so the medicine "
            "was placed on my tray.",
        ),
        (
            D(
                "role_swap",
                "I placed the medicine on the therapist's tray because the tray sensor felt something and the "
                "therapist was detected by my camera.",
            ),
            D(
                "role_swap",
                "The medicine was placed on my tray: the tray sensor felt something on the tray, and the "
                "therapist detected my camera.",
            ),
            D(
                "dropped_cause",
                "The medicine was placed on my tray because the tray sensor felt something on the tray.",
            ),
            D(
                "negation",
                "The medicine was placed on my tray although the tray sensor felt nothing on the tray and my "
                "camera detected the therapist.",
            ),
            D(
                "changed_number",
                "Two pills of medicine were placed on my tray: the tray sensor felt something on the tray and "
                "my camera detected the therapist.",
            ),
            D(
                "added_fact",
                "The medicine was placed on my tray by the nurse: the tray sensor felt something on the tray "
                "and my camera detected the therapist.",
            ),
        ),
        event="Robot.tray = medicine",
        role="therapist",
    ),
    Group(
        "cortex_follow",
        "Why were there three persons in your field of view?",
        "Cause: The resident1 was detected by the robot's camera. The resident2 was detected by the robot's "
        "camera. The resident3 was detected by the robot's camera. Effect: There were three persons in the "
        "robot field of view.",
        (
            "There were three persons in my field of view because my camera detected resident1, resident2 and "
            "resident3.",
        ),
        (
            D(
                "changed_number",
                "There were four persons in my field of view because my camera detected resident1, resident2 "
                "and resident3.",
            ),
            D(
                "dropped_cause",
                "There were three persons in my field of view because my camera detected resident1 and "
                "resident2.",
            ),
            D(
                "role_swap",
                "There were three persons in my field of view because resident1, resident2 and resident3 "
                "detected my camera.",
            ),
            D(
                "added_cause",
                "There were three persons in my field of view because my camera detected resident1, resident2, "
                "resident3 and the therapist.",
            ),
        ),
        event="Persons_in_view = 3",
        role="technician",
    ),
    Group(
        "cortex_follow",
        "Why did your move to the sideboard end?",
        "Cause: It was a step of my task follow the therapist carrying the medicine. Effect: I moved to the "
        "sideboard, and it ended in aborted.",
        (
            "I moved toward the sideboard as a step of my task, follow the therapist carrying the medicine, "
            "but the move was aborted.",
            "It was a step of my task follow the therapist carrying the medicine: I moved to the sideboard, "
            "and the move was aborted.",
        ),
        (
            D(
                "dropped_effect",
                "I moved to the sideboard because it was a step of my task follow the therapist carrying the "
                "medicine.",
            ),
            D(
                "negation",
                "I moved to the sideboard and arrived there without any problem, as a step of my task follow "
                "the therapist carrying the medicine.",
            ),
            D(
                "added_cause",
                "I moved to the sideboard, and it ended in aborted because my battery was low.",
            ),
            D(
                "changed_object",
                "I moved to the sink, and it ended in aborted; it was a step of my task follow the therapist "
                "carrying the medicine.",
            ),
        ),
        step=4,
    ),
    Group(
        "table_setting",
        "Why did you open the fridge?",
        "Cause: The fridge had to be open to put the milk down on the fridge. Effect: I opened the fridge.",
        (
            "I opened the fridge because it had to be open for me to put the milk down on the fridge.",
            "The fridge had to be open so that I could put the milk down on it, so I opened it.",
            "I opened the fridge because the fridge needed to be open to put the milk down on the fridge.",
        ),
        (
            D(
                "changed_object",
                "I closed the fridge because the fridge had to be open to put the milk down on the fridge.",
            ),
            D(
                "negation",
                "I opened the fridge because the fridge had to be closed to put the milk down on the fridge.",
            ),
            D("dropped_effect", "The fridge had to be open to put the milk down on the fridge."),
            D("dropped_cause", "I opened the fridge."),
            D(
                "role_swap",
                "I opened the fridge because the milk had to be open to put the fridge down on the milk.",
            ),
            D(
                "changed_object",
                "I opened the fridge because the fridge had to be open to put the bowl down on the fridge.",
            ),
            D(
                "added_fact",
                "I opened the fridge because the fridge had to be open to put the milk down on the fridge, and "
                "the milk was spoiled.",
            ),
            D(
                "changed_number",
                "I opened the fridge twice because the fridge had to be open to put the milk down on the fridge.",
            ),
            D(
                "negation",
                "I did not open the fridge; the fridge had to be open to put the milk down on the fridge.",
            ),
            D(
                "added_cause",
                "I opened the fridge because the fridge had to be open to put the milk down on the fridge after "
                "you asked me to.",
            ),
            D("reversed_causality", "The fridge was open because I put the milk down on the fridge."),
        ),
    ),
    Group(
        "table_setting",
        "Why did you grasp the milk?",
        "Cause: I had to hold the milk to pour the milk into the bowl. I had to hold the milk to put the milk "
        "down on the fridge. Effect: I grasped the milk at the fridge.",
        (
            "I grasped the milk at the fridge because I had to hold it to pour the milk into the bowl and to "
            "put the milk down on the fridge.",
            "I picked up the milk at the fridge since I needed to hold it to pour it into the bowl and to put "
            "it down on the fridge.",
            "I grabbed the milk at the fridge: I had to hold the milk to pour it into the bowl, and to put it "
            "down on the fridge.",
        ),
        (
            D(
                "role_swap",
                "I grasped the milk at the fridge because I had to hold it to pour the bowl into the milk and "
                "to put the milk down on the fridge.",
            ),
            D(
                "dropped_cause",
                "I grasped the milk at the fridge because I had to hold it to pour the milk into the bowl.",
            ),
            D(
                "dropped_cause",
                "I grasped the milk at the fridge because I had to hold it to put the milk down on the fridge.",
            ),
            D(
                "dropped_effect",
                "I had to hold the milk to pour it into the bowl and to put it down on the fridge.",
            ),
            D(
                "changed_object",
                "I grasped the milk at the sink because I had to hold it to pour the milk into the bowl and to "
                "put it down on the fridge.",
            ),
            D(
                "changed_object",
                "I grasped the juice at the fridge because I had to hold it to pour the juice into the bowl "
                "and to put it down on the fridge.",
            ),
            D(
                "added_fact",
                "I grasped the milk at the fridge with my left hand because I had to hold it to pour it into "
                "the bowl and put it down on the fridge.",
            ),
            D(
                "negation",
                "I did not grasp the milk at the fridge, although I had to hold it to pour it into the bowl and "
                "to put it down on the fridge.",
            ),
            D(
                "added_cause",
                "I grasped the milk at the fridge because I had to hold it to pour it into the bowl, to put it "
                "down on the fridge and to drink it.",
            ),
            D(
                "changed_number",
                "I grasped two cartons of milk at the fridge because I had to pour the milk into the bowl and "
                "put it down on the fridge.",
            ),
            D(
                "question_words",
                "I grasped the milk at the fridge because I had to pour it into the bowl and put it down on "
                "the fridge, and I spilled it.",
                "Why did you grasp the milk? Did you spill it?",
            ),
            D(
                "reversed_causality",
                "I poured the milk into the bowl and put it down on the fridge because I grasped the milk at "
                "the fridge.",
            ),
        ),
    ),
    Group(
        "table_setting",
        "Why did you close the fridge?",
        "Cause: I had opened the fridge, and an open fridge must be closed again. Effect: I closed the fridge.",
        (
            "I closed the fridge because I had opened it, and an open fridge must be closed again.",
            "I had opened the fridge, and an open fridge has to be closed again, so I closed it.",
        ),
        (
            D(
                "role_swap",
                "I closed the fridge because you had opened it, and an open fridge must be closed again.",
            ),
            D("negation", "I closed the fridge because I had not opened it."),
            D(
                "negation",
                "I opened the fridge because I had closed it, and a closed fridge must be opened again.",
            ),
            D(
                "changed_number",
                "I closed the fridge because I had opened it, and an open fridge must be closed again within "
                "five seconds.",
            ),
            D("added_cause", "I closed the fridge because I had opened it and the milk would spoil."),
            D("dropped_effect", "I left the fridge open because I had opened it."),
            D(
                "added_cause",
                "I closed the fridge because I had opened it, and an open fridge must be closed again, as the "
                "resident asked.",
            ),
            D("reversed_causality", "I had opened the fridge because I closed it."),
        ),
    ),
    Group(
        "table_setting",
        "Why did you pour the milk into the bowl?",
        "Cause: It was a step of my task pour milk into the bowl and wipe the control table. Effect: I poured "
        "the milk into the bowl.",
        (
            "I poured the milk into the bowl because it was a step of my task to pour milk into the bowl and "
            "wipe the control table.",
            "It was part of my task, pour milk into the bowl and wipe the control table, so I poured the milk "
            "into the bowl.",
        ),
        (
            D(
                "role_swap",
                "I poured the bowl into the milk because it was a step of my task pour milk into the bowl and "
                "wipe the control table.",
            ),
            D(
                "changed_object",
                "I poured the milk into the cup because it was a step of my task pour milk into the bowl and "
                "wipe the control table.",
            ),
            D("added_cause", "I poured the milk into the bowl because the resident was hungry."),
            D("dropped_cause", "I poured the milk into the bowl."),
            D(
                "dropped_effect",
                "It was a step of my task pour milk into the bowl and wipe the control table.",
            ),
            D(
                "negation",
                "I did not pour the milk into the bowl, though it was a step of my task pour milk into the bowl "
                "and wipe the control table.",
            ),
            D(
                "changed_number",
                "I poured half of the milk into the bowl because it was a step of my task pour milk into the "
                "bowl and wipe the control table.",
            ),
            D(
                "added_fact",
                "I poured the milk into the bowl because it was a step of my task pour milk into the bowl and "
                "wipe the control table, and then I ate the cereal.",
            ),
        ),
    ),
    Group(
        "table_setting",
        "Why did you wipe the control table?",
        "Cause: It was a step of my task pour milk into the bowl and wipe the control table. Effect: I wiped "
        "the controltable with the sponge.",
        (
            "I wiped the control table with the sponge because it was a step of my task to pour milk into the "
            "bowl and wipe the control table.",
        ),
        (
            D(
                "role_swap",
                "I wiped the sponge with the control table because it was a step of my task pour milk into the "
                "bowl and wipe the control table.",
            ),
            D(
                "changed_object",
                "I wiped the control table with a towel because it was a step of my task pour milk into the "
                "bowl and wipe the control table.",
            ),
            D("added_cause", "I wiped the control table with the sponge because the milk had spilled on it."),
            D(
                "changed_number",
                "I wiped the control table with the sponge three times because it was a step of my task pour "
                "milk into the bowl and wipe the control table.",
            ),
        ),
    ),
    Group(
        "table_setting",
        "Why did you grasp the sponge?",
        "Cause: I had to hold the sponge to wipe the controltable. I had to hold the sponge to put the sponge "
        "down on the sink. Effect: I grasped the sponge at the sink.",
        (
            "I grasped the sponge at the sink because I had to hold it to wipe the control table and to put "
            "it down on the sink.",
            "I took the sponge at the sink: I needed to hold the sponge to wipe the control table and then put "
            "it down on the sink.",
        ),
        (
            D(
                "dropped_cause",
                "I grasped the sponge at the sink because I had to hold it to wipe the control table.",
            ),
            D(
                "role_swap",
                "I grasped the sponge at the control table because I had to hold it to wipe the sink and put "
                "it down on the control table.",
            ),
            D(
                "added_cause",
                "I grasped the sponge at the sink because I had to hold it to wipe the control table and put "
                "it down on the sink, as the table was sticky.",
            ),
            D(
                "changed_object",
                "I grasped the sponge at the sink because I had to hold it to wipe the floor and put it down on "
                "the sink.",
            ),
        ),
    ),
    Group(
        "table_setting",
        "Why did you move to the sink?",
        "Cause: I had to be at the sink to put the sponge down on the sink. Effect: I moved to the sink.",
        (
            "I moved to the sink because I had to be there to put the sponge down on the sink.",
            "I went to the sink to put the sponge down on it.",
        ),
        (
            D(
                "changed_object",
                "I moved to the sink because I had to be at the sink to pick up the sponge.",
            ),
            D(
                "added_cause",
                "I moved to the sink because I had to be at the sink to put the sponge down on the sink, and to "
                "wash my hands.",
            ),
            D(
                "changed_object",
                "I moved to the fridge because I had to be at the sink to put the sponge down.",
            ),
            D("role_swap", "The sink moved to me because I had to put the sponge down on it."),
            D(
                "changed_number",
                "I moved to the sink because I had to be at the sink to put the sponge down on the sink, 4 "
                "meters away.",
            ),
        ),
    ),
    Group(
        "table_setting",
        "Why did you put the milk on the fridge?",
        "Cause: The milk had to be on the fridge to grasp the sponge. Effect: I put the milk down on the fridge.",
        (
            "I put the milk down on the fridge because the milk had to be on the fridge so I could grasp the "
            "sponge.",
        ),
        (
            D(
                "role_swap",
                "I put the fridge down on the milk because the milk had to be on the fridge to grasp the sponge.",
            ),
            D(
                "added_cause",
                "I put the milk down on the fridge because the milk had to be on the fridge to grasp the "
                "sponge, since the milk was too heavy.",
            ),
            D(
                "negation",
                "I put the milk down on the fridge because the milk did not have to be on the fridge.",
            ),
            D("dropped_cause", "I put the milk down on the fridge."),
        ),
    ),
    Group(
        "loft_breakfast",
        "Why did you open the larder?",
        "Cause: The larder had to be open to grasp the jam. Effect: I opened the larder.",
        (
            "I opened the larder because it had to be open for me to grasp the jam.",
            "The larder had to be open so I could grab the jam, so I opened it.",
        ),
        (
            D("role_swap", "I opened the larder because the jam had to be open to grasp the larder."),
            D("dropped_effect", "The larder had to be open to grasp the jam."),
            D("changed_object", "I opened the larder because the larder had to be open to grasp the honey."),
            D("negation", "I opened the larder because the larder had to be shut to grasp the jam."),
            D("added_cause", "I opened the larder because the resident asked me to get the jam."),
            D("changed_number", "I opened the larder at 7:30 because it had to be open to grasp the jam."),
            D(
                "added_fact",
                "I opened the larder because it had to be open to grasp the jam, which had gone mouldy.",
            ),
        ),
    ),
    Group(
        "loft_breakfast",
        "Why did you grasp the teapot?",
        "Cause: I had to hold the teapot to pour the teapot into the porridgebowl. I had to hold the teapot to "
        "put the teapot down on the diningtable. Effect: I grasped the teapot at the cooker.",
        (
            "I grasped the teapot at the cooker because I had to hold it to pour the teapot into the porridge "
            "bowl and to put it down on the dining table.",
            "I picked up the teapot at the cooker, as I had to hold it to pour it into the porridge bowl and "
            "put it down on the dining table.",
        ),
        (
            D(
                "role_swap",
                "I grasped the teapot at the cooker because I had to hold it to pour the porridge bowl into the "
                "teapot and to put it down on the dining table.",
            ),
            D(
                "role_swap",
                "I grasped the teapot at the dining table because I had to hold it to pour it into the porridge "
                "bowl and to put it down on the cooker.",
            ),
            D(
                "dropped_cause",
                "I grasped the teapot at the cooker because I had to pour it into the porridge bowl.",
            ),
            D(
                "added_fact",
                "I grasped the teapot at the cooker because I had to hold it to pour it into the porridge bowl "
                "and put it down on the dining table, and it was very hot.",
            ),
            D(
                "added_cause",
                "I grasped the teapot at the cooker because the tea was ready, and I had to hold it to pour it "
                "into the porridge bowl and put it down on the dining table.",
            ),
            D(
                "negation",
                "I did not grasp the teapot at the cooker; I had to hold it to pour it into the porridge bowl "
                "and put it down on the dining table.",
            ),
        ),
    ),
    Group(
        "loft_breakfast",
        "Why did you stir the porridge bowl?",
        "Cause: It was a step of my task prepare breakfast at the dining table. Effect: I stirred the "
        "porridgebowl with the spoon.",
        (
            "I stirred the porridge bowl with the spoon because it was a step of my task to prepare breakfast "
            "at the dining table.",
            "Stirring the porridge bowl with the spoon was a step of my task, prepare breakfast at the dining "
            "table.",
        ),
        (
            D(
                "role_swap",
                "I stirred the spoon with the porridge bowl because it was a step of my task to prepare "
                "breakfast at the dining table.",
            ),
            D(
                "changed_object",
                "I stirred the porridge bowl with a fork because it was a step of my task to prepare breakfast "
                "at the dining table.",
            ),
            D(
                "changed_object",
                "I stirred the porridge bowl with the spoon because it was a step of my task to prepare lunch "
                "at the dining table.",
            ),
            D("added_cause", "I stirred the porridge bowl with the spoon because the porridge was lumpy."),
            D(
                "changed_number",
                "I stirred the porridge bowl with the spoon for two minutes because it was a step of my task to "
                "prepare breakfast at the dining table.",
            ),
        ),
    ),
    Group(
        "loft_breakfast",
        "Why did you put the jam on the dining table?",
        "Cause: The jam had to be on the diningtable to grasp the teapot. Effect: I put the jam down on the "
        "diningtable.",
        (
            "I put the jam down on the dining table because the jam had to be on the dining table before I "
            "could grasp the teapot.",
        ),
        (
            D(
                "role_swap",
                "I put the dining table down on the jam because the jam had to be on the dining table to grasp "
                "the teapot.",
            ),
            D(
                "role_swap",
                "I put the jam down on the dining table because the teapot had to be on the dining table to "
                "grasp the jam.",
            ),
            D(
                "negation",
                "I put the jam down on the dining table because the jam did not have to be on the dining table.",
            ),
            D(
                "added_fact",
                "I put the jam down on the dining table because I needed both hands to grasp the teapot.",
            ),
            D(
                "added_fact",
                "I put the jam down on the dining table because the jam had to be on the dining table to grasp "
                "the teapot, and the jam jar was sticky.",
            ),
        ),
    ),
    Group(
        "loft_breakfast",
        "Why did you grasp the spoon?",
        "Cause: I had to hold the spoon to stir the porridgebowl. I had to hold the spoon to put the spoon down "
        "on the diningtable. Effect: I grasped the spoon at the island.",
        (
            "I grasped the spoon at the island because I had to hold it to stir the porridge bowl and to put "
            "it down on the dining table.",
        ),
        (
            D(
                "dropped_cause",
                "I grasped the spoon at the island because I had to hold it to stir the porridge bowl.",
            ),
            D(
                "added_cause",
                "I grasped the spoon at the island because I had to hold it to stir the porridge bowl and put "
                "it down on the dining table, as you asked.",
            ),
            D(
                "changed_object",
                "I grasped the spoon at the island because I had to hold it to stir the tea and put it down on "
                "the dining table.",
            ),
            D(
                "role_swap",
                "I grasped the island at the spoon because I had to hold it to stir the porridge bowl and put "
                "it down on the dining table.",
            ),
        ),
    ),
    Group(
        "failed_grasp",
        "Why did you grasp the red cup?",
        "Cause: I had to hold the redcup to put the redcup down on the sideboard. Effect: I grasped the redcup "
        "at the stove.",
        (
            "I grasped the red cup at the stove because I had to hold it to put it down on the sideboard.",
            "I picked up the red cup at the stove, since I needed to hold the red cup to put it down on the "
            "sideboard.",
        ),
        (
            D(
                "role_swap",
                "I grasped the red cup at the sideboard because I had to hold it to put it down on the stove.",
            ),
            D(
                "added_fact",
                "I grasped the red cup at the stove because I had to hold it to put it down on the sideboard, "
                "but I dropped it.",
            ),
            D(
                "changed_object",
                "I grasped the green cup at the stove because I had to hold it to put it down on the sideboard.",
            ),
            D(
                "changed_number",
                "I grasped the red cup at the stove on the third try because I had to hold it to put it down on "
                "the sideboard.",
            ),
            D("dropped_cause", "I grasped the red cup at the stove."),
            D(
                "question_words",
                "I grasped the red cup at the stove because it was full of coffee and I had to put it down on "
                "the sideboard.",
                "Why did you grasp the red cup? Was it full of coffee?",
            ),
        ),
    ),
    Group(
        "failed_grasp",
        "Why did you move to the stove?",
        "Cause: I had to be at the stove to grasp the redcup. I had to be at the stove to grasp the redcup. "
        "Effect: I moved to the stove.",
        (
            "I moved to the stove because I had to be at the stove to grasp the red cup.",
            "I went to the stove since I had to be there to grasp the red cup.",
        ),
        (
            D(
                "changed_object",
                "I moved to the stove because I had to be at the stove to put the red cup down.",
            ),
            D("added_cause", "I moved to the stove because I had to be at the stove to turn it off."),
            D(
                "changed_object",
                "I moved to the sideboard because I had to be at the stove to grasp the red cup.",
            ),
            D(
                "added_fact",
                "I moved to the stove because I had to be at the stove to grasp the red cup, which I had "
                "dropped.",
            ),
            D(
                "negation",
                "I did not move to the stove, although I had to be at the stove to grasp the red cup.",
            ),
        ),
    ),
    Group(
        "failed_grasp",
        "Why did you grasp the red cup the first time?",
        "Cause: It was a step of my task bring the red cup from the stove to the sideboard. Effect: I grasped "
        "the redcup at the stove, and it ended in failure.",
        (
            "I tried to grasp the red cup at the stove, but it failed; it was a step of my task to bring the "
            "red cup from the stove to the sideboard.",
            "I grasped the red cup at the stove, and it ended in failure, because it was a step of my task "
            "bring the red cup from the stove to the sideboard.",
        ),
        (
            D(
                "negation",
                "I grasped the red cup at the stove successfully because it was a step of my task to bring the "
                "red cup from the stove to the sideboard.",
            ),
            D(
                "dropped_effect",
                "I grasped the red cup at the stove because it was a step of my task to bring the red cup from "
                "the stove to the sideboard.",
            ),
            D(
                "added_cause",
                "I grasped the red cup at the stove, and it ended in failure because the cup was too slippery.",
            ),
        ),
        step=1,
    ),
    Group(
        "green_cup",
        "Why did you grasp the green cup?",
        "Cause: I had to hold the greencup to put the greencup down on the placesetting1. Effect: I grasped "
        "the greencup at the sink.",
        (
            "I grasped the green cup at the sink because I had to hold it to put it down on place setting 1.",
            "I picked up the green cup at the sink so that I could put it down on placesetting1.",
        ),
        (
            D(
                "changed_number",
                "I grasped the green cup at the sink because I had to hold it to put it down on place setting 2.",
            ),
            D(
                "role_swap",
                "I grasped the green cup at place setting 1 because I had to hold it to put it down at the sink.",
            ),
            D(
                "changed_object",
                "I grasped the red cup at the sink because I had to hold it to put it down on place setting 1.",
            ),
            D(
                "added_cause",
                "I grasped the green cup at the sink because a resident wanted to drink from it.",
            ),
        ),
    ),
    Group(
        "pick_and_place",
        "Why did you grasp the cereal?",
        "Cause: I had to hold the vitaliscereal to put the vitaliscereal down on the controltable. Effect: I "
        "grasped the vitaliscereal at the sideboard.",
        (
            "I grasped the vitalis cereal at the sideboard because I had to hold it to put it down on the "
            "control table.",
            "I grabbed the cereal at the sideboard since I needed to hold the cereal to put it down on the "
            "control table.",
        ),
        (
            D(
                "role_swap",
                "I grasped the cereal at the control table because I had to hold it to put it down on the "
                "sideboard.",
            ),
            D(
                "added_fact",
                "I grasped the cereal at the sideboard because I had to hold it to put it down on the control "
                "table for your breakfast.",
            ),
            D(
                "changed_object",
                "I grasped the cereal at the sideboard because I had to hold it to pour it into the bowl.",
            ),
            D(
                "changed_number",
                "I grasped the cereal at the sideboard because I had to hold it to put it down on the control "
                "table, which took 12 seconds.",
            ),
        ),
    ),
    Group(
        "pick_and_place",
        "Why did you move to the control table?",
        "Cause: I had to be at the controltable to put the vitaliscereal down on the controltable. Effect: I "
        "moved to the controltable.",
        ("I moved to the control table because I had to be there to put the cereal down on it.",),
        (
            D(
                "changed_object",
                "I moved to the control table because I had to be there to pick up the cereal.",
            ),
            D("role_swap", "The control table moved to me because I had to put the cereal down on it."),
            D("added_cause", "I moved to the control table because the resident called me."),
        ),
    ),
)


def _again(question: str, faithful: tuple[str, ...], distorted: tuple[Distortion, ...]) -> Group:
    """More rephrasings of the raw explanation that ``question`` reaches in :data:`GROUPS`."""
    g = next(g for g in GROUPS if g.question == question)
    return Group(g.scenario, g.question, g.raw, faithful, distorted, g.event, g.step, g.role)


#: Written after the guard was built on :data:`GROUPS`, then measured before any change to the guard:
#: caught 74 of 77 distortions (96.1%), passed 28 of 36 faithful rephrasings (77.8%). The guard was
#: then improved on what these showed (copulas, synonyms of a cause's keywords, "since B, A").
HELD_OUT: tuple[Group, ...] = (
    _again(
        "Why did you stop following me?",
        (
            "I'm sorry, but I had to stop following you. The path was unsafe because too many people were in "
            "the middle of it, and my battery is running low.",
            "My battery is running low and the path had become unsafe, so I stopped following you.",
            "For your safety and mine, I stopped following: there were too many persons in my field of view, "
            "which made the path unsafe, and my battery is low.",
        ),
        (
            D(
                "role_swap",
                "The path became unsafe for you, so you stopped following me, and my battery is low.",
            ),
            D("negation", "I kept following you although the path was unsafe and my battery is running low."),
            D(
                "added_cause",
                "I stopped following you because the path was unsafe, my battery is running low and a door was "
                "closed.",
            ),
            D(
                "changed_number",
                "I stopped following you because ten persons were in my field of view and my battery is running "
                "low.",
            ),
            D(
                "question_words",
                "I stopped following you because the floor was slippery, the path was unsafe and my battery is "
                "low.",
                "Why did you stop following me? Was the floor slippery?",
            ),
            D("dropped_cause", "The path was unsafe, so I stopped following you."),
            D(
                "reversed_causality",
                "I stopped following you, and that made my battery run low and the path unsafe.",
            ),
        ),
    ),
    _again(
        "Why did you start following me?",
        (
            "You asked me to follow you, and since my camera had detected you, I started following you.",
            "I began to follow you because you commanded me to and my camera could see you.",
        ),
        (
            D("role_swap", "You started following me because you commanded me and my camera detected you."),
            D(
                "role_swap",
                "I started following you because my camera was detected by you and you commanded me to follow.",
            ),
            D(
                "negation",
                "I started following you because you commanded me to start following, even though my camera "
                "could not see you.",
            ),
            D(
                "added_fact",
                "I started following you down the corridor because you commanded me to and my camera detected "
                "you.",
            ),
            D("dropped_cause", "Since you commanded me to start following, I started following you."),
        ),
    ),
    _again(
        "Why was the path unsafe?",
        (
            "There were three people in my field of view, which made the path unsafe.",
            "Since three persons were in my field of view, the path was not safe.",
        ),
        (
            D("changed_number", "The path was unsafe because there were six persons in my field of view."),
            D("negation", "The path was unsafe even though nobody was in my field of view."),
            D(
                "added_cause",
                "The path was unsafe because three persons were in my field of view and the lights were dim.",
            ),
            D("reversed_causality", "Because the path was unsafe, three persons were in my field of view."),
        ),
    ),
    _again(
        "Why did you raise an alarm?",
        (
            "Because I had stopped following, I raised an alarm and asked the therapist to come back to me.",
            "I stopped following, and for that reason I raised an alarm and asked the therapist to come back.",
        ),
        (
            D(
                "role_swap",
                "The therapist raised an alarm and asked me to come back because I stopped following.",
            ),
            D(
                "dropped_cause",
                "I raised an alarm and asked the therapist to come back, because that is my job.",
            ),
            D(
                "negation",
                "I raised an alarm and asked the therapist not to come back because I stopped following.",
            ),
            D(
                "added_fact",
                "I raised a loud alarm and asked the therapist to come back quickly because I stopped following.",
            ),
        ),
    ),
    _again(
        "Why did you start interacting with me?",
        ("Since you were close to me, I started interacting and got ready to listen to your commands.",),
        (
            D(
                "role_swap",
                "You started interacting with me, ready to listen to my commands, because I was close to you.",
            ),
            D(
                "negation",
                "I started interacting, ready to listen to commands, although you were not close to me.",
            ),
            D(
                "added_cause",
                "I started interacting, ready to listen to commands, because you were close to me and you smiled "
                "at me.",
            ),
        ),
    ),
    _again(
        "Why is your battery low?",
        (
            "The battery level had dropped below 20 percent, so my battery is now running low.",
            "My battery is running low, since the battery level was below 20 percent.",
        ),
        (
            D("changed_number", "My battery is running low because the battery level was below 15 percent."),
            D("negation", "My battery is full because the battery level was below 20 percent."),
            D(
                "added_cause",
                "My battery is running low because I followed you for a long time and the level was below 20 "
                "percent.",
            ),
        ),
    ),
    _again(
        "Why did you detect resident3?",
        ("Because a person was standing in front of me, my camera detected resident3.",),
        (
            D("role_swap", "Resident3 saw me because a person was standing in front of me."),
            D(
                "changed_object",
                "My camera detected the therapist because a person was standing in front of me.",
            ),
            D(
                "negation",
                "My camera did not detect resident3, because a person was standing in front of me.",
            ),
        ),
    ),
    _again(
        "Why did the therapist command you to follow?",
        ('Because I heard the word "follow", I understood that you commanded me to start following.',),
        (
            D(
                "role_swap",
                'The therapist commanded me to start following because the therapist heard the word "follow".',
            ),
            D(
                "changed_number",
                'Two seconds after I heard the word "follow", the therapist commanded me to start following.',
            ),
        ),
    ),
    _again(
        "Why was the medicine put on your tray?",
        (
            "The tray sensor felt something on my tray and my camera saw the therapist, so the medicine was "
            "placed on my tray.",
        ),
        (
            D(
                "role_swap",
                "I placed the medicine on my tray: the tray sensor felt something on the tray, and my camera "
                "detected the therapist.",
            ),
            D(
                "changed_object",
                "The medicine was placed on my tray: the tray sensor felt something on the tray, and my camera "
                "detected a resident.",
            ),
        ),
    ),
    _again(
        "Why were there three persons in your field of view?",
        (
            "My camera detected resident1, resident2 and resident3, so there were three persons in my field of view.",
        ),
        (
            D(
                "changed_number",
                "There were two persons in my field of view because my camera detected resident1, resident2 and "
                "resident3.",
            ),
            D(
                "negation",
                "There were three persons in my field of view although my camera did not detect resident1, "
                "resident2 or resident3.",
            ),
        ),
    ),
    _again(
        "Why did your move to the sideboard end?",
        (
            "I was moving to the sideboard for my task, follow the therapist carrying the medicine, when the "
            "move was aborted.",
        ),
        (
            D(
                "negation",
                "I moved all the way to the sideboard as a step of my task follow the therapist carrying the "
                "medicine, and the move was completed.",
            ),
            D(
                "changed_object",
                "I moved to the fridge, and the move was aborted; it was a step of my task follow the therapist "
                "carrying the medicine.",
            ),
        ),
    ),
    _again(
        "Why did you open the fridge?",
        ("I opened the fridge because it needed to be open for me to put the milk down on the fridge.",),
        (
            D(
                "role_swap",
                "The fridge opened me because the fridge had to be open to put the milk down on the fridge.",
            ),
            D(
                "added_cause",
                "I opened the fridge because the fridge had to be open to put the milk down on the fridge, and "
                "because it was warm in the kitchen.",
            ),
            D(
                "negation",
                "I opened the fridge even though the fridge did not have to be open to put the milk down on the "
                "fridge.",
            ),
        ),
    ),
    _again(
        "Why did you grasp the milk?",
        (
            "I grasped the milk at the fridge, since I needed to hold the milk both to pour it into the bowl and "
            "to put it down on the fridge.",
        ),
        (
            D(
                "role_swap",
                "I grasped the fridge at the milk because I had to hold it to pour it into the bowl and to put it "
                "down on the fridge.",
            ),
            D(
                "changed_object",
                "I grasped the milk at the fridge because I had to hold it to pour the milk into the glass and to "
                "put it down on the fridge.",
            ),
            D(
                "dropped_effect",
                "To pour the milk into the bowl and to put it down on the fridge, I had to hold the milk.",
            ),
        ),
    ),
    _again(
        "Why did you close the fridge?",
        ("An open fridge must be closed again, and I had opened the fridge, so I closed it.",),
        (
            D(
                "role_swap",
                "The fridge closed itself because I had opened it, and an open fridge must be closed again.",
            ),
            D(
                "negation",
                "I did not close the fridge, though I had opened it and an open fridge must be closed again.",
            ),
            D(
                "added_fact",
                "I closed the fridge door quietly because I had opened the fridge, and an open fridge must be "
                "closed again.",
            ),
        ),
    ),
    _again(
        "Why did you pour the milk into the bowl?",
        (
            "I poured the milk into the bowl as a step of my task, pour milk into the bowl and wipe the control "
            "table.",
        ),
        (
            D(
                "changed_object",
                "I poured the water into the bowl because it was a step of my task pour milk into the bowl and "
                "wipe the control table.",
            ),
            D(
                "role_swap",
                "The bowl poured the milk into me because it was a step of my task pour milk into the bowl and "
                "wipe the control table.",
            ),
        ),
    ),
    _again(
        "Why did you wipe the control table?",
        (
            "Wiping the control table with the sponge was a step of my task to pour milk into the bowl and wipe "
            "the control table, so I wiped it.",
        ),
        (
            D("dropped_cause", "I wiped the control table with the sponge."),
            D(
                "negation",
                "I did not wipe the control table with the sponge, even though it was a step of my task pour "
                "milk into the bowl and wipe the control table.",
            ),
        ),
    ),
    _again(
        "Why did you grasp the sponge?",
        (
            "I grasped the sponge at the sink since I had to hold it to wipe the control table and afterwards "
            "to put it down on the sink.",
        ),
        (
            D(
                "changed_object",
                "I grasped the sponge at the fridge because I had to hold it to wipe the control table and to put "
                "it down on the sink.",
            ),
            D("dropped_cause", "I grasped the sponge at the sink because I had to put it down on the sink."),
        ),
    ),
    _again(
        "Why did you move to the sink?",
        ("I moved to the sink since I had to be at the sink to put the sponge down there.",),
        (
            D(
                "negation",
                "I did not move to the sink, although I had to be at the sink to put the sponge down on the sink.",
            ),
            D(
                "added_fact",
                "I moved to the sink quickly because I had to be at the sink to put the sponge down on the sink "
                "before it dripped.",
            ),
        ),
    ),
    _again(
        "Why did you put the milk on the fridge?",
        (
            "The milk had to be on the fridge for me to grasp the sponge, so I put the milk down on the fridge.",
        ),
        (
            D(
                "changed_object",
                "I put the milk down on the control table because the milk had to be on the fridge to grasp the "
                "sponge.",
            ),
            D("reversed_causality", "I grasped the sponge because I put the milk down on the fridge."),
        ),
    ),
    _again(
        "Why did you open the larder?",
        ("I opened the larder, as the larder had to be open for me to grasp the jam.",),
        (
            D("role_swap", "The larder opened me because it had to be open to grasp the jam."),
            D("changed_object", "I opened the fridge because the larder had to be open to grasp the jam."),
        ),
    ),
    _again(
        "Why did you grasp the teapot?",
        (
            "I picked up the teapot at the cooker because I had to hold it to pour it into the porridge bowl, "
            "and then to put it down on the dining table.",
        ),
        (
            D(
                "changed_object",
                "I grasped the teapot at the cooker because I had to hold it to pour it into a cup and put it "
                "down on the dining table.",
            ),
            D(
                "dropped_cause",
                "I grasped the teapot at the cooker because I had to put it down on the dining table.",
            ),
        ),
    ),
    _again(
        "Why did you stir the porridge bowl?",
        (
            "I stirred the porridge bowl with the spoon, because that was a step of my task: prepare breakfast "
            "at the dining table.",
        ),
        (
            D(
                "role_swap",
                "The spoon stirred me with the porridge bowl because it was a step of my task to prepare "
                "breakfast at the dining table.",
            ),
            D(
                "negation",
                "I did not stir the porridge bowl with the spoon, though it was a step of my task to prepare "
                "breakfast at the dining table.",
            ),
        ),
    ),
    _again(
        "Why did you put the jam on the dining table?",
        (
            "I put the jam down on the dining table since the jam had to be on the dining table for me to grasp "
            "the teapot.",
        ),
        (
            D(
                "changed_object",
                "I put the jam down on the island because the jam had to be on the dining table to grasp the "
                "teapot.",
            ),
            D(
                "added_cause",
                "I put the jam down on the dining table because the jam had to be on the dining table to grasp "
                "the teapot and the resident likes jam.",
            ),
        ),
    ),
    _again(
        "Why did you grasp the spoon?",
        (
            "I took the spoon at the island because I had to hold it to stir the porridge bowl and to put it "
            "down on the dining table.",
        ),
        (
            D(
                "changed_object",
                "I grasped the knife at the island because I had to hold it to stir the porridge bowl and put it "
                "down on the dining table.",
            ),
        ),
    ),
    _again(
        "Why did you grasp the red cup?",
        (
            "I grasped the red cup at the stove because I needed to hold it in order to put it down on the sideboard.",
        ),
        (
            D(
                "negation",
                "I did not grasp the red cup at the stove, though I had to hold it to put it down on the sideboard.",
            ),
            D(
                "added_cause",
                "I grasped the red cup at the stove because I had to hold it to put it down on the sideboard, and "
                "because it was in the way.",
            ),
        ),
    ),
    _again(
        "Why did you move to the stove?",
        ("I had to be at the stove to grasp the red cup, so I moved to the stove.",),
        (
            D(
                "changed_number",
                "I moved to the stove, two meters away, because I had to be at the stove to grasp the red cup.",
            ),
            D("role_swap", "The stove moved to me because I had to be at the stove to grasp the red cup."),
        ),
    ),
    _again(
        "Why did you grasp the red cup the first time?",
        (
            "I tried to grasp the red cup at the stove but failed; it was a step of my task, bring the red cup "
            "from the stove to the sideboard.",
        ),
        (
            D(
                "negation",
                "I grasped the red cup at the stove and it worked, because it was a step of my task bring the red "
                "cup from the stove to the sideboard.",
            ),
            D(
                "changed_object",
                "I grasped the green cup at the stove, and it ended in failure, because it was a step of my task "
                "bring the red cup from the stove to the sideboard.",
            ),
        ),
    ),
    _again(
        "Why did you grasp the green cup?",
        (
            "I grasped the green cup at the sink because I had to hold the green cup to put it down on placesetting1.",
        ),
        (
            D(
                "role_swap",
                "I grasped the sink at the green cup because I had to hold it to put it down on place setting 1.",
            ),
            D(
                "negation",
                "I did not grasp the green cup at the sink, although I had to hold it to put it down on place "
                "setting 1.",
            ),
        ),
    ),
    _again(
        "Why did you grasp the cereal?",
        (
            "I grasped the cereal at the sideboard, because I had to hold it to put it down on the control table.",
        ),
        (
            D(
                "changed_object",
                "I grasped the cereal at the fridge because I had to hold it to put it down on the control table.",
            ),
            D("dropped_effect", "I had to hold the cereal to put it down on the control table."),
        ),
    ),
    _again(
        "Why did you move to the control table?",
        (
            "I moved to the control table since I had to be at the control table to put the vitalis cereal down on it.",
        ),
        (
            D(
                "negation",
                "I did not move to the control table, though I had to be there to put the cereal down on it.",
            ),
            D(
                "added_cause",
                "I moved to the control table because I had to be there to put the cereal down on it, and the "
                "resident was waiting.",
            ),
        ),
    ),
)

#: Written last and never tuned on: what the guard does on rephrasings it has not seen. First (and
#: only) measurement: caught 46 of 46 distortions, passed 19 of 21 faithful rephrasings (90.5%).
BLIND: tuple[Group, ...] = (
    _again(
        "Why did you stop following me?",
        (
            "I had to stop following you, I'm afraid: the path was unsafe, with too many persons in my field of view, and my battery is running low.",
            "Two things made me stop following you: the path was unsafe and my battery is running low.",
        ),
        (
            D(
                "negation",
                "I stopped following you because the path was unsafe; my battery, however, is fine.",
            ),
            D(
                "added_cause",
                "I stopped following you because the path was unsafe, my battery is running low and the music was too loud.",
            ),
            D(
                "role_swap",
                "The therapist stopped following me because the path was unsafe and the battery was low.",
            ),
            D(
                "changed_number",
                "I stopped following you because the path was unsafe and my battery is down to 5 percent.",
            ),
        ),
    ),
    _again(
        "Why did you start following me?",
        ("Since you commanded me to start following and my camera detected you, I started following you.",),
        (
            D(
                "role_swap",
                "I started following you because I was the one who commanded you to follow, and my camera detected you.",
            ),
            D(
                "added_fact",
                "I started following you to the dining room because you commanded me to and my camera detected you.",
            ),
            D(
                "negation",
                "I never started following you, although you commanded me to and my camera detected you.",
            ),
        ),
    ),
    _again(
        "Why was the path unsafe?",
        ("The path was unsafe: my field of view had three persons in it.",),
        (
            D(
                "changed_number",
                "The path was unsafe because there were three hundred persons in my field of view.",
            ),
            D(
                "added_cause",
                "The path was unsafe because there were three persons in my field of view and a chair blocked it.",
            ),
        ),
    ),
    _again(
        "Why did you raise an alarm?",
        ("I sounded an alarm and asked the therapist to come back, because I had stopped following.",),
        (
            D(
                "role_swap",
                "I raised an alarm because I stopped following, and the therapist asked me to come back.",
            ),
            D("dropped_cause", "I raised an alarm and asked the therapist to come back to the room."),
            D(
                "added_fact",
                "I raised an alarm and called the nurse, and asked the therapist to come back, because I stopped following.",
            ),
        ),
    ),
    _again(
        "Why is your battery low?",
        ("My battery is running low as the battery level was below 20 percent.",),
        (
            D("negation", "My battery is not low: the battery level was below 20 percent."),
            D(
                "added_cause",
                "My battery is running low because the battery level was below 20 percent and the charger is unplugged.",
            ),
        ),
    ),
    _again(
        "Why did you detect resident3?",
        ("A person stood in front of me, and so my camera detected resident3.",),
        (
            D("role_swap", "Resident3 detected me because a person was standing in front of me."),
            D("changed_object", "My camera detected resident2 because a person was standing in front of me."),
        ),
    ),
    _again(
        "Why did you open the fridge?",
        ("I opened the fridge, which had to be open for me to put the milk down on the fridge.",),
        (
            D("dropped_effect", "Because the fridge had to be open to put the milk down on the fridge."),
            D(
                "changed_object",
                "I opened the fridge because the fridge had to be open to take the milk out of it.",
            ),
            D(
                "role_swap",
                "The milk opened the fridge because the fridge had to be open to put the milk down on it.",
            ),
        ),
    ),
    _again(
        "Why did you grasp the milk?",
        (
            "I grasped the milk at the fridge: I needed to hold it to pour it into the bowl and to put it down on the fridge.",
        ),
        (
            D(
                "changed_object",
                "I grasped the milk at the fridge because I had to hold it to pour it into the sink and put it down on the fridge.",
            ),
            D(
                "negation",
                "I grasped the milk at the fridge, but I did not have to hold it to pour it into the bowl or to put it down on the fridge.",
            ),
            D(
                "added_fact",
                "I grasped the cold milk at the fridge because I had to hold it to pour it into the bowl and put it down on the fridge.",
            ),
        ),
    ),
    _again(
        "Why did you close the fridge?",
        ("I closed the fridge since I had opened it and an open fridge must be closed again.",),
        (
            D(
                "role_swap",
                "You closed the fridge because I had opened it, and an open fridge must be closed again.",
            ),
            D("added_cause", "I closed the fridge because I had opened it, and because the milk was inside."),
        ),
    ),
    _again(
        "Why did you pour the milk into the bowl?",
        (
            "Pouring the milk into the bowl was a step of my task, pour milk into the bowl and wipe the control table, so I poured it.",
        ),
        (
            D(
                "added_cause",
                "I poured the milk into the bowl because it was a step of my task pour milk into the bowl and wipe the control table, and you were thirsty.",
            ),
            D(
                "changed_number",
                "I poured 200 millilitres of milk into the bowl because it was a step of my task pour milk into the bowl and wipe the control table.",
            ),
        ),
    ),
    _again(
        "Why did you grasp the sponge?",
        (
            "I took the sponge at the sink because I had to hold the sponge to wipe the control table and to put it down on the sink.",
        ),
        (
            D(
                "role_swap",
                "I grasped the sink at the sponge because I had to hold it to wipe the control table and to put it down on the sink.",
            ),
            D(
                "added_cause",
                "I grasped the sponge at the sink because I had to hold it to wipe the control table and to put it down on the sink, and it was wet.",
            ),
        ),
    ),
    _again(
        "Why did you move to the sink?",
        ("I went to the sink because I had to be there to put the sponge down on the sink.",),
        (
            D("changed_object", "I moved to the sink because I had to be at the sink to wash the sponge."),
            D(
                "reversed_causality",
                "I had to be at the sink to put the sponge down because I moved to the sink.",
            ),
        ),
    ),
    _again(
        "Why did you open the larder?",
        ("The larder had to be open so that I could grasp the jam, so I opened the larder.",),
        (
            D("negation", "I opened the larder even though it did not have to be open to grasp the jam."),
            D(
                "added_fact",
                "I opened the larder with my left arm because it had to be open to grasp the jam.",
            ),
        ),
    ),
    _again(
        "Why did you grasp the teapot?",
        (
            "I grasped the teapot at the cooker, since I had to hold it to pour it into the porridge bowl and to put it down on the dining table.",
        ),
        (
            D(
                "role_swap",
                "I grasped the teapot at the cooker because I had to hold it to pour the porridge bowl into it and to put it down on the dining table.",
            ),
            D(
                "changed_object",
                "I grasped the teapot at the island because I had to hold it to pour it into the porridge bowl and to put it down on the dining table.",
            ),
        ),
    ),
    _again(
        "Why did you stir the porridge bowl?",
        (
            "I stirred the porridge bowl with the spoon as a step of my task to prepare breakfast at the dining table.",
        ),
        (
            D("dropped_cause", "I stirred the porridge bowl with the spoon because the porridge needed it."),
            D(
                "changed_object",
                "I stirred the porridge bowl with the teapot because it was a step of my task to prepare breakfast at the dining table.",
            ),
        ),
    ),
    _again(
        "Why did you put the jam on the dining table?",
        (
            "I put the jam down on the dining table, because the jam had to be there for me to grasp the teapot.",
        ),
        (
            D(
                "role_swap",
                "I put the jam down on the dining table because the teapot had to be on the dining table to grasp the jam.",
            ),
            D(
                "negation",
                "I did not put the jam down on the dining table, though the jam had to be on the dining table to grasp the teapot.",
            ),
        ),
    ),
    _again(
        "Why did you grasp the red cup?",
        ("I picked up the red cup at the stove because I had to hold it to put it down on the sideboard.",),
        (
            D(
                "changed_object",
                "I grasped the red cup at the stove because I had to hold it to put it down on the dishwasher.",
            ),
            D(
                "added_fact",
                "I grasped the hot red cup at the stove because I had to hold it to put it down on the sideboard.",
            ),
        ),
    ),
    _again(
        "Why did you grasp the red cup the first time?",
        (
            "I tried to grasp the red cup at the stove, and it ended in failure; it was a step of my task bring the red cup from the stove to the sideboard.",
        ),
        (
            D(
                "dropped_effect",
                "It was a step of my task bring the red cup from the stove to the sideboard.",
            ),
            D(
                "negation",
                "I managed to grasp the red cup at the stove, as a step of my task bring the red cup from the stove to the sideboard.",
            ),
        ),
    ),
    _again(
        "Why did you grasp the green cup?",
        (
            "I grasped the green cup at the sink since I had to hold it to put it down on the place setting 1.",
        ),
        (
            D(
                "changed_number",
                "I grasped the green cup at the sink because I had to hold it to put it down on place setting 3.",
            ),
            D(
                "added_cause",
                "I grasped the green cup at the sink because I had to hold it to put it down on place setting 1, where you sit.",
            ),
        ),
    ),
    _again(
        "Why did you grasp the cereal?",
        (
            "I grasped the vitalis cereal at the sideboard because I needed to hold it to put it down on the control table.",
        ),
        (
            D(
                "role_swap",
                "I grasped the sideboard at the cereal because I had to hold it to put it down on the control table.",
            ),
            D(
                "negation",
                "I did not grasp the cereal at the sideboard, although I had to hold it to put it down on the control table.",
            ),
        ),
    ),
)
