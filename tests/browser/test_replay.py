"""replay.html in headless Chromium: it loads from file:// with no console error, its scene holds
the robot's links and four feet, the slider at the push shows the push arrow (and not before or
after), a walking run's touch-down puts the fourth foot back in the support polygon, play moves
time on, and the WebGL canvas is really drawn (a screenshot of many colours).

Run by `make test-replay`, which builds the CLI first. Chromium is Debian's (`apt-get install
chromium`; .ci/run installs it): a missing browser fails the test, it is not skipped. Set
REPLAY_SCREENSHOTS=DIR to keep the screenshots there as small palette PNGs
(`make replay-screenshots` writes the README's into docs/figures/).
"""

import os
import shutil
import subprocess
from pathlib import Path

import pytest
from PIL import Image
from playwright.sync_api import sync_playwright

REPO = Path(__file__).resolve().parents[2]
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
QUADBAL = Path(os.environ.get("QUADBAL_BIN", TARGET / "release" / "quadbal"))
# Headless without a GPU: --disable-gpu leaves WebGL to SwiftShader (through ANGLE). Chromium
# 148 falls back to it by itself; the last two flags ask for it, so the test does not rest on
# that automatic fallback, which upstream has deprecated.
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
]
VIEWPORT = {"width": 960, "height": 600}


def chromium_path():
    path = os.environ.get("CHROMIUM") or shutil.which("chromium") or shutil.which("chromium-browser")
    if not path:
        pytest.fail(
            "no chromium on PATH (Debian: apt-get install -y --no-install-recommends chromium; "
            "or set CHROMIUM)"
        )
    return path


def simulate(out, *args):
    if not QUADBAL.exists():
        pytest.fail(f"{QUADBAL} is missing: cargo build --release -p quadbal-cli")
    subprocess.run(
        [str(QUADBAL), "simulate", *args, "--no-plots", "--out", str(out)],
        check=True,
        capture_output=True,
    )
    page = out / "replay.html"
    assert page.exists()
    return page


@pytest.fixture(scope="module")
def browser():
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=chromium_path(), args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("replay")
    return {
        "standing-push": simulate(root / "standing", "standing-push"),
        "walking-push": simulate(root / "walking", "walking-push", "--plant", "compliant"),
    }


class Page:
    """One replay open in a tab, with every console error and page error collected."""

    def __init__(self, browser, path):
        self.errors = []
        self.path = path
        self.page = browser.new_page(viewport=VIEWPORT)
        self.page.on(
            "console",
            lambda m: self.errors.append(f"console.{m.type}: {m.text}") if m.type == "error" else None,
        )
        self.page.on("pageerror", lambda e: self.errors.append(f"page error: {e}"))
        # Nothing may be fetched from outside the file.
        self.requests = []
        self.page.on(
            "request", lambda r: None if r.url.startswith(("file:", "data:", "blob:")) else self.requests.append(r.url)
        )
        self.page.goto(path.as_uri())
        self.page.wait_for_function("window.quadbalReplay && window.quadbalReplay.ready", timeout=30000)

    def js(self, expression):
        return self.page.evaluate(expression)

    def seek(self, t):
        return self.js(f"window.quadbalReplay.seek({t})")

    def state(self):
        return self.js("window.quadbalReplay.state()")

    def screenshot(self, name):
        """Saves a screenshot beside the replay (in $REPLAY_SCREENSHOTS if set) and returns it."""
        keep = os.environ.get("REPLAY_SCREENSHOTS")
        directory = Path(keep) if keep else self.path.parent
        directory.mkdir(parents=True, exist_ok=True)
        path = directory / name
        self.page.screenshot(path=str(path))
        image = Image.open(path).convert("RGB")
        # A palette PNG: the README's figures stay small.
        image.convert("P", palette=Image.ADAPTIVE, colors=256).save(path, optimize=True)
        return image

    def close(self):
        assert not self.errors, "\n".join(self.errors)
        assert not self.requests, f"the page fetched {self.requests}"
        self.page.close()


def assert_drawn(image):
    """The WebGL canvas was rendered: the 3-D view (above the control bar) has many colours,
    not the flat background a failed context leaves."""
    view = image.crop((0, 90, image.width, image.height - 70))
    colours = view.getcolors(maxcolors=1 << 20)
    assert colours is not None and len(colours) > 200, f"{len(colours or [])} colours"
    background = max(colours)[1]
    share = max(colours)[0] / (view.width * view.height)
    assert share < 0.9, f"{share:.0%} of the view is {background}"


def test_standing_push_loads_and_shows_the_push(browser, runs):
    p = Page(browser, runs["standing-push"])
    counts = p.js("window.quadbalReplay.counts")
    assert counts["links"] == 12 and counts["feet"] == 4
    meta = p.js("window.quadbalReplay.data.meta")
    push = meta["push"]
    assert push is not None
    state = p.state()
    assert state["linksInScene"] == 12 and state["feetInScene"] == 4

    assert p.seek(0.2) == pytest.approx(0.2)
    assert not p.state()["pushVisible"]
    # The push at its peak: the force is constant, the body's speed largest at its end.
    peak = push["end"] - 0.01
    assert p.seek(peak) == pytest.approx(peak)
    state = p.state()
    assert state["pushVisible"], state
    assert state["stanceFeet"] == 4 and state["forceArrowsVisible"] == 4
    assert state["supportVertices"] == 4 and state["copVisible"]
    p.js("window.quadbalReplay.view(-1.35, 0.32, 5.0)")
    assert_drawn(p.screenshot("replay-standing-push.png"))
    assert p.seek(push["end"] + 0.2) > push["end"]
    assert not p.state()["pushVisible"]

    # Play moves time on; pause stops it.
    p.seek(0.0)
    p.js("window.quadbalReplay.play()")
    p.page.wait_for_timeout(400)
    p.js("window.quadbalReplay.pause()")
    assert p.state()["t"] > 0.0
    p.close()


def test_walking_push_shows_the_swing_and_the_touchdown(browser, runs):
    p = Page(browser, runs["walking-push"])
    meta = p.js("window.quadbalReplay.data.meta")
    (lift_off, leg), = meta["events"]["liftoff"]
    (touchdown, leg_down), = meta["events"]["touchdown"]
    assert leg == leg_down == 0  # LF
    # During the swing: three feet in stance, a triangle, the push arrow while it acts.
    p.seek(meta["push"]["start"] + 0.05)
    state = p.state()
    assert state["stanceFeet"] == 3 and state["supportVertices"] == 3 and state["pushVisible"]
    # At the touch-down, on its own frame: four feet again.
    assert p.seek(touchdown) == pytest.approx(touchdown)
    state = p.state()
    assert state["stanceFeet"] == 4 and state["supportVertices"] == 4
    assert not state["pushVisible"]
    p.js("window.quadbalReplay.view(-1.05, 0.38, 5.0)")
    assert_drawn(p.screenshot("replay-walking-push.png"))
    p.close()


def test_a_console_error_fails_the_page_check(browser, tmp_path):
    # The check above would pass vacuously if errors were not seen: a page that logs one.
    page = tmp_path / "broken.html"
    page.write_text(
        "<!DOCTYPE html><script>console.error('broken');"
        "window.quadbalReplay = { ready: true };</script>"
    )
    p = Page(browser, page)
    with pytest.raises(AssertionError, match="console.error: broken"):
        p.close()
    p.page.close()
