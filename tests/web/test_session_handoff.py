"""The web session's worker thread never writes the session's state: it hands its end back to the
event loop (a real WebSession, a real thread, a real loop, a real run folder)."""

from __future__ import annotations

import asyncio
from pathlib import Path
from typing import Any

from oceanchat.web.session import WebSession


def test_the_worker_hands_its_end_to_the_event_loop(tmp_path: Path) -> None:
    runs = tmp_path / "runs"
    run = runs / "20260101T000000Z-bad"
    run.mkdir(parents=True)
    (run / "summary.json").write_text("[]")  # the replay fails at once, in the worker
    (run / "trajectory.jsonl").write_text('{"time_s": 0.0, "position_ned_m": [0, 0, 10]}\n')

    async def scenario() -> tuple[str, str, list[dict[str, Any]]]:
        sent: list[dict[str, Any]] = []

        async def send(msg: dict[str, Any]) -> None:
            sent.append(msg)

        s = WebSession(send, runs, 10.0, [{"id": "canyon-short-v0"}])
        s.loop = asyncio.get_running_loop()
        s._start_replay(run.name)
        assert s._worker is not None
        s._worker.join(timeout=30)  # blocks the loop: nothing the worker handed over can run yet
        assert not s._worker.is_alive()
        while_worker_done = s.state
        for _ in range(5):
            await asyncio.sleep(0)  # now the loop runs the worker's callbacks, in order
        after = s.state
        msgs = []
        while not s.outbox.empty():
            msgs.append(s.outbox.get_nowait())
        return while_worker_done, after, msgs

    during, after, msgs = asyncio.run(scenario())
    assert during == "replay"  # the worker finished without touching it
    assert after == "idle"
    kinds = [m["type"] for m in msgs]
    assert kinds == ["error", "mission"], msgs  # "finished" after everything the worker posted
    assert "summary.json" in msgs[0]["message"]
    assert msgs[1]["state"] == "finished" and msgs[1]["runs"] == []
