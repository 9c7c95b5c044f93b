"""Escape data before it reaches the page: log strings are text, never markup.

viser renders GUI markdown with raw HTML enabled and unsanitised (``<script>``,
``<iframe srcdoc=...>`` and ``<style>`` included), so any string that comes from
a log, a map, a memory or a question must pass through :func:`md` before it is
put into markdown, or :func:`html_text` before it is put into an HTML snippet.

What is safe without escaping (viser renders these as plain text): GUI labels,
hints, dropdown options, slider marks, notifications and 3D scene labels.
Escaping those would show the backslashes and entities to the reader.
"""

from __future__ import annotations

import html
import re

__all__ = ["html_text", "md"]

#: HTML's special characters, as entities (markdown decodes entities back to text).
_ENTITIES = {"&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;"}
#: Every other ASCII punctuation mark: markdown may give it a meaning, a backslash takes it away.
_PUNCTUATION = frozenset("!#$%()*+,-./:;=?@[\\]^_`{|}~") - set(_ENTITIES)
#: Line breaks and other control characters would end a table row or list item.
_CONTROL = re.compile(r"[\x00-\x1f\x7f\u2028\u2029]+")
#: What GFM turns into a link with no markup at all: ``www.``, ``scheme://`` and ``name@host``.
#: A word joiner (U+2060, zero width) inside the trigger stops that; the text reads the same.
_AUTOLINK = re.compile(r"(?i)(?<=www)(?=\.)|(?<=:)(?=//)|(?=@)")
_WORD_JOINER = "\u2060"


def md(value: object) -> str:
    """``value`` as markdown that renders as exactly its text, on one line.

    HTML's special characters become entities, every other ASCII punctuation
    mark is backslash-escaped (no links, images, emphasis, code, tables or
    headings), control characters and line breaks become one space, and bare
    URLs and e-mail addresses are kept from turning into links. Not for use
    inside a code span (backticks show escapes verbatim).
    """
    text = _CONTROL.sub(" ", str(value))
    text = _AUTOLINK.sub(_WORD_JOINER, text)
    out = []
    for ch in text:
        if ch in _ENTITIES:
            out.append(_ENTITIES[ch])
        elif ch in _PUNCTUATION:
            out.append("\\" + ch)
        else:
            out.append(ch)
    return "".join(out)


def html_text(value: object) -> str:
    """``value`` as HTML text or a quoted attribute value (``&<>"'`` as entities)."""
    return html.escape(str(value), quote=True)
