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


def _confirm_on_reef(page: Any, command: str) -> None:
    """Say ``command`` on reef-survey-v0 seed 0 (ltm, as fast as it goes) and confirm it."""
    page.select_option("#scenario-select", "reef-survey-v0")
    page.fill("#seed-input", "0")
    page.select_option("#pipeline-select", "ltm")
    page.select_option("#speed-select", "0")
    _send_command(page, command)
    page.wait_for_selector("#confirm-btn:enabled", timeout=60_000)
    page.click("#confirm-btn")


@pytest.mark.slow
def test_pilot_through_the_canyon_from_the_page(page: Any) -> None:
    page.select_option("#scenario-select", "canyon-short-v0")
    page.fill("#seed-input", "0")
    page.select_option("#pipeline-select", "ltm")
    page.select_option("#speed-select", "0")
    _send_command(page, "navigate through the canyon")
    page.wait_for_selector("#confirm-btn:enabled", timeout=60_000)
    assert "canyon" in page.inner_text("#interpretation").lower()
    assert "language: offline" in page.inner_text("#interpretation")  # the layer that really answered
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
    assert page.locator("#view3d canvas.view3d-canvas").count() == 1, "no WebGL canvas: the 3-D view did not start"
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
    _confirm_on_reef(page, "take a photo, then turn right 90 degrees")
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


def test_the_outcome_lists_the_operators_limits_with_their_verdicts(page: Any) -> None:
    _confirm_on_reef(page, "move forward 30 m at one knot, no deeper than 20 m")
    page.wait_for_selector("#outcome[data-outcome]", timeout=300_000)
    assert page.get_attribute("#outcome", "data-outcome") == "success"
    limits = page.locator("#outcome .outcome-limits li.limit")
    assert limits.count() == 2
    got = {limits.nth(k).get_attribute("data-constraint"): limits.nth(k) for k in range(2)}
    assert set(got) == {"max_depth_m", "speed_m_s"}
    assert all(li.get_attribute("data-verified") == "1" for li in got.values())
    assert "No deeper than 20 m" in got["max_depth_m"].inner_text()
    assert "kept" in got["speed_m_s"].inner_text() and "true speed through the water" in got["speed_m_s"].inner_text()
    # the same summary with the depth limit broken, as the evaluator would report it: the page says so
    page.evaluate("""() => { const h = window.__oceanchat;
        const s = structuredClone(h.messages.filter(m => m.type === 'outcome').at(-1).summary);
        s.outcome = 'constraint_violated'; s.success = false;
        const c = s.constraints.find(c => c.constraint === 'max_depth_m'); c.verified = false;
        c.verification = 'deepest true depth 23.0 m against the limit 20 m';
        h.handle({type: 'outcome', summary: s}); }""")
    assert page.get_attribute("#outcome", "data-outcome") == "constraint_violated"
    assert "Limit broken" in page.inner_text("#outcome")
    broken = page.locator('#outcome li.limit[data-verified="0"]')
    assert broken.count() == 1 and "NOT kept" in broken.inner_text() and "23.0 m" in broken.inner_text()
    page.locator("#outcome").screenshot(path=str(_artifact("outcome-limits.png")))


# ------------------------------------------------------------------------------------ issue 14

def _labels(page: Any) -> list[str]:
    return page.evaluate("() => [...document.querySelectorAll('.view3d-labels .label3d')].map(e => e.firstChild.textContent)")


def _interpret(page: Any, scenario: str, command: str) -> None:
    page.select_option("#scenario-select", scenario)
    _send_command(page, command)
    page.wait_for_selector("#confirm-btn:enabled", timeout=60_000)
    page.wait_for_function(f"() => window.__oceanchat.world && window.__oceanchat.world.scenario === '{scenario}'",
                           timeout=30_000)


def test_labels_are_removed_on_a_scenario_switch(page: Any) -> None:
    _interpret(page, "canyon-short-v0", "navigate through the canyon")
    first = _labels(page)
    assert first.count("Entry") == 1 and first.count("Exit") == 1
    _interpret(page, "reef-survey-v0", "go to the glider")
    reef = _labels(page)
    assert "Exit" not in reef and "Entry" not in reef, reef
    assert {"glider", "wreck", "reef-north", "reef-east", "warship"} <= set(reef)
    # the reef's uniform current: a few thin arrows, not the server's whole grid
    sent = page.evaluate("() => window.__oceanchat.world.currents.length")
    drawn = page.evaluate("() => window.__oceanchat.scene3d.stats().currents")
    assert sent > 16 and 0 < drawn <= 16, (sent, drawn)
    page.screenshot(path=str(_artifact("switch-to-reef.png")))
    # labels in view sit inside it and clear of the toolbar (those out of view are clipped away)
    bad = page.evaluate("""() => { const v = document.querySelector('#view3d').getBoundingClientRect();
        const bar = document.querySelector('#view3d-toolbar').getBoundingClientRect();
        return [...document.querySelectorAll('.view3d-labels .label3d')].filter(e => e.style.display !== 'none')
          .map(e => [e.firstChild.textContent, e.getBoundingClientRect()])
          .filter(([_, r]) => r.right > v.left && r.left < v.right && r.bottom > v.top && r.top < v.bottom)
          .filter(([_, r]) => r.left < v.left || r.right > v.right || r.bottom > v.bottom || r.top < bar.bottom - 2)
          .map(([t, r]) => [t, r.left, r.top, r.right, r.bottom]); }""")
    assert not bad, bad
    _interpret(page, "canyon-short-v0", "navigate through the canyon")
    back = _labels(page)
    assert back.count("Entry") == 1 and back.count("Exit") == 1, back
    assert "glider" not in back
    # one vehicle label, whatever happened before
    assert back.count("vehicle") == 1


