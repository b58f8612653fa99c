// OceanChat page: the WebSocket connection, the message dispatcher and the test hooks.
// The protocol is documented in src/oceanchat/web/protocol.py (the server side of the contract).
//
// Test hooks (window.__oceanchat):
//   ws             the current WebSocket (replaced on reconnect); ws.send(raw) sends a raw frame
//   state          connection, pending ("interpretation" | "question" | null), running, mission, ...
//   lastTelemetry  the last `telemetry` message;  telemetryCount: how many so far
//   messages       the last 200 messages received (parsed);  counts: {type: number received}
//   sent           the last 100 messages the page sent
//   world          the last `world` message
//   handle(msg)    feed a server message (object or JSON text) to the page as if it came from /ws
//   send(obj)      send a message to the server (false when not connected)
//   scene3d        stats() of the 3-D view (webgl, view, trailPoints, beams, occupiedCells, ...)
//   map2d          stats() of the 2-D map (draws, trailPoints, waypoints, landmarks, vehicle)

import { createChat } from "./chat.js";
import { byId, fmtDuration } from "./format.js";
import {
  createCameras,
  createConnectionStatus,
  createEventLog,
  createOutcome,
  createPickers,
  createTasks,
  createTelemetry,
} from "./panels.js";
import { createMap2d } from "./map2d.js";
import { createScene3d } from "./scene3d.js";

const MAX_KEPT = 200;
const MAX_SENT = 100;
const PING_EVERY_MS = 25000;

const app = {
  ws: null,
  state: {
    connected: false,
    connection: "connecting",
    sessionId: null,
    hello: null,
    pending: null, // "interpretation" | "question" | null
    interpretation: null,
    question: null,
    running: false, // a mission or replay is running
    mission: null, // the last `mission` message
    outcome: null, // the last outcome summary
    tasks: null,
    view: "true",
    follow: true,
    reconnects: 0,
    handlerErrors: 0,
    lastError: null,
  },
  lastTelemetry: null,
  telemetryCount: 0,
  messages: [],
  counts: {},
  sent: [],
  world: null,
  handle,
  send,
  updateControls,
  scene3d: null,
};
window.__oceanchat = app;

// ---------------------------------------------------------------------------------- UI parts
const pickers = createPickers();
const telemetry = createTelemetry();
const cameras = createCameras();
const tasks = createTasks();
const events = createEventLog();
const outcome = createOutcome();
const connection = createConnectionStatus();
const chat = createChat(app, pickers);

let scene;
try {
  scene = createScene3d(byId("view3d"));
} catch (err) {
  // never let the 3-D view take the page down
  console.error("3-D view failed:", err);
  byId("view3d").dataset.webgl = "0";
  const note = document.createElement("div");
  note.className = "view3d-note";
  note.textContent = `The 3-D view could not start (${err && err.message}). Everything else keeps working.`;
  byId("view3d").appendChild(note);
  scene = { setWorld() {}, showWholeMap() {}, setBelief() {}, telemetry() {}, resetMission() {}, setView() {}, setFollow() {}, stats: () => ({ webgl: false }) };
}
app.scene3d = scene;
const map2d = createMap2d(byId("map2d"));
app.map2d = map2d;
byId("map2d-toggle").addEventListener("change", (ev) => {
  byId("map2d").hidden = !ev.target.checked || !app.world;
});

const viewToggle = byId("view-toggle");
const followToggle = byId("follow-toggle");
function setView(v) {
  app.state.view = v;
  viewToggle.dataset.view = v;
  viewToggle.textContent = v === "known" ? "Showing: seabed as the vehicle knows it" : "Showing: true seabed";
  viewToggle.setAttribute("aria-pressed", v === "known" ? "true" : "false");
  scene.setView(v);
}
viewToggle.addEventListener("click", () => setView(app.state.view === "known" ? "true" : "known"));
byId("fit-btn").addEventListener("click", () => {
  followToggle.checked = false;
  app.state.follow = false;
  scene.setFollow(false);
  scene.showWholeMap();
});
followToggle.addEventListener("change", () => {
  app.state.follow = followToggle.checked;
  scene.setFollow(followToggle.checked);
});
setView("true");
scene.setFollow(followToggle.checked);
app.state.follow = followToggle.checked;

pickers.elements.speed.addEventListener("change", () => {
  if (app.state.running) send({ type: "speed", speed: pickers.speed() });
});
pickers.elements.replay.addEventListener("change", updateControls);
pickers.elements.replayBtn.addEventListener("click", () => {
  const run = pickers.replayRun();
  if (!run) return;
  if (send({ type: "replay", run })) {
    chat.add("user", `Replay ${run}.`);
    chat.clearPending();
  }
});

