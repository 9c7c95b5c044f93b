"""Lazy public faces: a package's ``__init__`` names what it offers and imports it on first use.

A stage's face re-exports names from its modules. Importing every module when the
package is imported makes a short command pay for the whole stage (``review-app ask``
would load Pinocchio through the memory's grasp segmentation). :func:`lazy_face` gives
the package a PEP 562 ``__getattr__`` that imports a name's module the first time the
name is used, so ``from review_app.memory import Memory`` loads only the store.
The face keeps its ``__all__`` and, under ``TYPE_CHECKING``, the same imports for
type checkers and the architecture test.
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Mapping, Sequence
from typing import Any

__all__ = ["lazy_face"]


def lazy_face(
    package: str, sources: Mapping[str, Sequence[str]], public: Sequence[str]
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """``__getattr__`` and ``__dir__`` for ``package``, whose ``sources`` map ``.module`` to its names.

    Args:
        package: the package's ``__name__``.
        sources: each relative module (``".store"``) and the public names it defines.
        public: the package's ``__all__``; it must list exactly the names in ``sources``.

    Raises:
        ValueError: a name is listed twice, or ``public`` and ``sources`` disagree (a
            face that would fail only when the forgotten name is first used).
    """
    where: dict[str, str] = {}
    for module, names in sources.items():
        for name in names:
            if name in where:
                raise ValueError(f"{package}: {name!r} is listed under both {where[name]} and {module}")
            where[name] = module
    if set(where) != set(public):
        missing = sorted(set(public) - set(where))
        extra = sorted(set(where) - set(public))
        raise ValueError(f"{package}: __all__ and the lazy face disagree: missing {missing}, extra {extra}")

    def __getattr__(name: str) -> Any:
        module = where.get(name)
        if module is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(module, package), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted(set(where) | set(vars(sys.modules[package])))

    return __getattr__, __dir__
