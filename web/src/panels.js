// The pickers in the top bar and the live panels: telemetry, cameras, tasks, event log, outcome,
// connection status.

import { byId, el, fmt, fmtCurrent, fmtData, fmtDistance, fmtDuration, fmtHeading, isNum, words } from "./format.js";

const PIPELINE_LABELS = {
  ltm: "Tasks + motion, replans (LTM)",
  lm: "Motion planner only (LM)",
  llm: "Language model only, straight legs (LLM)",
};
const BACKEND_LABELS = {
  offline: "Offline interpreter",
  openai: "OpenAI model",
  replay: "Recorded answers",
};
const OUTCOME_WORDS = {
  success: "Success",
  collision: "Collision",
  timeout: "Out of time",
  aborted: "Aborted",
  infeasible: "Not possible",
};
const MAX_EVENTS = 300;
// event data that is too technical (or repeated) for the operator's log
const NOISY_KEYS = ["pipeline", "primitives", "start_pose", "expansions", "plan_time_ms", "wall_s"];

/** An action as the planner names it ("move_forward(p0, p1)") in plain words ("move forward"). */
function taskWords(task) {
  return words(String(task).replace(/\(.*\)\s*$/, ""));
}

function idOf(x) {
  return typeof x === "string" ? x : x && (x.id ?? x.name);
}

/** Replace a <select>'s options, keeping the current choice when it is still offered. */
function fillSelect(select, items, labelOf, preferred) {
  const keep = select.value;
  select.textContent = "";
  for (const it of items) {
    const id = idOf(it);
    if (id === undefined || id === null) continue;
    const opt = el("option", null, labelOf(it, id));
    opt.value = String(id);
    if (typeof it === "object" && it.title) opt.title = `${id}: ${it.title}`;
    select.appendChild(opt);
  }
  const values = [...select.options].map((o) => o.value);
  if (values.includes(keep)) select.value = keep;
  else if (preferred && values.includes(preferred)) select.value = preferred;
}

// ---------------------------------------------------------------------------------- pickers
export function createPickers() {
  const scenario = byId("scenario-select");
  const seed = byId("seed-input");
  const pipeline = byId("pipeline-select");
  const backend = byId("backend-select");
  const speed = byId("speed-select");
  const replay = byId("replay-select");
  const replayBtn = byId("replay-btn");

  function setRuns(runs) {
    const keep = replay.value;
    replay.textContent = "";
    if (!runs.length) {
      const opt = el("option", null, "(no runs yet)");
      opt.value = "";
      replay.appendChild(opt);
      return;
    }
    for (const r of runs) {
      const name = idOf(r);
      const opt = el("option", null, name);
      opt.value = name;
      replay.appendChild(opt);
    }
    if (runs.map(idOf).includes(keep)) replay.value = keep;
  }

  return {
    elements: { scenario, seed, pipeline, backend, speed, replay, replayBtn },

    setHello(h) {
      if (Array.isArray(h.scenarios) && h.scenarios.length) {
        fillSelect(scenario, h.scenarios, (s, id) => (s.title ? `${s.title}` : id), "canyon-v0");
      }
      if (Array.isArray(h.pipelines) && h.pipelines.length) {
        fillSelect(pipeline, h.pipelines, (p, id) => p.title || PIPELINE_LABELS[id] || id, "ltm");
      }
      if (Array.isArray(h.backends) && h.backends.length) {
        fillSelect(backend, h.backends, (b, id) => b.title || BACKEND_LABELS[id] || id, "offline");
      }
      if (Array.isArray(h.runs)) setRuns(h.runs);
    },

    setRuns,

    /** Add a run (e.g. the one just finished) to the replay list if it is not there yet. */
    addRun(name) {
      if (!name) return;
      const names = [...replay.options].map((o) => o.value).filter(Boolean);
      if (names.includes(name)) return;
      setRuns([name, ...names]);
      replay.value = name;
    },

    /** The fields of a `start` message from the pickers. */
    startFields() {
      let s = Math.floor(Number(seed.value));
      if (!Number.isFinite(s) || s < 0) s = 0;
      if (s > 4294967295) s = 4294967295;
      seed.value = String(s);
      return {
        scenario: scenario.value || "canyon-v0",
        seed: s,
        pipeline: pipeline.value || "ltm",
        backend: backend.value || "offline",
        speed: this.speed(),
      };
    },

    speed() {
      const v = Number(speed.value);
      return Number.isFinite(v) && v >= 0 ? v : 0;
    },

    replayRun() {
      return replay.value;
    },
  };
}