// ---------------------------------------------------------------------------------- replay bar
const replayBar = byId("replay-bar");
const replaySlider = byId("replay-slider");
const replayPause = byId("replay-pause");
const replayTime = byId("replay-time");
let scrubbing = false;
let replayPaused = false;
function showReplayBar(duration) {
  replayBar.hidden = false;
  replaySlider.max = String(Math.max(1, Math.ceil(duration || 1)));
  replaySlider.value = "0";
  replayPaused = false;
  replayPause.textContent = "Pause";
  replayTime.textContent = `0 s / ${fmtDuration(duration)}`;
}
replaySlider.addEventListener("input", () => {
  scrubbing = true;
  replayTime.textContent = `${fmtDuration(Number(replaySlider.value))} / ${fmtDuration(Number(replaySlider.max))}`;
});
replaySlider.addEventListener("change", () => {
  scrubbing = false;
  send({ type: "replay_control", seek_s: Number(replaySlider.value) });
});
replayPause.addEventListener("click", () => {
  replayPaused = !replayPaused;
  replayPause.textContent = replayPaused ? "Resume" : "Pause";
  send({ type: "replay_control", paused: replayPaused });
});

/** Enable the buttons that make sense now. */
function updateControls() {
  const s = app.state;
  const c = s.connected;
  byId("confirm-btn").disabled = !(c && s.pending === "interpretation");
  byId("cancel-btn").disabled = !(c && s.pending === "interpretation");
  byId("stop-btn").disabled = !(c && s.running);
  byId("send-btn").disabled = !c;
  pickers.elements.replayBtn.disabled = !(c && !s.running && pickers.replayRun());
  document.body.dataset.running = s.running ? "1" : "0";
}

// ---------------------------------------------------------------------------------- messages
const handlers = {
  hello(m) {
    const first = !app.state.hello;
    app.state.hello = m;
    app.state.sessionId = m.session_id ?? null;
    pickers.setHello(m);
    if (first) chat.add("note", "Connected. Pick a scenario above, then tell the vehicle what to do, e.g. \"transit the canyon\".");
    else chat.add("note", "Connected again (a new session).");
  },

  world(m) {
    app.world = m;
    byId("view3d-hint").hidden = true;
    scene.setWorld(m);
    map2d.setWorld(m);
    byId("map2d").hidden = !byId("map2d-toggle").checked; // hidden until there is a map to show
    telemetry.clear();
    cameras.clear();
    tasks.clear();
    // a new world: the last mission's outcome and log belong to the old one
    if (!app.state.running) {
      app.state.outcome = null;
      outcome.clear();
      events.clear();
    }
  },

  interpretation: (m) => chat.interpretation(m),
  question: (m) => chat.question(m),
  refusal: (m) => chat.refusal(m),
  error: (m) => chat.error(m),
  photo: (m) => chat.photo(m),

  mission(m) {
    app.state.mission = m;
    if (m.state === "running") {
      app.state.running = true;
      app.state.outcome = null;
      scene.resetMission();
      map2d.reset();
      tasks.clear();
      events.clear();
      telemetry.clear();
      if (!m.replay && Array.isArray(app.state.goalTasks)) tasks.setGoal(app.state.goalTasks);
      if (m.replay) showReplayBar(m.duration_s);
      else replayBar.hidden = true;
      const what = m.replay ? `Replaying ${m.run || "a run"}` : "Mission running";
      outcome.running(`${what}...`);
      events.note(`${what}${m.run && !m.replay ? ` (run ${m.run})` : ""}`);
      chat.add("note", m.replay ? `${what}.` : "On my way. Press Stop to abort.");
      // The speed picker may have changed since `start` (and `replay` carries no speed): tell the server.
      const sp = pickers.speed();
      if (m.replay || !app.state.lastStart || app.state.lastStart.speed !== sp) send({ type: "speed", speed: sp });
    } else {
      // "finished" (or "cancelled", which the server sends after `cancel`)
      app.state.running = false;
      replayBar.hidden = true;
      telemetry.finished(m.state === "cancelled" ? "cancelled" : "finished");
      if (m.state === "finished") {
        if (Array.isArray(m.runs)) pickers.setRuns(m.runs);
        else if (m.run && !m.replay) pickers.addRun(m.run);
        if (!app.state.outcome) outcome.running("Finished.");
      }
    }
  },

  telemetry(m) {
    app.lastTelemetry = m;
    app.telemetryCount++;
    telemetry.update(m);
    if (!replayBar.hidden && !scrubbing && typeof m.time_s === "number") {
      replaySlider.value = String(Math.round(m.time_s));
      replayTime.textContent = `${fmtDuration(m.time_s)} / ${fmtDuration(Number(replaySlider.max))}`;
    }
    if (app.state.outcome) telemetry.finished("finished"); // a last snapshot after the outcome
    scene.telemetry(m);
    map2d.telemetry(m);
  },

  tasks(m) {
    app.state.tasks = m;
    tasks.update(m);
  },

  replay_reset() {
    // the replay went back in time: what was drawn and logged after that time is gone
    scene.resetMission();
    map2d.reset();
    events.clear();
    tasks.clear();
    app.state.outcome = null;
  },

  belief: (m) => scene.setBelief(m),
  camera: (m) => cameras.update(m),
  event: (m) => events.event(m),

  outcome(m) {
    app.state.outcome = m.summary || {};
    outcome.show(app.state.outcome);
    tasks.finish(app.state.outcome);
    telemetry.finished("finished");
    chat.add("bot outcome", outcome.sentence(app.state.outcome));
  },

  pong() {},
};