def test_a_narrow_window_keeps_every_control_in_view(browser: Any, live_server: LiveServer) -> None:
    ctx = browser.new_context(viewport={"width": 1024, "height": 700})
    pg = ctx.new_page()
    pg.goto(live_server.url + "/")
    pg.wait_for_function("() => document.querySelectorAll('#scenario-select option').length > 0", timeout=30_000)
    pg.wait_for_function("() => document.querySelector('#connection-status').dataset.state === 'connected'",
                         timeout=30_000)
    pg.select_option("#scenario-select", "canyon-short-v0")
    pg.fill("#command-input", "navigate through the canyon")
    pg.press("#command-input", "Enter")
    pg.wait_for_selector("#confirm-btn:enabled", timeout=60_000)  # a world, so the 2-D map shows
    boxes = pg.evaluate("""() => Object.fromEntries(['speed-select', 'replay-btn', 'connection-status', 'telemetry',
        'camera-rgb', 'command-input', 'stop-btn', 'events-panel', 'view3d', 'map2d', 'fit-btn', 'map2d-toggle',
        'view-toggle'].map(id => {
        const e = document.getElementById(id), r = (e.closest('label.check') || e).getBoundingClientRect();
        return [id, [r.left, r.top, r.right, r.bottom]]; }))""")
    pg.screenshot(path=str(_artifact("narrow-1024x700.png")))
    ctx.close()
    for name, (x0, y0, x1, y1) in boxes.items():
        assert x1 - x0 > 20 and y1 - y0 > 10, (name, boxes[name])  # visible, not squeezed away
        assert x0 >= 0 and y0 >= 0 and x1 <= 1024 and y1 <= 700, (name, boxes[name])  # on screen

    def overlap(a: list[float], b: list[float]) -> bool:
        return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]

    assert not overlap(boxes["connection-status"], boxes["speed-select"])
    assert not overlap(boxes["connection-status"], boxes["replay-btn"])
    assert boxes["telemetry"][2] - boxes["telemetry"][0] > 140
    for tool in ("fit-btn", "map2d-toggle", "view-toggle"):  # the 2-D map inset keeps clear of the toolbar
        assert not overlap(boxes["map2d"], boxes[tool]), tool


def _image_std(page: Any, selector: str) -> float:
    return float(page.evaluate("""(sel) => {
        const img = document.querySelector(sel);
        const c = document.createElement('canvas'); c.width = img.naturalWidth; c.height = img.naturalHeight;
        const g = c.getContext('2d'); g.drawImage(img, 0, 0);
        const d = g.getImageData(0, 0, c.width, c.height).data;
        let s = [0, 0, 0], s2 = [0, 0, 0]; const n = d.length / 4;
        for (let i = 0; i < d.length; i += 4) for (let k = 0; k < 3; k++) { s[k] += d[i + k]; s2[k] += d[i + k] * d[i + k]; }
        let std = 0; for (let k = 0; k < 3; k++) std += Math.sqrt(Math.max(0, s2[k] / n - (s[k] / n) ** 2)) / 3;
        return std; }""", selector))


