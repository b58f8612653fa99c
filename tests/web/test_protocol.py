"""The WebSocket protocol parser: every frame is either a valid message or a clear error."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from oceanchat.web import protocol as P
from oceanchat.web.session import RateLimiter, _validation_message
from oceanchat.web.views import belief_message, camera_message

json_values = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(max_size=20),
    lambda children: st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=8), children, max_size=4),
    max_leaves=20,
)


@settings(max_examples=300, deadline=None)
@given(st.one_of(json_values.map(json.dumps), st.text(max_size=200),
                 st.fixed_dictionaries({"type": st.sampled_from(["start", "answer", "confirm", "stop", "speed",
                                                                 "replay", "ping", "cancel"])},
                                       optional={"command": json_values, "text": json_values, "seed": json_values,
                                                 "speed": json_values, "run": json_values,
                                                 "scenario": json_values}).map(json.dumps)))
def test_any_frame_parses_or_gets_a_message(frame: str) -> None:
    try:
        msg = P.CLIENT_MESSAGE.validate_json(frame)
    except ValidationError as exc:
        text = _validation_message(exc, frame)
        assert isinstance(text, str) and text
    else:
        assert msg.type in ("start", "answer", "confirm", "cancel", "stop", "speed", "replay", "ping")


def test_a_start_message_has_defaults_and_limits() -> None:
    m = P.CLIENT_MESSAGE.validate_json('{"type": "start", "command": "navigate through the canyon"}')
    assert isinstance(m, P.Start) and m.scenario == "canyon-v0" and m.pipeline == "ltm" and m.speed == 0.0
    for bad in ('{"type": "start", "command": ""}', '{"type": "start", "command": "go", "speed": -1}',
                '{"type": "start", "command": "go", "seed": "3"}',
                '{"type": "replay", "run": "../secrets"}',
                '{"type": "start", "command": "' + "x" * (P.MAX_COMMAND_CHARS + 1) + '"}'):
        with pytest.raises(ValidationError):
            P.CLIENT_MESSAGE.validate_json(bad)


def test_the_rate_limiter_lets_a_burst_through_then_refuses() -> None:
    r = RateLimiter(rate=1e-6, burst=5)
    assert [r.allow() for _ in range(7)] == [True] * 5 + [False, False]


def test_belief_pooling_keeps_occupied_cells_visible() -> None:
    from oceanchat.perception.occupancy import GridSpec, OccupancyGrid

    g = OccupancyGrid(GridSpec(origin_ne_m=(0.0, 0.0), shape=(1000, 600), resolution_m=2.0))
    g.write_window(500, 300, np.full((1, 1), 10.0))  # one occupied cell
    g.write_window(10, 10, np.full((10, 10), -10.0))  # a free patch
    m = belief_message(g)
    nx, ny = m["shape"]
    assert nx * ny <= 150_000 and m["resolution_m"] > 2.0
    import base64

    states = np.frombuffer(base64.b64decode(m["states_b64"]), dtype=np.int8).reshape(nx, ny)
    assert (states == 1).sum() == 1 and (states == 0).sum() >= 1 and (states == -1).sum() > 0.9 * nx * ny


def test_the_camera_picture_is_what_the_camera_delivered() -> None:
    # issue 14: no display gain painted over a dark frame. The page gets the agent view's own pixels
    import base64
    import io

    import imageio.v3 as iio

    from oceanchat.sim.simulator import Simulator
    from oceanchat.viz.agent_view import agent_view_spec, render_agent_view

    sim = Simulator("canyon-v0", 0)
    msg = camera_message(sim, None)
    shown = iio.imread(io.BytesIO(base64.b64decode(msg["rgb_png_b64"])))
    rng = np.random.default_rng(np.random.SeedSequence([0, 0x63616D, 0]))
    view = render_agent_view(sim.world.raycaster, sim.vehicle.rigid_body(), "II", agent_view_spec(160), rng)
    assert np.array_equal(shown, view.rgb)
    # the canyon's start pose sees open water (nearest surface 27 m, visibility 8.6 m), and says so
    assert msg["nearest_surface_m"] > 20.0 and "auto exposure" in msg["rgb_caption"]
    assert view.scene_std < 0.5


def test_replay_control_is_validated() -> None:
    import pytest
    from pydantic import ValidationError

    from oceanchat.web import protocol as P

    ok = P.CLIENT_MESSAGE.validate_json('{"type": "replay_control", "seek_s": 120.5}')
    assert isinstance(ok, P.ReplayControl) and ok.seek_s == 120.5 and ok.paused is None
    assert P.CLIENT_MESSAGE.validate_json('{"type": "replay_control", "paused": true}').paused is True
    for bad in ('{"type": "replay_control", "seek_s": -1}', '{"type": "replay_control", "seek_s": "x"}',
                '{"type": "replay_control", "jump": 3}'):
        with pytest.raises(ValidationError):
            P.CLIENT_MESSAGE.validate_json(bad)