// ---------------------------------------------------------------------------------- telemetry
export function createTelemetry() {
  const f = {
    time: byId("tm-time"),
    depth: byId("tm-depth"),
    altitude: byId("tm-altitude"),
    speed: byId("tm-speed"),
    heading: byId("tm-heading"),
    current: byId("tm-current"),
    distance: byId("tm-distance"),
    replans: byId("tm-replans"),
    task: byId("tm-task"),
  };
  const set = (node, text) => {
    if (node.textContent !== text) node.textContent = text;
  };
  return {
    update(t) {
      set(f.time, fmtDuration(t.time_s));
      set(f.depth, fmt(t.depth_m, 1, "m"));
      set(f.altitude, fmt(t.altitude_m, 1, "m"));
      set(f.speed, fmt(t.speed_m_s, 2, "m/s"));
      const hd = isNum(t.heading_deg) ? t.heading_deg : isNum(t.yaw_rad) ? (t.yaw_rad * 180) / Math.PI : null;
      set(f.heading, fmtHeading(hd));
      set(f.current, fmtCurrent(t.current_ne_m_s));
      set(f.distance, fmtDistance(t.distance_to_go_m));
      set(f.replans, isNum(t.replans) ? String(t.replans) : "-");
      set(f.task, t.task ? taskWords(t.task) : "-");
      f.altitude.classList.toggle("warn", isNum(t.altitude_m) && t.altitude_m < 3);
    },
    clear() {
      for (const node of Object.values(f)) set(node, "-");
      f.altitude.classList.remove("warn");
    },
  };
}

// ---------------------------------------------------------------------------------- cameras
export function createCameras() {
  const rgb = byId("camera-rgb");
  const depth = byId("camera-depth");
  const time = byId("camera-time");
  return {
    update(m) {
      if (typeof m.rgb_png_b64 === "string" && m.rgb_png_b64) {
        rgb.src = "data:image/png;base64," + m.rgb_png_b64;
        rgb.alt = "Camera picture";
      }
      if (typeof m.depth_png_b64 === "string" && m.depth_png_b64) {
        depth.src = "data:image/png;base64," + m.depth_png_b64;
        depth.alt = "Depth picture (near bright, far dark)";
      }
      time.textContent = isNum(m.time_s) ? `at ${fmtDuration(m.time_s)}` : "";
    },
    clear() {
      rgb.removeAttribute("src");
      depth.removeAttribute("src");
      time.textContent = "";
    },
  };
}

// ---------------------------------------------------------------------------------- tasks
export function createTasks() {
  const list = byId("task-list");
  const counts = byId("task-counts");
  return {
    update(m) {
      list.textContent = "";
      let active = null;
      // the operator's tasks (from the goal) first, with their status; the planner's actions beneath
      const goalTasks = Array.isArray(m.goal_tasks) ? m.goal_tasks : [];
      for (const gt of goalTasks) {
        const status = ["done", "active", "pending", "failed", "skipped"].includes(gt.status) ? gt.status : "pending";
        const li = el("li", "goal-task", `${words(String(gt.label ?? ""))} — ${status}`);
        li.dataset.status = status;
        list.appendChild(li);
      }
      const items = goalTasks.length ? (m.items || []).filter((it) => it.status === "active") : m.items || [];
      for (const it of items) {
        const status = ["done", "active", "pending"].includes(it.status) ? it.status : "pending";
        const raw = String(it.label ?? "");
        // plain words from the server; raw planner actions ("move_forward(p0, p1)") made readable
        const li = el("li", null, /^[a-z_]+\(.*\)$/.test(raw) ? taskWords(raw) : raw);
        li.dataset.status = status;
        list.appendChild(li);
        if (status === "active") active = li;
      }
      const done = goalTasks.length ? goalTasks.filter((t) => t.status === "done").length
        : isNum(m.done_count) ? m.done_count : 0;
      const pending = goalTasks.length ? goalTasks.filter((t) => t.status === "pending" || t.status === "active").length
        : isNum(m.pending_count) ? m.pending_count : 0;
      counts.textContent = `${done} done / ${pending} pending`;
      counts.dataset.done = String(done);
      counts.dataset.pending = String(pending);
      if (active) list.scrollTop = Math.max(0, active.offsetTop - list.offsetTop - 24);
    },
    clear() {
      list.textContent = "";
      counts.textContent = "";
    },
  };
}

