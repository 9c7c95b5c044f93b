"""Retake the README's screenshot (docs/screenshot.png): the review page on the bundled demo.

    .venv/bin/python scripts/screenshot.py [--out docs/screenshot.png]

Serves the demo, opens it in headless Debian chromium (1400 x 900), plays to a segment that
moves an object (its base path, TCP trail and the object outlined and labelled), frames it,
and closes viser's "Software WebGL rendering detected" notice before the shot: headless
chromium renders WebGL in software, which viser warns about in a corner of the page. The
script refuses to write a shot that still shows the notice.
"""

from __future__ import annotations

import argparse
import shutil
import socket
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

from app_clients import CHROMIUM_ARGS  # noqa: E402  (the browser tests' flags)

NOTICE = "Software WebGL rendering detected"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait_for(predicate, what: str, timeout: float = 120.0) -> None:
    deadline = time.time() + timeout
    while time.time() < deadline:
        if predicate():
            return
        time.sleep(0.05)
    raise SystemExit(f"screenshot: timed out waiting for {what}")


def _close_notices(page) -> None:
    """Close viser's notifications (the software-WebGL notice among them) and wait until they are gone."""
    notice = page.get_by_text(NOTICE)
    try:
        notice.first.wait_for(timeout=8_000)  # it comes once the page has probed WebGL
    except Exception:
        return  # a page with hardware WebGL shows none
    for close in page.locator(".mantine-Notification-root .mantine-Notification-closeButton").all():
        close.click()
    _wait_for(lambda: notice.count() == 0, "the notice to close", timeout=10)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "screenshot.png")
    args = parser.parse_args()
    chromium = shutil.which("chromium") or "/usr/bin/chromium"
    if not Path(chromium).exists():
        raise SystemExit("screenshot: Debian chromium is not installed (apt-get install chromium)")
    from playwright.sync_api import sync_playwright

    from review_app.paths import demo_episode_path
    from review_app.viewer import load_review, serve

    inputs = load_review(episode_file=demo_episode_path(), memory_path=None, episode_id=None)
    app = serve(inputs, host="127.0.0.1", port=_free_port())
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=chromium, args=CHROMIUM_ARGS)
            page = browser.new_page(viewport={"width": 1400, "height": 900})
            page.set_default_timeout(120_000)
            page.goto(f"http://127.0.0.1:{app.server.get_port()}")
            page.get_by_text("semantic E", exact=True).wait_for()
            _wait_for(lambda: app.sessions, "the tab's session")
            session = next(iter(app.sessions.values()))
            _wait_for(lambda: session.narrated_query is not None, "the first narration")
            moving = [  # the hand carrying an object
                k
                for k, seg in enumerate(session.segments)
                if seg.highlight
                and seg.highlight.objects
                and seg.highlight.tcp_span
                and seg.highlight.tcp_span[1] - seg.highlight.tcp_span[0] > 0.5
            ]
            k = moving[0] if moving else 1
            seg = session.segments[k]
            # into the segment, as a reviewer playing it would be: the current line marked
            session.seek(seg.t_start + 0.6 * (seg.t_stop - seg.t_start))
            _wait_for(lambda: session.current == k, "the segment under the playhead")
            page.get_by_role("button", name="frame this segment").click()
            _close_notices(page)
            page.wait_for_timeout(3_000)  # viser fades the scene in; let the camera settle
            if page.get_by_text(NOTICE).count():
                raise SystemExit("screenshot: the software-WebGL notice is still on the page")
            args.out.parent.mkdir(parents=True, exist_ok=True)
            page.screenshot(path=str(args.out))
            browser.close()
    finally:
        app.stop()
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
