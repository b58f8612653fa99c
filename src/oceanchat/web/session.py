"""One browser session: its own world and mission, run in a worker thread off the event loop.

The worker steps the :class:`~oceanchat.harness.mission.Mission` (paced to the chosen speed, or as
fast as the machine goes), keeps the latest telemetry snapshot and posts events, task lists, belief
maps, camera pictures and the outcome to an outbox. The event loop sends the outbox as it fills and a
telemetry message at a steady rate (``telemetry_hz``), whatever the simulation speed. The operator's
messages are validated (:mod:`oceanchat.web.protocol`) and rate-limited; a bad one gets an ``error``
reply and the session goes on.

Threads: ``state``, ``mission`` and ``pending`` belong to the event loop; the worker never writes them.
It reads its mission (passed in), ``speed`` (a float the loop replaces whole) and the ``_stop`` event,
writes the telemetry snapshot and trail under ``_lock``, posts messages with ``loop.call_soon_threadsafe``,
and hands its end back the same way (:meth:`WebSession._hand_back`), so the loop sees the session idle
only after every message the worker posted, and never half-way.
"""

from __future__ import annotations

import asyncio
import json
import logging
import math
import re
import threading
import time
import uuid
from collections import deque
from collections.abc import Awaitable, Callable
from pathlib import Path
from typing import Any

from pydantic import ValidationError
from pydantic_core import from_json

from oceanchat.core.errors import OceanChatError
from oceanchat.core.jsonsafe import json_safe
from oceanchat.web import protocol as P

Send = Callable[[dict[str, Any]], Awaitable[None]]

_log = logging.getLogger("oceanchat.web")
_SCENARIO_ID = re.compile(r"[A-Za-z0-9_.\-]{1,100}")  # a registered id's shape (no path)

#: log records the page is sent (the rest stay in the run folder)
_QUIET_KINDS = frozenset({"task"})
_TRAIL_PERIOD_S = 0.5  # simulated seconds between trail points


class RateLimiter:
    """Token bucket: ``rate`` messages a second, bursts of ``burst``."""

    def __init__(self, rate: float, burst: float) -> None:
        self.rate, self.burst = float(rate), float(burst)
        self.tokens = float(burst)
        self.t = time.monotonic()

    def allow(self) -> bool:
        now = time.monotonic()
        self.tokens = min(self.burst, self.tokens + (now - self.t) * self.rate)
        self.t = now
        if self.tokens >= 1.0:
            self.tokens -= 1.0
            return True
        return False