// ---------------------------------------------------------------------------------- event log
export function createEventLog() {
  const log = byId("event-log");
  function add(li) {
    log.insertBefore(li, log.firstChild); // newest on top
    while (log.childElementCount > MAX_EVENTS) log.removeChild(log.lastChild);
  }
  return {
    /** An `event` message: {time_s, kind, name, data}. */
    event(m) {
      const name = String(m.name ?? "");
      const kind = String(m.kind ?? "");
      const data = m.data && typeof m.data === "object" ? m.data : {};
      const li = el("li", "ev");
      li.dataset.kind = kind;
      li.dataset.name = name;
      const replan = /replan/i.test(name) || /replan/i.test(kind);
      if (replan) li.classList.add("replan");
      if (/ask_operator|question/i.test(name)) li.classList.add("ask");
      if (kind === "outcome") li.classList.add("outcome");
      li.appendChild(el("span", "ev-time", isNum(m.time_s) ? fmtDuration(m.time_s) : ""));
      li.appendChild(el("span", "ev-kind", words(kind)));
      li.appendChild(el("span", "ev-name", words(name)));
      // the reason of a replan is what the operator wants to see: highlighted
      const showReason = replan && data.reason !== undefined && data.reason !== null;
      if (showReason) li.appendChild(el("span", "ev-reason", words(data.reason)));
      const rest = fmtData(data, showReason ? ["reason", ...NOISY_KEYS] : NOISY_KEYS);
      if (rest) li.appendChild(el("span", "ev-data", rest));
      add(li);
    },
    /** A line of our own (mission started ...). */
    note(text) {
      const li = el("li", "ev note");
      li.appendChild(el("span", "ev-name", text));
      add(li);
    },
    clear() {
      log.textContent = "";
    },
  };
}

// ---------------------------------------------------------------------------------- outcome
export function createOutcome() {
  const box = byId("outcome");
  const body = byId("outcome-body");
  function row(dl, name, value) {
    dl.appendChild(el("dt", null, name));
    dl.appendChild(el("dd", null, value));
  }
  return {
    /** An `outcome` message: {summary}. */
    show(summary) {
      const s = summary || {};
      const outcome = String(s.outcome ?? (s.success ? "success" : "aborted"));
      box.dataset.outcome = outcome;
      body.textContent = "";
      body.className = "";
      body.appendChild(el("div", "outcome-word", OUTCOME_WORDS[outcome] || words(outcome)));
      if (s.reason) body.appendChild(el("div", "outcome-reason", s.reason));
      const dl = el("dl", "outcome-numbers");
      row(dl, "Path flown", fmtDistance(s.path_length_m));
      row(dl, "Mission time", fmtDuration(s.mission_time_s ?? s.sim_time_s));
      row(dl, "Planning time", isNum(s.planning_time_s) ? `${s.planning_time_s.toFixed(2)} s` : "-");
      row(dl, "Replans", isNum(s.replans) ? String(s.replans) : "-");
      row(dl, "Collisions", isNum(s.collisions) ? String(s.collisions) : "-");
      body.appendChild(dl);
    },
    running(text) {
      delete box.dataset.outcome;
      body.className = "muted";
      body.textContent = text;
    },
    clear() {
      delete box.dataset.outcome;
      body.className = "muted";
      body.textContent = "No mission yet.";
    },
    /** One line for the chat ("Success: 1.93 km in 24 min 10 s, 3 replans, no collisions."). */
    sentence(summary) {
      const s = summary || {};
      const word = OUTCOME_WORDS[s.outcome] || words(s.outcome || "finished");
      const parts = [];
      if (isNum(s.path_length_m)) parts.push(`${fmtDistance(s.path_length_m)} flown`);
      const t = s.mission_time_s ?? s.sim_time_s;
      if (isNum(t)) parts.push(`in ${fmtDuration(t)}`);
      if (isNum(s.replans)) parts.push(`${s.replans} replan${s.replans === 1 ? "" : "s"}`);
      if (isNum(s.collisions)) parts.push(s.collisions ? `${s.collisions} collision${s.collisions === 1 ? "" : "s"}` : "no collisions");
      let text = `Mission finished: ${word}`;
      if (parts.length) text += ` (${parts.join(", ")})`;
      if (s.reason) text += `. ${s.reason}`;
      return /[.!?]$/.test(text) ? text : text + ".";
    },
  };
}

// ---------------------------------------------------------------------------------- connection
export function createConnectionStatus() {
  const node = byId("connection-status");
  return {
    set(state, detail) {
      node.dataset.state = state;
      const base = { connected: "Connected", connecting: "Connecting...", disconnected: "Disconnected" }[state] || state;
      node.textContent = detail ? `${base} - ${detail}` : base;
    },
  };
}
