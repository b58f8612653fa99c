"""The WebSocket protocol between the OceanChat page and ``oceanchat serve`` (JSON text frames).

One WebSocket (``/ws``) per browser session; each session has its own simulation. Every message is a
JSON object with a ``type``. Messages from the page are validated here (pydantic, strict, size- and
rate-limited by the server); nothing in a message is ever executed. A malformed message gets an
``error`` reply and the session lives on.

Page -> server (:data:`ClientMessage`)
    ``start``    {command, scenario, seed, pipeline, backend, speed}: interpret ``command`` on a fresh
                 world; the reply is ``interpretation`` (then ``confirm`` or ``cancel``), ``question``
                 (then ``answer``) or ``refusal``.
    ``answer``   {text}: the operator's answer to the last ``question``.
    ``confirm``  {}: fly the interpreted goal.
    ``cancel``   {}: drop the pending interpretation (nothing moves).
    ``stop``     {}: abort the running mission or replay (outcome ``aborted``, "stopped by the operator").
    ``speed``    {speed}: simulated seconds per wall second (0: as fast as the machine goes).
    ``replay``   {run}: replay a finished run folder (a name from ``hello.runs``).
    ``replay_control`` {paused?: bool, seek_s?: number}: pause / resume the running replay, or move it
                 to a mission time (back in time restarts it from the beginning, posting ``replay_reset``).
    ``ping``     {}: answered with ``pong``.

Server -> page
    ``hello``          {session_id, scenarios: [{id, title, kind}], pipelines, backends, runs: [name],
                        telemetry_hz, limits: {max_message_bytes, max_messages_per_s}}
    ``world``          {scenario, seed, origin_ne_m: [n0, e0] (the first heightfield sample),
                        resolution_m: [dn, de] (sample spacing), shape: [nx, ny],
                        depth_m: flat row-major list (index i*ny + j; i along north) of seabed depths,
                        landmarks: [{id, kind, label, position_ned_m, radius_m}], entry_ne_m, exit_ne_m,
                        start_ned_m, operating_depth_m, currents: [{position_ne_m, velocity_ne_m_s}]}
    ``interpretation`` {command, goal (the Goal JSON), summary (plain words), tasks: [plain words],
                        pipeline, backend, backend_used (the layer that really answered: llm |
                        offline), fallback_reason (why an LLM backend fell back; null when it did not)}
    ``question``       {question}
    ``refusal``        {reason}
    ``mission``        {state: "running" | "finished" | "cancelled", run: name of the run folder (None
                        when cancelled), replay: bool, runs: the replayable runs (with "finished"),
                        duration_s: a replay's mission time (with "running" of a replay)}
    ``replay_reset``   {time_s}: the replay went back in time and starts again (the page clears its
                        trail, log and tasks)
    ``telemetry``      sent at ``telemetry_hz`` whatever the simulation speed: {time_s,
                        position_ned_m (the vehicle's estimate), true_position_ned_m, yaw_rad,
                        heading_deg, depth_m, altitude_m, speed_m_s, current_ne_m_s,
                        distance_to_go_m, task, replans, trail_ne_m: [[n, e], ...] (true positions
                        since the previous telemetry), beams: [[n0, e0, n1, e1, hit(0|1)], ...],
                        plan_id, planned_path_ne_m (only when plan_id changed, else omitted)}
    ``tasks``          {items: [{label, status: "done" | "active" | "pending"}], done_count,
                        pending_count, goal_tasks: [{label, status: "pending" | "active" | "done" |
                        "failed" | "skipped"}]} (the operator's tasks, and a window of the planner's
                        actions around the active one; sent when it changes)
    ``photo``          {time_s, file, target, task_index, png_b64}: a photo the vehicle just took
    ``belief``         {origin_ne_m (the corner of cell (0, 0)), resolution_m (one number: square
                        cells), shape: [nx, ny], states_b64: base64 of int8 row-major (-1 unknown,
                        0 free, 1 occupied), known_fraction} about every 2 s
    ``camera``         {time_s, rgb_png_b64, depth_png_b64, rgb_caption, exposure_factor, analogue_gain,
                        rgb_std, scene_std (the noise-free contrast), nearest_surface_m} about once a
                        second (the forward-down agent view, auto-exposed on the radiance: never
                        stretched after the fact)
    ``event``          {time_s, kind, name, data}: the executive's log (replans with their reason ...)
    ``outcome``        {summary}: the run's summary JSON (outcome, success, reason, replans ...)
    ``error``          {message}: what was wrong with the last message and what to do
    ``pong``           {}
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, TypeAdapter

MAX_MESSAGE_BYTES = 8_192
MAX_MESSAGES_PER_S = 20.0
MAX_COMMAND_CHARS = 500


class _Msg(BaseModel):
    model_config = ConfigDict(extra="forbid", strict=True)


class Start(_Msg):
    type: Literal["start"]
    command: str = Field(min_length=1, max_length=MAX_COMMAND_CHARS)
    scenario: str = Field(default="canyon-v0", min_length=1, max_length=100, pattern=r"^[A-Za-z0-9_.\-]+$")
    seed: int = Field(default=0, ge=0, le=2**32 - 1)
    pipeline: Literal["ltm", "lm", "llm"] = "ltm"
    backend: Literal["offline", "openai"] = "offline"
    speed: float = Field(default=0.0, ge=0.0, le=10_000.0)


class Answer(_Msg):
    type: Literal["answer"]
    text: str = Field(min_length=1, max_length=MAX_COMMAND_CHARS)


class Confirm(_Msg):
    type: Literal["confirm"]


class Cancel(_Msg):
    type: Literal["cancel"]


class Stop(_Msg):
    type: Literal["stop"]


class Speed(_Msg):
    type: Literal["speed"]
    speed: float = Field(ge=0.0, le=10_000.0)


class Replay(_Msg):
    type: Literal["replay"]
    run: str = Field(min_length=1, max_length=200, pattern=r"^[A-Za-z0-9_.\-]+$")


class ReplayControl(_Msg):
    type: Literal["replay_control"]
    paused: bool | None = None
    seek_s: float | None = Field(default=None, ge=0.0, le=1e7)


class Ping(_Msg):
    type: Literal["ping"]


ClientMessage = Annotated[
    Start | Answer | Confirm | Cancel | Stop | Speed | Replay | ReplayControl | Ping, Field(discriminator="type")
]
CLIENT_MESSAGE: TypeAdapter[ClientMessage] = TypeAdapter(ClientMessage)