class WebSession:
    """State of one WebSocket session. ``handle(text)`` takes one frame from the page; ``run()`` sends
    the outbox and the steady telemetry until ``close()``."""

    def __init__(self, send: Send, runs_dir: Path, telemetry_hz: float = 10.0,
                 scenarios: list[dict[str, Any]] | None = None) -> None:
        self.id = uuid.uuid4().hex[:12]
        self._send = send
        self.runs_dir = Path(runs_dir)
        self.telemetry_hz = float(telemetry_hz)
        self.scenarios = scenarios or []
        self.loop: asyncio.AbstractEventLoop | None = None
        self.outbox: asyncio.Queue[dict[str, Any]] = asyncio.Queue(maxsize=2_000)
        self._photo_dir: Path | None = None  # the flying mission's run folder (its photos go to the chat)
        self.limiter = RateLimiter(P.MAX_MESSAGES_PER_S, 2 * P.MAX_MESSAGES_PER_S)
        self.mission: Any = None  # the interpreted (pending) or running mission
        self.pending: P.Start | None = None  # the start request whose goal awaits confirm / an answer
        self.state = "idle"  # idle | interpreting | question | confirm | running | replay
        self.speed = 0.0
        self._worker: threading.Thread | None = None
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._latest: dict[str, Any] | None = None
        self._latest_seq = 0
        self._sent_seq = 0
        self._trail: list[list[float]] = []
        self._plan_id_sent = -1
        self._closed = False
        self._replay_paused = False  # replay controls (set on the event loop, read by the replay thread)
        self._replay_seek_s: float | None = None

    # ---------------------------------------------------------------- sending
    def post(self, msg: dict[str, Any]) -> None:
        """Queue ``msg`` for the page; safe from any thread. Drops the message if the page is too slow."""
        if self.loop is None or self._closed:
            return

        def put() -> None:
            if not self.outbox.full():
                self.outbox.put_nowait(msg)

        if self._on_loop():
            put()
        else:
            self.loop.call_soon_threadsafe(put)

    def _on_loop(self) -> bool:
        try:
            return asyncio.get_running_loop() is self.loop
        except RuntimeError:
            return False

    async def run(self) -> None:
        """Send the outbox as it fills and telemetry at ``telemetry_hz`` (until cancelled)."""
        self.loop = asyncio.get_running_loop()
        period = 1.0 / self.telemetry_hz
        ticker = asyncio.create_task(self._tick(period))
        try:
            while True:
                msg = await self.outbox.get()
                await self._send(json_safe(msg))
        finally:
            ticker.cancel()

    async def _tick(self, period: float) -> None:
        next_t = time.monotonic()
        while True:
            next_t += period
            await asyncio.sleep(max(0.0, next_t - time.monotonic()))
            msg = self._telemetry_message()
            if msg is not None and not self.outbox.full():
                self.outbox.put_nowait(msg)

    def _telemetry_message(self) -> dict[str, Any] | None:
        with self._lock:
            if self._latest is None or self._latest_seq == self._sent_seq:
                return None
            self._sent_seq = self._latest_seq
            msg = dict(self._latest)
            msg["trail_ne_m"] = self._trail
            self._trail = []
        if msg.get("plan_id") == self._plan_id_sent:
            msg.pop("planned_path_ne_m", None)
        else:
            self._plan_id_sent = int(msg.get("plan_id", -1))
        return msg

    def hello(self) -> dict[str, Any]:
        from oceanchat.executive.pipelines import PIPELINES
        from oceanchat.harness.mission import BACKENDS

        return {
            "type": "hello", "session_id": self.id, "scenarios": self.scenarios, "pipelines": list(PIPELINES),
            "backends": [b for b in BACKENDS if b != "replay"], "runs": self._runs(),
            "telemetry_hz": self.telemetry_hz,
            "limits": {"max_message_bytes": P.MAX_MESSAGE_BYTES, "max_messages_per_s": P.MAX_MESSAGES_PER_S},
        }

    # ---------------------------------------------------------------- receiving
    async def handle(self, text: str) -> None:
        """One frame from the page: validate, then act; every problem is an ``error`` reply."""
        if len(text.encode("utf-8", "replace")) > P.MAX_MESSAGE_BYTES:
            self.post({"type": "error", "message": f"message too long (over {P.MAX_MESSAGE_BYTES} bytes): "
                                                   "send one short JSON object"})
            return
        if not self.limiter.allow():
            self.post({"type": "error", "message": f"too many messages (limit {P.MAX_MESSAGES_PER_S:g} a second): "
                                                   "this one was dropped"})
            return
        try:
            msg = P.CLIENT_MESSAGE.validate_json(text)
        except ValidationError as exc:
            self.post({"type": "error", "message": _validation_message(exc, text)})
            return
        try:
            await self._dispatch(msg)
        except OceanChatError as exc:
            self.post({"type": "error", "message": str(exc)})
        except Exception as exc:  # a bug must not end the session: say so, keep the traceback in the log
            _log.exception("session %s: %s message failed", self.id, msg.type)
            self.post({"type": "error", "message": f"the server failed on that {msg.type!r} message "
                                                   f"({type(exc).__name__}); the session goes on"})

    async def _dispatch(self, msg: Any) -> None:
        if isinstance(msg, P.Ping):
            self.post({"type": "pong"})
        elif isinstance(msg, P.Start):
            if self.state in ("running", "replay"):
                self.post({"type": "error", "message": "a mission is running: stop it first"})
                return
            known = {sc["id"] for sc in self.scenarios}
            if known and msg.scenario not in known:
                self.post({"type": "error", "message": f"unknown scenario {msg.scenario!r}: pick one of "
                                                       + ", ".join(sorted(known))})
                return
            self.pending = msg
            self.speed = msg.speed
            await self._interpret(msg.command, fresh=True)
        elif isinstance(msg, P.Answer):
            if self.state != "question" or self.pending is None or self.mission is None:
                self.post({"type": "error", "message": "there is no question to answer: send a command"})
                return
            # the answer completes the command ("go to the reef" + "the northern one")
            await self._interpret(f"{self.mission.command} {msg.text}", fresh=False)
        elif isinstance(msg, P.Confirm):
            if self.state != "confirm":
                self.post({"type": "error", "message": "nothing to confirm: send a command first"})
                return
            self._start_mission()
        elif isinstance(msg, P.Cancel):
            if self.state not in ("confirm", "question"):
                self.post({"type": "error", "message": "nothing to cancel"})
                return
            self.mission, self.pending, self.state = None, None, "idle"
            self.post({"type": "mission", "state": "cancelled", "run": None, "replay": False})
        elif isinstance(msg, P.Stop):
            if self.state not in ("running", "replay"):
                self.post({"type": "error", "message": "nothing is running"})
                return
            self._stop.set()
        elif isinstance(msg, P.Speed):
            self.speed = msg.speed
        elif isinstance(msg, P.ReplayControl):
            if self.state != "replay":
                self.post({"type": "error", "message": "no replay is running: pick a run and press Replay"})
                return
            if msg.paused is not None:
                self._replay_paused = bool(msg.paused)
            if msg.seek_s is not None:
                self._replay_seek_s = float(msg.seek_s)
        elif isinstance(msg, P.Replay):
            if self.state in ("running", "replay"):
                self.post({"type": "error", "message": "a mission is running: stop it first"})
                return
            self._start_replay(msg.run)

    async def _interpret(self, command: str, fresh: bool) -> None:
        """Build the world (fresh) and interpret ``command`` in a thread; reply with the outcome."""
        from oceanchat.harness.mission import Mission, MissionConfig

        req = self.pending
        assert req is not None
        self.state = "interpreting"

        def work() -> tuple[Any, Any]:
            if fresh or self.mission is None:
                cfg = MissionConfig(scenario=req.scenario, seed=req.seed, pipeline=req.pipeline,
                                    backend=req.backend, command=command)
                mission = Mission(cfg)
                new_world = True
            else:
                mission, new_world = self.mission, False
            return mission, (mission.interpret(command), new_world)

        try:
            mission, (ires, new_world) = await asyncio.to_thread(work)
        except OceanChatError:
            self.state = "idle"
            raise
        self.mission = mission
        if new_world:
            from oceanchat.web.views import world_message

            self.post(await asyncio.to_thread(world_message, mission.sim, mission.scene))
            self._publish_idle_telemetry(mission)
        goal = ires.goal
        if goal is None:
            self.state = "idle"
            self.post({"type": "refusal", "reason": "I could not understand that: " + "; ".join(ires.errors)})
            return
        kind = goal.kind.value
        if kind == "clarification":
            self.state = "question"
            self.post({"type": "question", "question": goal.question})
            return
        if kind == "refusal":
            self.state = "idle"
            self.post({"type": "refusal", "reason": goal.reason})
            return
        from oceanchat.executive.describe import describe_goal, plan_preview

        mode, target, why_not = mission.target()
        if mode == "none":
            self.state = "idle"
            self.post({"type": "refusal", "reason": f"I understood the goal but cannot fly it: {why_not}"})
            return
        scene = mission.scene
        tasks = plan_preview(req.pipeline, goal, scene.position_ned_m[:2], float(scene.heading_rad), target)
        self.state = "confirm"
        self.post({"type": "interpretation", "command": mission.command, "goal": mission.goal_json,
                   "summary": describe_goal(goal), "tasks": tasks, "pipeline": req.pipeline,
                   "backend": req.backend, "backend_used": ires.backend_used,
                   "fallback_reason": ires.fallback_reason})

    def _publish_idle_telemetry(self, mission: Any) -> None:
        snap = mission.telemetry()
        snap.update({"type": "telemetry", "beams": [], "plan_id": -1})
        with self._lock:
            self._latest, self._latest_seq = snap, self._latest_seq + 1

    # ---------------------------------------------------------------- the mission worker
    def _start_mission(self) -> None:
        from oceanchat.sim.recording import new_run_dir

        mission, req = self.mission, self.pending
        assert mission is not None and req is not None
        run_dir = new_run_dir(self.runs_dir, f"web-{req.scenario}-s{req.seed}-{req.pipeline}")
        self.state = "running"
        self._stop.clear()
        self._worker = threading.Thread(target=self._fly, args=(mission, run_dir), daemon=True,
                                        name=f"oceanchat-mission-{self.id}")
        self._worker.start()

    def _fly(self, mission: Any, run_dir: Path) -> None:
        from oceanchat.web.views import belief_message, camera_message

        try:
            self._photo_dir = run_dir
            mission.log.listeners.append(self._on_record)
            early = mission.begin(run_dir=run_dir)
            self.post({"type": "mission", "state": "running", "run": run_dir.name, "replay": False})
            if early is None:
                ctx = mission.ctx
                wall0, sim0 = time.perf_counter(), ctx.time_s
                last_snap = last_belief = last_camera = -math.inf
                next_trail_s = 0.0
                last_tasks: Any = None
                speed_seen = self.speed
                while not self._stop.is_set() and mission.step():
                    now = time.perf_counter()
                    if ctx.time_s >= next_trail_s:
                        p = mission.sim.vehicle.eta
                        with self._lock:
                            self._trail.append([round(float(p[0]), 2), round(float(p[1]), 2)])
                        next_trail_s = ctx.time_s + _TRAIL_PERIOD_S
                    if now - last_snap >= 0.5 / self.telemetry_hz:
                        last_snap = now
                        self._snapshot(mission)
                    key = mission.task_key()
                    if key != last_tasks:
                        last_tasks = key
                        self.post({"type": "tasks", **mission.task_view()})
                    if now - last_belief >= 2.0:
                        last_belief = now
                        self.post(belief_message(ctx.mapper.grid))
                    if now - last_camera >= 1.0:
                        last_camera = now
                        self.post(camera_message(mission.sim, ctx.observation))
                    # pacing: simulated time runs at `speed` x wall time (0: as fast as possible)
                    if self.speed != speed_seen:
                        speed_seen, wall0, sim0 = self.speed, now, ctx.time_s
                    if speed_seen > 0:
                        ahead = (ctx.time_s - sim0) / speed_seen - (time.perf_counter() - wall0)
                        if ahead > 0:
                            self._stop.wait(min(ahead, 0.5))
                if self._stop.is_set():
                    mission.stop("stopped by the operator")
                result = mission.finish()
                self._snapshot(mission)
                self.post({"type": "tasks", **mission.task_view()})
                self.post(belief_message(ctx.mapper.grid))
            else:
                result = early
            self.post({"type": "outcome", "summary": result.summary | {"run": run_dir.name}})
        except Exception as exc:  # the session must live on; say what happened
            self.post({"type": "error", "message": f"the mission stopped with an internal error: {exc!r}"})
            if mission.running:
                mission.stop(f"internal error: {exc!r}")
            try:
                self.post({"type": "outcome", "summary": mission.finish().summary | {"run": run_dir.name}})
            except Exception:
                pass
        finally:
            self._hand_back(run_dir.name, replay=False)

    def _snapshot(self, mission: Any) -> None:
        snap = mission.telemetry()
        beams = mission.beams_ne()
        snap["beams"] = [[round(float(x), 1) for x in b[:4]] + [int(b[4])] for b in beams]
        paths = mission.ctx.planned_paths if mission.ctx is not None else []
        snap["plan_id"] = len(paths) - 1
        if paths:
            snap["planned_path_ne_m"] = [[round(float(p[0]), 1), round(float(p[1]), 1)] for p in paths[-1]]
        snap["type"] = "telemetry"
        with self._lock:
            self._latest, self._latest_seq = snap, self._latest_seq + 1

    def _on_record(self, rec: dict[str, Any]) -> None:
        if rec.get("kind") == "photo" and self._photo_dir is not None:
            self._post_photo(rec, self._photo_dir)
        if rec.get("category") == "outcome" or rec.get("kind") in _QUIET_KINDS:
            return
        data = {k: v for k, v in rec.items() if k not in ("time_s", "wall_s", "category", "kind")}
        self.post({"type": "event", "time_s": rec.get("time_s", 0.0), "kind": rec.get("category"),
                   "name": rec.get("kind"), "data": data})

    def _post_photo(self, rec: dict[str, Any], run_dir: Path) -> None:
        """A photo the vehicle took (the harness wrote the PNG before logging it), for the chat."""
        import base64

        name = str(rec.get("file") or "")
        path = (run_dir / name).resolve()
        if not name or run_dir.resolve() not in path.parents or not path.is_file():
            return
        self.post({"type": "photo", "time_s": rec.get("time_s", 0.0), "file": name, "target": rec.get("target"),
                   "task_index": rec.get("task_index"), "png_b64": base64.b64encode(path.read_bytes()).decode()})

    # ---------------------------------------------------------------- replay
    def _start_replay(self, run: str) -> None:
        folder = self.runs_dir / run
        if not _is_run_folder(folder, self.runs_dir):
            self.post({"type": "error", "message": f"no finished run called {run!r}: pick one from the list"})
            return
        self.state = "replay"
        self._stop.clear()
        self._worker = threading.Thread(target=self._replay, args=(folder,), daemon=True,
                                        name=f"oceanchat-replay-{self.id}")
        self._worker.start()

    def _replay(self, folder: Path) -> None:
        from oceanchat.executive.describe import task_label
        from oceanchat.language import scene_from_world
        from oceanchat.sim.simulator import Simulator
        from oceanchat.web.views import world_message

        try:
            summary, traj, events = load_run(folder, frozenset(sc["id"] for sc in self.scenarios) or None)
            sim = Simulator(summary["scenario"], int(summary["seed"]))
            self.post(world_message(sim, scene_from_world(sim.world, sim.params)))
            duration = float(traj[-1].get("time_s", 0.0))
            self.post({"type": "mission", "state": "running", "run": folder.name, "replay": True,
                       "duration_s": duration})
            all_events = [e for e in events if e.get("category") != "outcome"]  # time_s checked by load_run
            ev = deque(all_events)
            self._replay_paused, self._replay_seek_s = False, None
            wall0 = time.perf_counter()
            last_t = 0.0
            target: float | None = None  # a seek in progress: run without delays up to this time
            done: list[str] = []
            i = 0
            while i < len(traj):
                if self._stop.is_set():
                    break
                seek, self._replay_seek_s = self._replay_seek_s, None
                if seek is not None:
                    if seek < last_t:  # back in time: start again from the beginning
                        i, last_t, done = 0, 0.0, []
                        ev = deque(all_events)
                        with self._lock:
                            self._trail = []
                        self.post({"type": "replay_reset", "time_s": seek})
                    target = seek
                if self._replay_paused and target is None:
                    self._stop.wait(0.1)
                    continue
                rec = traj[i]
                i += 1
                t = float(rec.get("time_s", 0.0))
                if target is not None and t >= target:
                    target = None
                if target is None:
                    speed = self.speed if self.speed > 0 else 50.0
                    delay = (t - last_t) / speed
                    if delay > 0:
                        self._stop.wait(min(delay, 1.0))
                last_t = t
                while ev and float(ev[0].get("time_s", 0.0)) <= t:
                    self._on_record(ev.popleft())
                p, q = rec.get("position_ned_m", [0, 0, 0]), rec.get("nav_position_ned_m", [0, 0, 0])
                task = task_label(str(rec.get("task", "")))
                if not done or done[-1] != task:
                    done.append(task)
                    self.post({"type": "tasks", "items": [{"label": x, "status": "done"} for x in done[-5:-1]]
                               + [{"label": task, "status": "active"}], "done_count": len(done) - 1,
                               "pending_count": 0})
                yaw = float(rec.get("nav_yaw_rad", rec.get("yaw_rad", 0.0)))
                snap = {"type": "telemetry", "time_s": t, "position_ned_m": q, "true_position_ned_m": p,
                        "yaw_rad": yaw, "heading_deg": math.degrees(yaw) % 360.0, "depth_m": float(q[2]),
                        "altitude_m": None, "speed_m_s": None, "current_ne_m_s": None, "distance_to_go_m": None,
                        "task": task, "replans": None, "beams": [], "plan_id": -1}
                with self._lock:
                    self._trail.append([round(float(p[0]), 2), round(float(p[1]), 2)])
                    self._latest, self._latest_seq = snap, self._latest_seq + 1
            self.post({"type": "outcome", "summary": summary | {"run": folder.name, "replayed": True,
                                                                "replay_wall_s": time.perf_counter() - wall0}})
        except (OSError, ValueError, KeyError, OceanChatError) as exc:
            self.post({"type": "error", "message": f"cannot replay {folder.name}: {exc}"})
        except Exception as exc:  # the session must live on; say what happened
            _log.exception("session %s: replay of %s failed", self.id, folder.name)
            self.post({"type": "error", "message": f"cannot replay {folder.name}: internal error {exc!r}"})
        finally:
            self._hand_back(folder.name, replay=True)

    def _hand_back(self, run: str, replay: bool) -> None:
        """(Worker thread.) End the mission or replay on the event loop: it sets the session idle and
        sends "finished" after every message the worker posted before (one FIFO of callbacks)."""
        runs = self._runs()  # reads the disk here, not on the loop

        def ended() -> None:
            self.state = "idle"
            if not replay:
                self.mission, self.pending = None, None
            self.post({"type": "mission", "state": "finished", "run": run, "replay": replay, "runs": runs})

        loop = self.loop
        if loop is None:
            return
        try:
            loop.call_soon_threadsafe(ended)
        except RuntimeError:  # the loop has closed: the session is gone, nobody is left to tell
            pass

    def _runs(self) -> list[str]:
        return list_runs(self.runs_dir, scenario_ids=frozenset(sc["id"] for sc in self.scenarios) or None)

    # ---------------------------------------------------------------- end
    def close(self) -> None:
        """Stop the worker (the mission is evaluated and its run folder completed)."""
        self._closed = True
        self._stop.set()
        w = self._worker
        if w is not None and w.is_alive():
            w.join(timeout=10.0)


