from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def short_mission():
    """A real mission through the short canyon (about 10 s of CPU), with frames every 30 s."""
    from oceanchat.harness.mission import MissionConfig, run_mission

    return run_mission(MissionConfig(scenario="canyon-short-v0", record_frames=True, frame_period_s=30.0))
