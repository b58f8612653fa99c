"""The web app in a real browser: Playwright driving Debian's Chromium (headless) against the server
started on a free loopback port. Screenshots go to ``test-artifacts/web/``.

Chromium comes from Debian (``bin/test.d/chromium.sh`` installs it); Playwright's own browser
download is never used.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from .conftest import LiveServer

pytestmark = [pytest.mark.browser]

ARTIFACTS = Path(os.environ.get("OCEANCHAT_TEST_ARTIFACTS", Path(__file__).resolve().parents[2] / "test-artifacts")) / "web"
CHROMIUM_ARGS = [
    "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    # WebGL on the CPU (SwiftShader) for the three.js view
    "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
    "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic",
]


def _chromium() -> str:
    path = shutil.which("chromium") or "/usr/bin/chromium"
    if not Path(path).exists():
        pytest.fail("Debian's chromium is not installed: run bin/test (bin/test.d/chromium.sh installs it)")
    return path


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=_chromium(), headless=True, args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture
def page(browser: Any, live_server: LiveServer, request: pytest.FixtureRequest) -> Iterator[Any]:
    ctx = browser.new_context(viewport={"width": 1400, "height": 900})
    pg = ctx.new_page()
    console: list[str] = []
    pg.on("console", lambda m: console.append(f"{m.type}: {m.text}"))
    pg.on("pageerror", lambda e: console.append(f"pageerror: {e}"))
    pg.goto(live_server.url + "/")
    pg.wait_for_function("() => window.__oceanchat && window.__oceanchat.state && "
                         "document.querySelector('#connection-status').textContent.toLowerCase().includes('connected')"
                         " && !document.querySelector('#connection-status').textContent.toLowerCase().includes('dis')",
                         timeout=30_000)
    pg.wait_for_function("() => document.querySelectorAll('#scenario-select option').length > 0", timeout=30_000)
    yield pg
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    pg.screenshot(path=str(ARTIFACTS / f"{request.node.name}-end.png"))
    (ARTIFACTS / f"{request.node.name}-console.txt").write_text("\n".join(console))
    ctx.close()
    errors = [c for c in console if c.startswith("pageerror")]
    assert not errors, errors


def _send_command(page: Any, text: str) -> None:
    page.fill("#command-input", text)
    page.press("#command-input", "Enter")


@pytest.mark.slow
def test_pilot_through_the_canyon_from_the_page(page: Any) -> None:
    page.select_option("#scenario-select", "canyon-short-v0")
    page.fill("#seed-input", "0")
    page.select_option("#pipeline-select", "ltm")
    page.select_option("#speed-select", "0")
    _send_command(page, "navigate through the canyon")
    page.wait_for_selector("#confirm-btn:enabled", timeout=60_000)
    assert "canyon" in page.inner_text("#interpretation").lower()
    assert page.locator("#chat-log .msg.user").count() >= 1
    page.wait_for_function("() => window.__oceanchat.world !== null && window.__oceanchat.world !== undefined")
    page.screenshot(path=str(_artifact("canyon-interpreted.png")))
    page.click("#confirm-btn")
    page.wait_for_function("() => window.__oceanchat.telemetryCount > 3", timeout=120_000)
    page.wait_for_selector("#stop-btn:enabled", timeout=10_000)
    page.wait_for_selector("#task-list li[data-status='active']", timeout=60_000)
    page.screenshot(path=str(_artifact("canyon-flying.png")))
    page.wait_for_selector("#outcome[data-outcome]", timeout=600_000)
    assert page.get_attribute("#outcome", "data-outcome") == "success"
    assert "success" in page.inner_text("#outcome").lower()
    assert page.locator("#task-list li[data-status='done']").count() > 0
    # the vehicle reached the exit: its last true position is within the success radius of it
    dist = page.evaluate("""() => {
        const t = window.__oceanchat.lastTelemetry, w = window.__oceanchat.world;
        const p = t.true_position_ned_m, x = w.exit_ne_m;
        return Math.hypot(p[0] - x[0], p[1] - x[1]);
    }""")
    assert dist < 30.0, dist
    assert page.locator("#event-log > *").count() > 0
    assert page.get_attribute("#camera-rgb", "src").startswith("data:image/png;base64,")
    page.screenshot(path=str(_artifact("canyon-success.png")))


def test_an_ambiguous_command_gets_a_question_the_user_answers(page: Any) -> None:
    page.select_option("#scenario-select", "reef-survey-v0")
    _send_command(page, "go to the reef")
    page.wait_for_selector("#chat-log .msg.question", timeout=60_000)
    question = page.inner_text("#chat-log .msg.question")
    assert "reef-north" in question and "reef-east" in question
    _send_command(page, "the northern one")
    page.wait_for_selector("#confirm-btn:enabled", timeout=60_000)
    assert "reef-north" in page.inner_text("#interpretation")
    page.screenshot(path=str(_artifact("reef-answered.png")))
    page.click("#cancel-btn")
    page.wait_for_selector("#confirm-btn:disabled", timeout=10_000)


def test_a_malformed_websocket_message_does_not_kill_the_session(page: Any) -> None:
    page.evaluate("() => window.__oceanchat.ws.send('{this is not json')")
    page.wait_for_selector("#chat-log .msg.error", timeout=20_000)
    assert "json" in page.inner_text("#chat-log .msg.error").lower()
    page.evaluate("() => window.__oceanchat.ws.send(JSON.stringify({type: 'start', command: 'x', seed: -1}))")
    page.wait_for_function("() => document.querySelectorAll('#chat-log .msg.error').length >= 2", timeout=20_000)
    # still the same, working session
    page.select_option("#scenario-select", "canyon-short-v0")
    _send_command(page, "navigate through the canyon")
    page.wait_for_selector("#confirm-btn:enabled", timeout=60_000)
    assert "disconnected" not in page.inner_text("#connection-status").lower()


def test_the_3d_view_renders_and_toggles_between_known_and_true(page: Any) -> None:
    page.select_option("#scenario-select", "canyon-short-v0")
    _send_command(page, "navigate through the canyon")
    page.wait_for_selector("#confirm-btn:enabled", timeout=60_000)
    assert page.locator("#view3d canvas").count() == 1, "no WebGL canvas: the 3-D view did not start"
    before = page.get_attribute("#view-toggle", "data-view")
    page.click("#view-toggle")
    after = page.get_attribute("#view-toggle", "data-view")
    assert {before, after} == {"known", "true"}
    page.screenshot(path=str(_artifact("view-toggled.png")))


def _artifact(name: str) -> Path:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    return ARTIFACTS / name


@pytest.mark.slow
def test_photos_appear_in_the_chat_and_the_operators_tasks_in_the_panel(page: Any) -> None:
    page.select_option("#scenario-select", "reef-survey-v0")
    page.fill("#seed-input", "0")
    page.select_option("#pipeline-select", "ltm")
    page.select_option("#speed-select", "0")
    _send_command(page, "take a photo, then turn right 90 degrees")
    page.wait_for_selector("#confirm-btn:enabled", timeout=60_000)
    page.click("#confirm-btn")
    page.wait_for_selector("#chat-log .msg.photo img.chat-photo", timeout=120_000)
    ok = page.evaluate("""() => { const i = document.querySelector('#chat-log img.chat-photo');
        return i.complete && i.naturalWidth > 0 ? i.naturalWidth : 0; }""")
    assert ok == 320, ok
    page.wait_for_selector("#outcome[data-outcome]", timeout=300_000)
    goal = page.locator("#task-list li.goal-task")
    assert goal.count() == 2
    assert [goal.nth(k).get_attribute("data-status") for k in range(2)] == ["done", "done"]
    assert page.get_attribute("#outcome", "data-outcome") == "success"
    page.screenshot(path=str(_artifact("photo-in-chat.png")))