@pytest.mark.slow
def test_a_whole_mission_without_console_errors_and_a_camera_that_sees(page: Any) -> None:
    # canyon-easy-v0: clear Jerlov IB water (visibility 33 m); the forward-down camera sees the floor
    console: list[str] = []
    page.on("console", lambda m: console.append(f"{m.type}: {m.text}"))
    page.fill("#seed-input", "0")
    page.select_option("#speed-select", "0")
    _interpret(page, "canyon-easy-v0", "navigate through the canyon")
    # the plan once, in the operator's words: the chat lists the goal's task, the confirm box does not
    assert page.locator("#chat-log .msg.interpretation li").count() == 1
    assert "transit the canyon" in page.inner_text("#chat-log .msg.interpretation").lower()
    assert page.locator("#interpretation li").count() == 0
    page.click("#confirm-btn")
    page.wait_for_function("() => (window.__oceanchat.counts.camera || 0) >= 2", timeout=120_000)
    cam = page.evaluate("() => window.__oceanchat.messages.filter(m => m.type === 'camera').slice(-1)[0]")
    assert cam["nearest_surface_m"] < 33.0 and cam["scene_std"] > 5.0, cam
    page.wait_for_function("() => document.querySelector('#camera-rgb').complete", timeout=10_000)
    assert _image_std(page, "#camera-rgb") > 5.0
    assert "auto exposure" in page.inner_text("#camera-caption")
    page.wait_for_selector("#task-list li.goal-task[data-status='active']", timeout=60_000)
    assert page.inner_text("#task-counts") == "0 of 1 done"
    page.screenshot(path=str(_artifact("easy-flying.png")))
    # the 2-D map: the world, the planned waypoints, the flown trail and the vehicle with its heading
    page.wait_for_function("() => window.__oceanchat.map2d.stats().trailPoints > 5", timeout=60_000)
    m2 = page.evaluate("() => window.__oceanchat.map2d.stats()")
    assert m2["hasWorld"] and m2["waypoints"] > 1 and m2["vehicle"] is not None, m2
    page.wait_for_selector("#outcome[data-outcome]", timeout=900_000)
    assert page.get_attribute("#outcome", "data-outcome") == "success"
    # after success the task panel says so: the verified task, no leg "doing now"
    assert page.inner_text("#task-counts") == "1 of 1 done"
    assert "verified" in page.inner_text("#task-list li.goal-task")
    assert page.locator("#task-list li.leg").count() == 0
    assert page.inner_text("#tm-task") == "finished"
    # the log in plain words, the raw record one click away
    first = page.locator("#event-log li.ev details").first
    assert first.count() == 1
    page.locator("#event-log li.ev summary").first.click()
    assert "{" in page.locator("#event-log li.ev details[open] pre").first.inner_text()
    page.screenshot(path=str(_artifact("easy-success.png")))
    # (Chromium's software GL reports the test's own canvas read-back as a "GPU stall": not the page's)
    bad = [c for c in console if (c.startswith(("error", "warning")) and "GL Driver Message" not in c)
           or "Buffer size too small" in c]
    assert not bad, bad[:5]
    # a new scenario clears the old outcome and log
    _interpret(page, "canyon-short-v0", "navigate through the canyon")
    assert page.get_attribute("#outcome", "data-outcome") is None
    assert page.locator("#event-log li").count() == 0


@pytest.mark.slow
def test_a_replay_has_no_duplicate_labels_and_its_slider_moves_it(page: Any) -> None:
    page.fill("#seed-input", "0")
    page.select_option("#speed-select", "0")
    _interpret(page, "canyon-short-v0", "navigate through the canyon")
    page.click("#confirm-btn")
    page.wait_for_selector("#outcome[data-outcome]", timeout=600_000)
    page.wait_for_selector("#replay-btn:enabled", timeout=30_000)
    page.select_option("#speed-select", "10")
    page.click("#replay-btn")
    page.wait_for_selector("#replay-bar:not([hidden])", timeout=30_000)
    page.wait_for_function("() => window.__oceanchat.lastTelemetry && window.__oceanchat.lastTelemetry.time_s > 5",
                           timeout=60_000)
    labels = _labels(page)
    assert labels.count("Entry") == 1 and labels.count("Exit") == 1, labels
    duration = float(page.get_attribute("#replay-slider", "max"))
    assert duration > 200.0
    # scrub forward: the replay jumps there (at 10x it would take a minute to get there by itself)
    page.evaluate(f"""() => {{ const s = document.querySelector('#replay-slider'); s.value = '{duration * 0.6:.0f}';
        s.dispatchEvent(new Event('input')); s.dispatchEvent(new Event('change')); }}""")
    page.wait_for_function(f"() => window.__oceanchat.lastTelemetry.time_s >= {duration * 0.6 - 1:.0f}", timeout=20_000)
    assert float(page.evaluate("() => document.querySelector('#replay-slider').value")) >= duration * 0.6 - 5
    # pause: mission time stands still
    page.click("#replay-pause")
    page.wait_for_timeout(800)
    t0 = page.evaluate("() => window.__oceanchat.lastTelemetry.time_s")
    page.wait_for_timeout(1500)
    assert page.evaluate("() => window.__oceanchat.lastTelemetry.time_s") == t0
    # scrub back while paused: the replay starts again there, the trail and log cleared first
    page.evaluate("""() => { const s = document.querySelector('#replay-slider'); s.value = '20';
        s.dispatchEvent(new Event('input')); s.dispatchEvent(new Event('change')); }""")
    page.wait_for_function("() => (window.__oceanchat.counts.replay_reset || 0) >= 1", timeout=20_000)
    page.wait_for_function("() => window.__oceanchat.lastTelemetry.time_s < 60", timeout=20_000)
    page.click("#replay-pause")  # resume, then let it run to the end at max speed
    page.select_option("#speed-select", "0")
    page.wait_for_function("() => window.__oceanchat.state.mission && window.__oceanchat.state.mission.state === 'finished'"
                           " && window.__oceanchat.state.mission.replay", timeout=300_000)
    labels = _labels(page)
    assert labels.count("Entry") == 1 and labels.count("Exit") == 1, labels
    # after the replay the task panel holds the run's verified tasks, not "leg 1"
    assert page.inner_text("#task-counts") == "1 of 1 done"
    assert page.locator("#task-list li.leg").count() == 0
    assert page.inner_text("#tm-task") == "finished"
    page.screenshot(path=str(_artifact("replay-finished.png")))
