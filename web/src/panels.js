// The pickers in the top bar and the live panels: telemetry, cameras, tasks, event log, outcome,
// connection status.

import { describeEvent, goalTaskWords } from "./describe.js";
import { byId, el, fmt, fmtCurrent, fmtDistance, fmtDuration, fmtHeading, isNum, words } from "./format.js";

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
  task_failed: "Task failed",
  constraint_violated: "Limit broken",
};

/** One of the operator's limits (a summary's `constraints` entry) in plain words. */
function limitWords(c) {
  const v = c.limit;
  switch (c.constraint) {
    case "max_depth_m": return `No deeper than ${v} m`;
    case "min_depth_m": return `No shallower than ${v} m`;
    case "min_altitude_m": return `At least ${v} m off the bottom`;
    case "speed_m_s": return `At ${isNum(v) ? v.toFixed(2) : v} m/s`;
    case "no_go": return `Keep away from the ${words(v)}`;
    case "no_go_area": return Array.isArray(v) ? `Keep out of ${v[2]} m around (${v[0]}, ${v[1]})` : "Keep out of an area";
    default: return words(c.constraint);
  }
}
const MAX_EVENTS = 300;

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
    /** The mission or replay has ended: nothing is being done any more. */
    finished(text) {
      set(f.task, text || "finished");
    },
  };
}

// ---------------------------------------------------------------------------------- cameras
export function createCameras() {
  const rgb = byId("camera-rgb");
  const depth = byId("camera-depth");
  const time = byId("camera-time");
  const caption = byId("camera-caption");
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
      // how the picture was taken (auto exposure, gain, nearest surface): it is never stretched
      caption.textContent = typeof m.rgb_caption === "string" ? m.rgb_caption : "";
      rgb.dataset.std = isNum(m.rgb_std) ? String(m.rgb_std) : "";
    },
    clear() {
      rgb.removeAttribute("src");
      depth.removeAttribute("src");
      time.textContent = "";
      caption.textContent = "";
    },
  };
}

// ---------------------------------------------------------------------------------- tasks
const GOAL_STATUS = ["done", "active", "pending", "failed", "skipped"];
const STATUS_WORDS = { done: "done", active: "now", pending: "to do", failed: "failed", skipped: "skipped" };

/**
 * The task panel: the operator's tasks (from the goal) with their status, and beneath the active
 * one the leg the planner is flying now. The counts are of the operator's tasks, so they stay the
 * same across replans (legs come and go; tasks do not).
 */