/** Feed one server message to the page (also the test hook `handle`). */
function handle(msg) {
  if (typeof msg === "string") {
    try {
      msg = JSON.parse(msg);
    } catch (err) {
      console.warn("not JSON from the server:", msg.slice(0, 200));
      return;
    }
  }
  if (!msg || typeof msg !== "object") return;
  const type = String(msg.type);
  app.counts[type] = (app.counts[type] || 0) + 1;
  app.messages.push(msg);
  if (app.messages.length > MAX_KEPT) app.messages.splice(0, app.messages.length - MAX_KEPT);
  const h = handlers[type];
  if (!h) {
    console.warn("unknown message type", type);
    return;
  }
  try {
    h(msg);
  } catch (err) {
    app.state.handlerErrors++;
    app.state.lastError = `${type}: ${err && err.message}`;
    console.error(`handling ${type} failed:`, err);
  }
  updateControls();
}

// ---------------------------------------------------------------------------------- connection
let backoffMs = 500;
let pingTimer = 0;

function send(obj) {
  const ws = app.ws;
  if (!ws || ws.readyState !== WebSocket.OPEN) {
    if (obj.type !== "ping") chat.add("error", "Not connected to the server; nothing was sent. Reconnecting...");
    return false;
  }
  ws.send(JSON.stringify(obj));
  app.sent.push(obj);
  if (app.sent.length > MAX_SENT) app.sent.shift();
  return true;
}

function wsUrl() {
  const proto = location.protocol === "https:" ? "wss:" : "ws:";
  return `${proto}//${location.host}/ws`;
}

function connect() {
  connection.set("connecting");
  let ws;
  try {
    ws = new WebSocket(wsUrl());
  } catch (err) {
    scheduleReconnect();
    return;
  }
  app.ws = ws;
  ws.addEventListener("open", () => {
    if (app.ws !== ws) return;
    app.state.connected = true;
    app.state.connection = "connected";
    backoffMs = 500;
    connection.set("connected");
    clearInterval(pingTimer);
    pingTimer = setInterval(() => send({ type: "ping" }), PING_EVERY_MS);
    updateControls();
  });
  ws.addEventListener("message", (ev) => {
    if (app.ws === ws && typeof ev.data === "string") handle(ev.data);
  });
  ws.addEventListener("close", () => {
    if (app.ws !== ws) return;
    const wasConnected = app.state.connected;
    app.state.connected = false;
    app.state.connection = "disconnected";
    clearInterval(pingTimer);
    if (wasConnected) {
      // the server's session (and its simulation) ended with the connection
      const lost = app.state.running ? " The mission on it has ended." : "";
      chat.add("note", `Lost the connection to the server.${lost} Reconnecting...`);
      app.state.running = false;
      chat.clearPending();
    }
    scheduleReconnect();
    updateControls();
  });
}

function scheduleReconnect() {
  const delay = backoffMs + Math.floor(Math.random() * 250);
  backoffMs = Math.min(backoffMs * 2, 10000);
  app.state.reconnects++;
  connection.set("disconnected", `retrying in ${Math.max(1, Math.round(delay / 1000))} s`);
  setTimeout(connect, delay);
}

updateControls();
connect();
