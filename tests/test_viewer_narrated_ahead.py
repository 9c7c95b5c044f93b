"""The other E levels of a tab's query are narrated before the reviewer asks for them.

Over real websockets with a headless client (no browser): once a tab has narrated its
query, the app narrates the same range and objects at the E slider's other levels (A and S
as they are) in the background, so that moving E shows a narration already made, and the
same one the narrator gives for those levels when asked directly. No timing is asserted.
"""

from __future__ import annotations

import pytest
from app_clients import HeadlessClient, serve_demo, wait_for


@pytest.fixture(scope="module")
def app():
    running = serve_demo()
    yield running
    running.stop()


def test_the_e_sliders_other_levels_are_narrated_ahead_and_shown_as_the_narrator_says(app):
    client = HeadlessClient(app.server.get_port())
    try:
        wait_for(lambda: app.sessions, "the tab's session")
        session = next(iter(app.sessions.values()))
        wait_for(lambda: session.narrated_query is not None, "the first narration")
        t_from, t_to, objects, (e, a, s) = session.query()
        others = [(t_from, t_to, objects, (level, a, s)) for level in (1, 2, 3) if level != e]
        wait_for(lambda: all(app.has_narrated(q) for q in others), "the other E levels narrated ahead")
        # only the E slider's levels: another A is not narrated until asked for
        other_a = 1 if a != 1 else 2
        assert not app.has_narrated((t_from, t_to, objects, (e, other_a, s)))
        for query in others:
            level = query[3][0]
            session.set_levels(level, a, s)
            direct = app.narration.narrate(t_from, t_to, objects, (level, a, s))
            assert [seg.text for seg in session.segments] == [seg.text for seg in direct]
            assert session.narrated_query == query
    finally:
        client.close()
