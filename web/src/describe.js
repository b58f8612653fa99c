// Plain words for the operator: the goal's tasks and the executive's log records.
//
// The server sends the executive's records as they are ({time_s, kind: category, name: kind, data});
// this module turns the ones an operator cares about into a sentence and a class:
//   "replan"  the plan changed (a wall ahead, a leg that could not be planned ...)
//   "safety"  the safety envelope acted, or the mission is in trouble
//   "task"    an operator's task began or ended; a photo
//   "routine" the many small steps (a leg planned, a check passed): shown quietly
// Every record keeps its raw form one click away (see panels.js).

import { isNum, words } from "./format.js";

function r1(x) {
  return isNum(x) ? String(Math.round(x * 10) / 10) : "?";
}
function r0(x) {
  return isNum(x) ? String(Math.round(x)) : "?";
}
function target(t) {
  return t ? words(String(t)) : "";
}

const REASONS = {
  leg: "the next leg could not be planned",
  "leg+current_margin": "no leg fits with the current's margin",
  obstacle_on_path: "a new obstacle lies on the planned path",
  legs_exhausted: "the planned legs are used up",
  check_failed: "a check failed",
  off_track: "the vehicle was off its track",
  drift: "the current pushed the vehicle off course",
  timeout: "a leg took too long",
};

/** The reason code of a replan in words. */
export function reasonWords(reason) {
  if (reason === null || reason === undefined) return "";
  const r = String(reason);
  return REASONS[r] || words(r);
}

/** One of the goal's tasks ({action, landmark_id | region_id | target ...}) as the operator says it. */
export function goalTaskWords(t) {
  const a = String(t && t.action ? t.action : "");
  const what = target(t && (t.landmark_id ?? t.region_id ?? t.target ?? t.id));
  switch (a) {
    case "transit_canyon":
      return "Transit the canyon to its exit";
    case "inspect_object":
      return `Inspect the ${what || "object"} (photos from four sides)`;
    case "go_to_landmark":
      return `Go to the ${what || "landmark"}`;
    case "take_photo":
      return what ? `Photograph the ${what}` : "Take a photo";
    case "return_home":
      return "Return to the start";
    case "survey_area":
      return `Survey ${what ? "the " + what : "the area"}`;
    case "orbit":
    case "circle_landmark":
      return `Circle the ${what || "landmark"}`;
    case "surface":
      return "Surface";
    default:
      return words(a) + (what ? ` ${what}` : "");
  }
}

/**
 * A log record -> {text, cls} or null when it is not worth a line.
 * @param {{time_s:number, kind:string, name:string, data:object}} m
 */
