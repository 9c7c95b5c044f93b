"""Log strings reach the page as text: markdown and HTML escaping (review_app.viewer.markup).

A CommonMark parser with raw HTML on (what viser's markdown does) must give
back exactly the input text and no element at all. markdown-it-py comes with
viser (through rich). The browser side, GFM's bare-URL links included, is in
tests/test_app_hostile.py.
"""

from __future__ import annotations

import html

from hypothesis import given
from hypothesis import strategies as st
from markdown_it import MarkdownIt

from review_app.viewer.markup import html_text, md

HOSTILE = (
    '<iframe srcdoc="<script>parent.alert(document.domain)</script>">',
    "<script>alert('x')</script>",
    "<b id=pwned>bold</b>",
    "<style>body{display:none}</style>",
    "[click](http://evil.example/x)",
    "![img](http://evil.example/i.png)",
    "<http://evil.example>",
    "*em* __strong__ `code` ~~gone~~ # heading | pipe \\ back &amp; &lt;entity",
    "1. list\n- item\n> quote\n<!-- comment -->\n---",
)
WORD_JOINER = "\u2060"
_PARSER = MarkdownIt("commonmark", {"html": True}).enable("table")


def _shown(markdown: str) -> str:
    """What a reader sees of inline ``markdown``: the parser's HTML, which must hold no tag."""
    rendered = _PARSER.renderInline(markdown)
    assert "<" not in rendered, f"markup reached the page: {rendered!r}"
    return html.unescape(rendered).replace(WORD_JOINER, "")


def test_hostile_names_render_as_their_own_text():
    for name in HOSTILE:
        assert _shown(md(name)) == " ".join(name.split("\n"))


@given(st.text())
def test_any_text_renders_as_itself_on_one_line(text):
    expected = "".join(" " if ord(c) < 32 or ord(c) == 127 or c in "\u2028\u2029" else c for c in text)
    collapsed = _shown(md(text))
    # runs of control characters become one space; markdown keeps leading/trailing spaces of inline text
    assert collapsed.split() == expected.split()


def test_an_escaped_name_stays_in_its_table_cell():
    table = "| time | event |\n|---|---|\n| 1 s | " + md("a | b\n| c | d") + " |"
    rendered = _PARSER.render(table)
    assert rendered.count("<td>") == 2, rendered
    assert "a | b | c | d" in html.unescape(rendered)


def test_bare_urls_and_addresses_get_a_word_joiner_so_gfm_does_not_link_them():
    assert md("www.evil.example") == f"www{WORD_JOINER}\\.evil\\.example"
    assert md("https://evil.example") == f"https\\:{WORD_JOINER}\\/\\/evil\\.example"
    assert md("me@evil.example") == f"me{WORD_JOINER}\\@evil\\.example"
    assert md("I moved 1.5 m.") == "I moved 1\\.5 m\\."


def test_html_text_escapes_quotes_for_attributes():
    assert html_text('"><script>x</script>') == "&quot;&gt;&lt;script&gt;x&lt;/script&gt;"
    assert html_text("it's") == "it&#x27;s"
