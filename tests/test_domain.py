"""The action domain: one data file, one loader, clear errors naming file and field."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from review_app.domain import Condition, default_domain_path, load_domain
from review_app.errors import DataFileError, UnknownNameError

PAPER_ACTIONS = {
    "move",
    "grasp",
    "put-down",
    "open",
    "close",
    "pour",
    "shift-left",
    "shift-right",
    "stir",
    "wipe",
}

ROLES = """
[roles]
agent = { kind = "agent", means = "who acts" }
hand = { kind = "hand" }
location = { kind = "facility" }
object = { kind = "object" }
"""


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "domain.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_bundled_domain_has_the_paper_actions_with_their_roles() -> None:
    domain = load_domain()
    # the paper's actions, and ALFRED's switch and slice (heat, cool, clean are tasks of these)
    assert set(domain.names) == PAPER_ACTIONS | {"switch-on", "switch-off", "slice"}
    assert domain.schema("switch-on").parameters == ("agent", "hand", "location")
    assert domain.path == default_domain_path()
    assert domain.schema("move").parameters == ("agent", "from", "to")
    assert domain.schema("pour").parameters == ("agent", "hand", "location", "object", "target")
    assert domain.roles_of_kind("facility") == ("location", "from", "to")
    assert domain.roles_of_kind("object") == ("object", "target")
    assert "picked" in domain.verbs["grasp"] and domain.verbs["grasp"][0] == "grasp"
    for schema in domain.actions.values():  # every ?variable names one of the action's parameters
        for condition in (*schema.preconditions, *schema.effects, *schema.demands):
            assert set(condition.variables) <= set(schema.parameters), (schema.name, str(condition))


def test_roles_by_meaning_and_by_position() -> None:
    domain = load_domain()
    assert domain.roles("grasp", 4) == ("agent", "hand", "location", "object")
    assert domain.roles("grasp", 5) == ("agent", "hand", "location", "object", "parameter5")
    assert domain.roles("juggle", 2) == ("parameter1", "parameter2")
    with pytest.raises(UnknownNameError, match=r"unknown action 'juggle'; known actions: close, grasp"):
        domain.schema("juggle")
    with pytest.raises(UnknownNameError, match="unknown role kind 'room'"):
        domain.roles_of_kind("room")


def test_conditions_are_typed_and_ground_with_bindings() -> None:
    grasp = load_domain().schema("grasp")
    assert grasp.preconditions[0] == Condition(False, "at", ("?location",))
    holding, not_free = grasp.effects[0], grasp.effects[1]
    assert str(not_free) == "not free(?hand)" and not_free.negated
    assert holding.ground({"hand": "right", "object": "cup"}) == "holding(right, cup)"
    assert holding.ground({"hand": "right"}) is None


def test_a_changed_file_is_read_again(tmp_path: Path) -> None:
    path = _write(tmp_path, ROLES + '[actions.wave]\nparameters = ["agent", "hand"]\n')
    assert load_domain(path).names == ("wave",)
    path.write_text(ROLES + '[actions.nod]\nparameters = ["agent"]\nverbs = ["nodded"]\n', encoding="utf-8")
    os.utime(path, ns=(1, 10**18))
    assert load_domain(path).verbs == {"nod": ["nod", "nodded"]}


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("x = [", "not valid TOML"),
        ('[actions.wave]\nparameters = ["agent"]\n', "needs a [roles] table"),
        ('[roles]\nagent = { kind = "robot" }\n', "[roles] agent: field 'kind' must be one of agent, hand"),
        ('[roles]\nagent = { kind = "agent", colour = 1 }\n', "unknown field(s) colour; valid: kind, means"),
        (ROLES, "needs an [actions.NAME] table per action"),
        (ROLES + "[actions.wave]\nverbs = []\n", "[actions.wave]: needs 'parameters'"),
        (
            ROLES + '[actions.wave]\nparameters = ["agent", "arm"]\n',
            "parameter 'arm' is not a role of [roles]",
        ),
        (ROLES + '[actions.wave]\nparameters = ["hand", "hand"]\n', "names a role twice"),
        (
            ROLES + "[actions.wave]\nparameters = [1]\n",
            "field 'parameters' must be a list of non-empty strings",
        ),
        (
            ROLES + '[actions.wave]\nparameters = ["agent"]\nverb = ["waved"]\n',
            "unknown field(s) verb; valid: parameters, preconditions, effects, demands, verbs",
        ),
        (
            ROLES + '[actions.wave]\nparameters = ["agent"]\npreconditions = ["at location"]\n',
            "[actions.wave] preconditions: bad condition 'at location'",
        ),
        (
            ROLES + '[actions.wave]\nparameters = ["agent"]\npreconditions = ["not at(?agent)"]\n',
            "only effects may say 'not'",
        ),
        (
            ROLES + '[actions.wave]\nparameters = ["agent"]\neffects = ["waved(?hand)"]\n',
            "[actions.wave] effects: 'waved(?hand)' uses ?hand; the parameters are agent",
        ),
    ],
)
def test_malformed_domain_is_refused_naming_file_and_field(tmp_path: Path, text: str, message: str) -> None:
    path = _write(tmp_path, text)
    with pytest.raises(DataFileError) as caught:
        load_domain(path)
    assert str(caught.value).startswith(str(path)), caught.value
    assert message in str(caught.value)


def test_missing_domain_file_is_named(tmp_path: Path) -> None:
    with pytest.raises(DataFileError, match="action domain file not found: .*nowhere.toml"):
        load_domain(tmp_path / "nowhere.toml")
