"""Surface realization: an RDT chain becomes a sentence through the spatial templates.

Nested phrases follow the reference they pin down ("next to the bowl on the
control table"); a support goes without saying when a side of it is named;
the frame of a projective direction is said ("from where I stand").
"""

from __future__ import annotations

from collections.abc import Sequence

from review_app.errors import TemplateError

from .selection import RDTNode
from .templates import PARTS, PROJECTIVE, SUPPORT, SpatialTemplates, load_spatial_templates

__all__ = [
    "realize",
]


def realize(
    chain: Sequence[RDTNode], *, target_label: str, templates: SpatialTemplates | None = None
) -> tuple[str, str]:
    """Turn an RDT chain into (sentence, location phrase) through the templates."""
    tpl = templates or load_spatial_templates()
    if not chain:
        raise TemplateError("an RDT chain needs at least one node")

    def phrase(i: int) -> str:
        node = chain[i]
        ref = node.reference_noun + "".join(" " + p for p in phrases(i))
        if node.direction not in tpl.direction:
            raise TemplateError(f"{tpl.path}: no template for direction {node.direction!r}")
        text = tpl.render(
            tpl.direction[node.direction],
            f"[direction].{node.direction}",
            ref=ref,
            ref2=node.reference2_noun,
            distance_m=node.distance_m,
        )
        if node.direction in PROJECTIVE or node.direction in PARTS:
            text += tpl.frame.get(node.frame, "")
        return text

    def said_by_a_side(i: int) -> bool:
        """A support phrase goes without saying when a side of the same support is named."""
        node = chain[i]
        return node.direction in SUPPORT and any(
            n.direction in PARTS and n.reference == node.reference and n.describes == node.describes
            for n in chain
        )

    def phrases(slot: int) -> list[str]:
        return [phrase(i) for i, n in enumerate(chain) if n.describes == slot and not said_by_a_side(i)]

    location = tpl.join.join(phrases(-1))
    sentence = tpl.render(tpl.sentence["where"], "[sentence].where", target=target_label, location=location)
    return _capitalize(sentence), location


def _capitalize(text: str) -> str:
    return text[:1].upper() + text[1:]