def _read_jsonl(path: Path) -> list[tuple[int, Any]]:
    """(line number, value) of each JSON line; a line that does not parse ends the file (a run cut off
    mid-line keeps what is whole)."""
    out: list[tuple[int, Any]] = []
    if not path.is_file():
        return out
    for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        line = line.strip()
        if line:
            try:
                out.append((n, from_json(line)))
            except ValueError:
                break
    return out


class RunFileError(OceanChatError):
    """A run folder's file does not hold what a replay needs; the message names the file and field."""


def _is_run_folder(folder: Path, runs_dir: Path) -> bool:
    """A real folder directly inside ``runs_dir`` (no symlink out of it), with regular, non-empty
    summary.json and trajectory.jsonl files (not symlinks either)."""
    try:
        if folder.is_symlink() or not folder.is_dir() or folder.resolve().parent != runs_dir.resolve():
            return False
        files = [folder / f for f in ("summary.json", "trajectory.jsonl")]
        return all(f.is_file() and not f.is_symlink() and f.stat().st_size > 0 for f in files)
    except OSError:
        return False


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def _vector(value: Any, n: int = 3) -> bool:
    return isinstance(value, list) and len(value) == n and all(_number(x) for x in value)


def _shown(value: Any) -> str:
    text = json.dumps(value) if not isinstance(value, str) else repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _read_summary(folder: Path, scenario_ids: frozenset[str] | None) -> dict[str, Any]:
    where = f"{folder.name}/summary.json"
    try:
        summary = from_json((folder / "summary.json").read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise RunFileError(f"{where} is not UTF-8 text") from None
    except ValueError as exc:
        raise RunFileError(f"{where} is not JSON ({exc})") from None
    if not isinstance(summary, dict):
        raise RunFileError(f"{where} must hold a JSON object (got {type(summary).__name__})")
    sc = summary.get("scenario")
    if not isinstance(sc, str) or not _SCENARIO_ID.fullmatch(sc):
        raise RunFileError(f"{where}: scenario must be a scenario id (got {_shown(sc)})")
    if scenario_ids is not None and sc not in scenario_ids:
        raise RunFileError(f"{where}: scenario {sc!r} is not registered on this server")
    seed = summary.get("seed")
    if not (isinstance(seed, int) and not isinstance(seed, bool) and 0 <= seed <= 2**32 - 1):
        raise RunFileError(f"{where}: seed must be an integer in [0, 4294967295] (got {_shown(seed)})")
    return summary


def load_run(folder: Path, scenario_ids: frozenset[str] | None = None
             ) -> tuple[dict[str, Any], list[dict[str, Any]], list[dict[str, Any]]]:
    """(summary, trajectory records, events) of a run folder, checked so that a replay cannot trip on
    them: summary.json an object with a (registered) scenario id and a seed; each trajectory record an
    object with a number time_s, position_ned_m (and nav_position_ned_m if given) three numbers, yaw a
    number; each event an object with a number time_s. Raises :class:`RunFileError` naming the file,
    line and field."""
    summary = _read_summary(folder, scenario_ids)
    traj: list[dict[str, Any]] = []
    try:
        lines = _read_jsonl(folder / "trajectory.jsonl")
    except UnicodeDecodeError:
        raise RunFileError(f"{folder.name}/trajectory.jsonl is not UTF-8 text") from None
    for n, rec in lines:
        where = f"{folder.name}/trajectory.jsonl line {n}"
        if not isinstance(rec, dict):
            raise RunFileError(f"{where}: a record must be a JSON object (got {_shown(rec)})")
        if not _number(rec.get("time_s")):
            raise RunFileError(f"{where}: time_s must be a number (got {_shown(rec.get('time_s'))})")
        if not _vector(rec.get("position_ned_m")):
            raise RunFileError(f"{where}: position_ned_m must be three numbers (got {_shown(rec.get('position_ned_m'))})")
        nav = rec.get("nav_position_ned_m", rec["position_ned_m"])
        if not _vector(nav):
            raise RunFileError(f"{where}: nav_position_ned_m must be three numbers (got {_shown(nav)})")
        for key in ("nav_yaw_rad", "yaw_rad"):
            if key in rec and not _number(rec[key]):
                raise RunFileError(f"{where}: {key} must be a number (got {_shown(rec[key])})")
        traj.append(rec | {"nav_position_ned_m": nav})
    if not traj:
        raise RunFileError(f"{folder.name}/trajectory.jsonl has no records to replay")
    events: list[dict[str, Any]] = []
    try:
        ev_lines = _read_jsonl(folder / "events.jsonl")
    except UnicodeDecodeError:
        raise RunFileError(f"{folder.name}/events.jsonl is not UTF-8 text") from None
    for n, ev in ev_lines:
        where = f"{folder.name}/events.jsonl line {n}"
        if not isinstance(ev, dict):
            raise RunFileError(f"{where}: an event must be a JSON object (got {_shown(ev)})")
        if not _number(ev.get("time_s", 0.0)):
            raise RunFileError(f"{where}: time_s must be a number (got {_shown(ev.get('time_s'))})")
        events.append(ev)
    return summary, traj, events


def list_runs(runs_dir: Path, limit: int = 50, scenario_ids: frozenset[str] | None = None) -> list[str]:
    """Finished run folders under ``runs_dir`` (newest first) that can be replayed: real folders with
    their files (see :func:`_is_run_folder`) whose summary names a (registered) scenario and a seed."""
    if not runs_dir.is_dir():
        return []
    out: list[str] = []
    for p in sorted(runs_dir.iterdir(), key=lambda p: p.name, reverse=True):
        if not _is_run_folder(p, runs_dir):
            continue
        try:
            _read_summary(p, scenario_ids)
        except (OSError, RunFileError):
            continue
        out.append(p.name)
        if len(out) >= limit:
            break
    return out


def _validation_message(exc: ValidationError, text: str) -> str:
    """What was wrong with a frame, in one line. Never raises: a frame too deep or a number too long for
    a JSON parser is "not JSON" (pydantic's parser says so, and its verdict is reused)."""
    bad_json = next((e for e in exc.errors() if e.get("type") == "json_invalid"), None)
    if bad_json is not None:
        reason = str((bad_json.get("ctx") or {}).get("error", "")).strip()
        return ("not JSON" + (f" ({reason[:80]})" if reason else "")
                + ": send one JSON object such as {\"type\": \"start\", \"command\": \"...\"}")
    try:
        obj = from_json(text)
    except ValueError:  # (pydantic parsed it, so this does not happen; but never raise from here)
        return "not JSON: send one JSON object such as {\"type\": \"start\", \"command\": \"...\"}"
    if not isinstance(obj, dict) or "type" not in obj:
        return "a message is a JSON object with a \"type\" (start, answer, confirm, cancel, stop, speed, replay, ping)"
    errs = exc.errors()
    parts = []
    for e in errs[:3]:
        loc = ".".join(str(x) for x in e.get("loc", ())[1:]) or str(obj.get("type"))
        parts.append(f"{loc}: {e.get('msg')}")
    return f"bad {_shown(obj.get('type'))} message: " + "; ".join(parts)
