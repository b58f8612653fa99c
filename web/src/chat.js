// The chat panel: the message log, the command input, the interpretation box and the
// confirm / cancel / stop buttons.
//
// What the input sends depends on what is pending (app.state.pending):
//   null             -> `start` {command, scenario, seed, pipeline, backend, speed} (from the pickers)
//   "question"       -> `answer` {text}
//   "interpretation" -> "yes"/"go"/"ok" confirms, "no"/"cancel" cancels, anything else is a new
//                       command (`start`), which replaces the interpretation.

import { goalTaskWords } from "./describe.js";
import { byId, el } from "./format.js";

const MAX_CHAT = 400;
const YES = /^(y|yes|ok|okay|go|go ahead|confirm|do it|sure)[.!]*$/i;
const NO = /^(n|no|cancel|stop|abort|never mind|nevermind)[.!]*$/i;
const PLACEHOLDER_COMMAND = "Tell the vehicle what to do, e.g. transit the canyon";
const PLACEHOLDER_ANSWER = "Your answer...";
const PLACEHOLDER_CONFIRM = "Type yes to go ahead, no to cancel, or a new command";

export function createChat(app, pickers) {
  const log = byId("chat-log");
  const input = byId("command-input");
  const sendBtn = byId("send-btn");
  const confirmBtn = byId("confirm-btn");
  const cancelBtn = byId("cancel-btn");
  const stopBtn = byId("stop-btn");
  const interp = byId("interpretation");
  const form = byId("command-form");
  const state = app.state;

  /** Append a message to the chat log; `kind` is user | bot | question | error | note. */
  function add(kind, text, extra) {
    const div = el("div", `msg ${kind}`);
    if (text) div.appendChild(el("div", "msg-text", text));
    if (extra) div.appendChild(extra);
    log.appendChild(div);
    while (log.childElementCount > MAX_CHAT) log.removeChild(log.firstChild);
    log.scrollTop = log.scrollHeight;
    return div;
  }

  function taskList(tasks) {
    const ol = el("ol", "plan-tasks");
    for (const t of tasks || []) ol.appendChild(el("li", null, String(t)));
    return ol;
  }

  function setMode() {
    const mode = state.pending === "question" ? "answer" : state.pending === "interpretation" ? "confirm" : "command";
    input.dataset.mode = mode;
    form.dataset.mode = mode;
    input.placeholder = mode === "answer" ? PLACEHOLDER_ANSWER : mode === "confirm" ? PLACEHOLDER_CONFIRM : PLACEHOLDER_COMMAND;
  }

  function hideInterpretation() {
    interp.hidden = true;
    interp.textContent = "";
    interp.classList.add("empty");
  }

  function clearPending() {
    state.pending = null;
    state.question = null;
    hideInterpretation();
    setMode();
    app.updateControls();
  }

  function startMission(command) {
    const fields = pickers.startFields();
    if (app.send({ type: "start", command, ...fields })) {
      state.pending = null;
      state.interpretation = null;
      hideInterpretation();
      setMode();
      state.lastStart = { command, ...fields };
      app.updateControls();
    }
  }

  function confirm() {
    if (state.pending !== "interpretation") return;
    if (app.send({ type: "confirm" })) {
      add("user", "Go ahead.");
      clearPending();
    }
  }

  function cancel() {
    if (state.pending !== "interpretation") return;
    if (app.send({ type: "cancel" })) {
      add("user", "Cancel.");
      add("note", "Cancelled: nothing moves. Type a new command when you are ready.");
      clearPending();
    }
  }

  function submit() {
    const text = input.value.trim();
    if (!text) return;
    if (!state.connected) {
      add("error", "Not connected to the server yet; your message was not sent. Please wait a moment.");
      return;
    }
    if (state.pending === "question") {
      if (app.send({ type: "answer", text })) {
        add("user", text);
        input.value = "";
        clearPending();
      }
      return;
    }
    if (state.pending === "interpretation") {
      if (YES.test(text)) {
        input.value = "";
        confirm();
        return;
      }
      if (NO.test(text)) {
        input.value = "";
        cancel();
        return;
      }
    }
    add("user", text);
    input.value = "";
    startMission(text);
  }

  input.addEventListener("keydown", (ev) => {
    if (ev.key === "Enter" && !ev.isComposing) {
      ev.preventDefault();
      submit();
    }
  });
  form.addEventListener("submit", (ev) => ev.preventDefault());
  sendBtn.addEventListener("click", submit);
  confirmBtn.addEventListener("click", confirm);
  cancelBtn.addEventListener("click", cancel);
  stopBtn.addEventListener("click", () => {
    if (app.send({ type: "stop" })) add("user", "Stop!");
  });
  setMode();

  return {
    add,

    /** `interpretation` {command, goal, summary, tasks, pipeline, backend, backend_used, fallback_reason} */
    interpretation(m) {
      state.pending = "interpretation";
      state.interpretation = m;
      // The plan once, in the operator's words: the goal's tasks. How the planner will fly them (legs,
      // replanning) is one line beneath, not a list of legs the planner has not chosen yet.
      const tasks = operatorTasks(m);
      state.goalTasks = tasks;
      const body = el("div", "msg-plan");
      if (tasks.length) body.appendChild(taskList(tasks));
      const how = howLine(m);
      if (how) body.appendChild(el("div", "plan-how", how));
      add("bot interpretation", `I understood: ${m.summary || m.command || "(no summary)"}`, body);

      interp.textContent = "";
      interp.classList.remove("empty");
      interp.appendChild(el("div", "interp-title", "Waiting for your go-ahead"));
      interp.appendChild(el("div", "interp-summary", m.summary || m.command || ""));
      interp.appendChild(el("div", "interp-meta", `${tasks.length || 1} task${tasks.length === 1 ? "" : "s"}, listed in the chat. Go ahead, or Cancel?`));
      // which language layer really answered: an LLM backend that fell back says so, with the reason
      const used = m.backend_used || m.backend;
      const language = used && (m.fallback_reason ? `language: ${used} (the ${m.backend} backend fell back: ${m.fallback_reason})`
        : `language: ${used}${m.backend && used !== m.backend ? ` (asked: ${m.backend})` : ""}`);
      const meta = [m.pipeline && `planner: ${m.pipeline}`, language].filter(Boolean).join(" · ");
      if (meta) interp.appendChild(el("div", "interp-meta", meta));
      interp.hidden = false;
      setMode();
      app.updateControls();
    },

    /** `question` {question}: the next thing typed is the answer. */
    question(m) {
      state.pending = "question";
      state.question = m.question;
      hideInterpretation();
      add("question", m.question || "(a question without text)");
      setMode();
      app.updateControls();
      input.focus();
    },

    /** `refusal` {reason} */
    refusal(m) {
      add("bot refusal", `I can't do that: ${m.reason || "no reason given"}`);
      clearPending();
    },

    /** `photo` {time_s, file, target, png_b64}: the photo the vehicle just took, in the chat. */
    photo(m) {
      const img = document.createElement("img");
      img.className = "chat-photo";
      img.alt = `photo of ${m.target || "the view ahead"}`;
      img.src = `data:image/png;base64,${m.png_b64 || ""}`;
      const what = m.target ? `the ${m.target}` : "the view ahead";
      add("bot photo", `Photo of ${what} (${m.file || "photo"})`, img);
    },

        /** `error` {message}: shown; the session continues (pending state kept). */
    error(m) {
      add("error", m.message || "The server reported an error.");
    },

    clearPending,
    setMode,
  };
}

/** The operator's tasks of an interpretation: from the goal (`goal.tasks`), in plain words. */
export function operatorTasks(m) {
  const goal = m && m.goal && typeof m.goal === "object" ? m.goal : null;
  if (goal && Array.isArray(goal.tasks) && goal.tasks.length) return goal.tasks.map(goalTaskWords);
  // no goal tasks: the preview's numbered lines ("1. inspect wreck"), without its header lines
  return (Array.isArray(m && m.tasks) ? m.tasks : []).map(String).filter((t) => /^\d+\.\s/.test(t)).map((t) => t.replace(/^\d+\.\s*/, ""));
}

/** One line on how the planner flies the tasks (never the legs: they are chosen as the vehicle goes). */
function howLine(m) {
  const p = m && m.pipeline;
  if (p === "ltm") return "Each task is flown leg by leg, planned on what the sensors see, and replanned when a check fails or a new obstacle shows up.";
  if (p === "lm") return "The motion planner flies to each task's goal, replanning on what the sensors see.";
  if (p === "llm") return "Straight legs as the language model set them: no replanning.";
  return "";
}