export function describeEvent(m) {
  const name = String(m.name ?? "");
  const kind = String(m.kind ?? "");
  const d = m.data && typeof m.data === "object" ? m.data : {};
  switch (name) {
    case "mission_start":
      return { text: `Mission started: "${d.command ?? ""}" (${words(d.scenario ?? "")}, seed ${d.seed ?? "?"})`, cls: "task" };
    case "goal":
      return d.goal && d.goal.kind === "clarification"
        ? { text: "Asked the operator a question", cls: "task" }
        : { text: "Understood the command", cls: "routine" };
    case "goal_tasks":
      return Array.isArray(d.tasks) && d.tasks.length
        ? { text: `Tasks: ${d.tasks.map(goalTaskWords).join("; ")}`, cls: "task" }
        : null;
    case "task_begin":
      return { text: `Started task ${isNum(d.index) ? d.index + 1 : ""}: ${goalTaskWords({ action: d.action, target: d.target })}`, cls: "task" };
    case "task_end":
      return {
        text: `Task ${isNum(d.index) ? d.index + 1 : ""} ${d.status === "done" ? "done" : words(d.status ?? "ended")}` +
          `: ${goalTaskWords({ action: d.action, target: d.target })}${d.reason ? ` (${d.reason})` : ""}`,
        cls: d.status === "done" ? "task" : "safety",
      };
    case "photo":
      return { text: `Took a photo${d.target ? ` of the ${target(d.target)}` : ""}`, cls: "task" };
    case "photo_pass_missed":
      return { text: `Missed the photo pass at the ${target(d.target)}: came no closer than ${r0(d.closest_m)} m; trying again`, cls: "replan" };
    case "replan_task":
      return { text: `Replanned the tasks: ${reasonWords(d.reason)}`, cls: "replan" };
    case "replan_motion":
      return { text: `Replanned the path: ${reasonWords(d.reason)}`, cls: "replan" };
    case "obstacle_on_path":
      return { text: "Saw an obstacle on the planned path", cls: "replan" };
    case "motion_infeasible":
      return { text: `No path found for the next leg (${d.consecutive ?? 1} in a row)`, cls: "replan" };
    case "motion_plan_failed":
      return { text: `Path planning failed: ${d.message || words(d.status ?? "")}`, cls: "replan" };
    case "short_plans":
      return { text: `Only short paths found (${d.count ?? "?"} in a row, ${r1(d.path_length_m)} m): slowing down to look around`, cls: "replan" };
    case "no_escape_after_leg":
      return { text: "No way on after this leg", cls: "safety" };
    case "perception_manoeuvre":
      return { text: "Turning to look around with the sensors", cls: "routine" };
    case "loiter":
      return { text: `Holding position (circling to ${d.side ?? "one side"})`, cls: "routine" };
    case "terrain_floor":
      return { text: `Seabed close below (${r1(d.altitude_m)} m): keeping above ${r1(d.depth_limit_m)} m depth`, cls: "safety" };
    case "safety_min_altitude":
      return { text: `Safety: too close to the seabed (${r1(d.altitude_m)} m)`, cls: "safety" };
    case "safety_geofence":
      return { text: "Safety: reached the edge of the allowed area", cls: "safety" };
    case "abort_and_surface":
      return { text: "Aborting the mission and surfacing", cls: "safety" };
    case "sim_left_map":
      return { text: "The vehicle left the mapped area", cls: "safety" };
    case "timeout":
      return { text: `Out of time (${r0(d.max_time_s)} s)`, cls: "safety" };
    case "gps_fix":
      return { text: `GPS fix at the surface: position corrected by ${r1(d.correction_m)} m`, cls: "routine" };
    case "check":
      return d.ok === false
        ? { text: `Check failed${isNum(d.cross_track_m) ? `: ${r1(d.cross_track_m)} m off track` : ""}${d.hits_near_path ? `, ${d.hits_near_path} laser hits near the path` : ""}`, cls: "replan" }
        : { text: "Check passed: the way is clear and the vehicle on track", cls: "routine" };
    case "motion":
      if (kind === "plan") {
        if (d.status && d.status !== "found") return { text: `No path for the leg: ${words(d.status)}`, cls: "replan" };
        const parts = [];
        if (isNum(d.turn_left_deg) && d.turn_left_deg > 0) parts.push(`turn left ${r0(d.turn_left_deg)}°`);
        if (isNum(d.turn_right_deg) && d.turn_right_deg > 0) parts.push(`turn right ${r0(d.turn_right_deg)}°`);
        if (isNum(d.move_forward_m) && d.move_forward_m > 0) parts.push(`forward ${r0(d.move_forward_m)} m`);
        return { text: `Planned a leg of ${r1(d.path_length_m)} m${parts.length ? ` (${parts.join(", ")})` : ""}`, cls: "routine" };
      }
      break;
    case "task":
      if (kind === "plan") {
        return { text: `Planned ${d.legs ?? "?"} leg${d.legs === 1 ? "" : "s"}${d.reason && d.reason !== "start" ? ` (${reasonWords(d.reason)})` : ""}`, cls: d.reason && d.reason !== "start" ? "replan" : "routine" };
      }
      return null; // the executive's task pointer: the task panel shows it
    case "execute":
      return { text: `Doing: ${words(String(d.action ?? ""))}`, cls: "routine" };
    case "open_loop_sequence":
      return { text: `Planned ${Array.isArray(d.actions) ? d.actions.length : "?"} straight-leg actions (no replanning)`, cls: "routine" };
    default:
      break;
  }
  if (/replan/i.test(name)) return { text: `Replanned: ${reasonWords(d.reason) || words(name)}`, cls: "replan" };
  if (/safety|abort|collision/i.test(name)) return { text: words(name), cls: "safety" };
  return { text: words(name || kind), cls: "routine" };
}