export function createTasks() {
  const list = byId("task-list");
  const counts = byId("task-counts");
  let goal = []; // [{label, status}] the operator's tasks
  let leg = null; // the planner's active step
  let final = false; // the outcome has come: statuses are the verified ones

  function render() {
    list.textContent = "";
    let active = null;
    for (const gt of goal) {
      const status = GOAL_STATUS.includes(gt.status) ? gt.status : "pending";
      const li = el("li", "goal-task");
      li.appendChild(el("span", "task-label", gt.label));
      li.appendChild(el("span", "task-status", gt.verdict || STATUS_WORDS[status]));
      li.dataset.status = status;
      if (gt.verified !== undefined) li.dataset.verified = gt.verified ? "1" : "0";
      list.appendChild(li);
      if (status === "active" && leg && !final) {
        const sub = el("li", "leg", leg);
        sub.dataset.status = "active";
        list.appendChild(sub);
        active = sub;
      }
    }
    if (!goal.length && leg && !final) {
      const li = el("li", "leg", leg);
      li.dataset.status = "active";
      list.appendChild(li);
      active = li;
    }
    const done = goal.filter((t) => t.status === "done").length;
    counts.textContent = goal.length ? `${done} of ${goal.length} done` : "";
    counts.dataset.done = String(done);
    counts.dataset.total = String(goal.length);
    if (active) list.scrollTop = Math.max(0, active.offsetTop - list.offsetTop - 24);
  }

  return {
    /** A `tasks` message: {items, goal_tasks}. */
    update(m) {
      if (final) return;
      if (Array.isArray(m.goal_tasks) && m.goal_tasks.length) {
        goal = m.goal_tasks.map((gt) => ({ label: goalLabel(gt.label), status: gt.status }));
      }
      const act = (m.items || []).find((it) => it.status === "active");
      if (act) {
        const raw = String(act.label ?? "");
        leg = /^[a-z_]+\(.*\)$/.test(raw) ? taskWords(raw) : raw;
      }
      render();
    },
    /** The operator's tasks from the confirmed goal, all to do. */
    setGoal(tasks) {
      final = false;
      leg = null;
      goal = (tasks || []).map((t) => ({ label: t, status: "pending" }));
      render();
    },
    /** The outcome: the summary's tasks with their verified statuses replace the live view. */
    finish(summary) {
      const ts = summary && Array.isArray(summary.tasks) ? summary.tasks : null;
      if (ts && ts.length) {
        goal = ts.map((t) => {
          const status = GOAL_STATUS.includes(t.status) ? t.status : "pending";
          const verdict = status === "done" ? (t.verified ? "done, verified" : "done, NOT verified")
            : status === "pending" || status === "active" ? "not reached" : STATUS_WORDS[status];
          return { label: goalLabel(`${t.action}${t.target ? " " + t.target : ""}`), status: status === "active" ? "pending" : status,
            verdict, verified: !!t.verified };
        });
      } else {
        goal = goal.map((g) => (g.status === "active" ? { ...g, status: "pending", verdict: "not reached" } : g));
      }
      final = true;
      leg = null;
      render();
    },
    clear() {
      goal = [];
      leg = null;
      final = false;
      list.textContent = "";
      counts.textContent = "";
    },
  };
}

/** "take_photo wreck" (the server's label) -> "Photograph the wreck". */
function goalLabel(label) {
  const [action, ...rest] = String(label ?? "").split(" ");
  return goalTaskWords({ action, target: rest.join(" ") || null });
}

// ---------------------------------------------------------------------------------- event log
/** The log in plain words; replans and safety events highlighted; the raw record one click away. */
export function createEventLog() {
  const log = byId("event-log");
  function add(li) {
    log.insertBefore(li, log.firstChild); // newest on top
    while (log.childElementCount > MAX_EVENTS) log.removeChild(log.lastChild);
  }
  return {
    /** An `event` message: {time_s, kind, name, data}. */
    event(m) {
      const said = describeEvent(m);
      if (!said) return;
      const li = el("li", `ev ${said.cls}`);
      li.dataset.kind = String(m.kind ?? "");
      li.dataset.name = String(m.name ?? "");
      const line = el("details", "ev-line");
      const head = el("summary");
      head.appendChild(el("span", "ev-time", isNum(m.time_s) ? fmtDuration(m.time_s) : ""));
      head.appendChild(el("span", "ev-text", said.text));
      line.appendChild(head);
      // the raw record, for the curious and for bug reports
      line.appendChild(el("pre", "ev-raw", JSON.stringify({ kind: m.kind, name: m.name, time_s: m.time_s, ...(m.data || {}) }, null, 1)));
      li.appendChild(line);
      add(li);
    },
    /** A line of our own (mission started ...). */
    note(text) {
      const li = el("li", "ev note");
      li.appendChild(el("span", "ev-text", text));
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
      // the operator's limits, each as the evaluator judged it on the true track
      if (Array.isArray(s.constraints) && s.constraints.length) {
        const ul = el("ul", "outcome-limits");
        for (const c of s.constraints) {
          const li = el("li", "limit");
          li.dataset.constraint = String(c.constraint ?? "");
          li.dataset.verified = c.verified ? "1" : "0";
          li.appendChild(el("span", "limit-label", limitWords(c)));
          li.appendChild(el("span", "limit-verdict", c.verified ? "kept" : "NOT kept"));
          if (c.verification) li.title = String(c.verification);
          li.appendChild(el("div", "limit-why", String(c.verification ?? "")));
          ul.appendChild(li);
        }
        body.appendChild(ul);
      }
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
