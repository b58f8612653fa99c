// Small helpers: DOM look-up and number formatting in plain words for the operator.

/** The element with this id (throws a clear error if index.html lacks it). */
export function byId(id) {
  const el = document.getElementById(id);
  if (!el) throw new Error(`index.html has no element #${id}`);
  return el;
}

/** A new element with a class and text content. */
export function el(tag, className, text) {
  const e = document.createElement(tag);
  if (className) e.className = className;
  if (text !== undefined && text !== null) e.textContent = String(text);
  return e;
}

export function isNum(x) {
  return typeof x === "number" && Number.isFinite(x);
}

/** A number with a fixed number of decimals, or "-" when missing. */
export function fmt(x, digits = 1, unit = "") {
  if (!isNum(x)) return "-";
  return x.toFixed(digits) + (unit ? " " + unit : "");
}

/** Seconds as "42.0 s", "3 min 05 s" or "1 h 02 min". */
export function fmtDuration(s) {
  if (!isNum(s)) return "-";
  if (s < 60) return `${s.toFixed(1)} s`;
  const m = Math.floor(s / 60);
  if (m < 60) return `${m} min ${String(Math.floor(s - 60 * m)).padStart(2, "0")} s`;
  const h = Math.floor(m / 60);
  return `${h} h ${String(m - 60 * h).padStart(2, "0")} min`;
}

/** Metres as "850 m" or "1.85 km". */
export function fmtDistance(m) {
  if (!isNum(m)) return "-";
  return m >= 1000 ? `${(m / 1000).toFixed(2)} km` : `${m.toFixed(0)} m`;
}

const COMPASS = ["N", "NNE", "NE", "ENE", "E", "ESE", "SE", "SSE", "S", "SSW", "SW", "WSW", "W", "WNW", "NW", "NNW"];

/** Degrees clockwise from north -> [0, 360). */
export function normDeg(deg) {
  return ((deg % 360) + 360) % 360;
}

/** A compass point ("NE") for a direction in degrees from north. */
export function compass(deg) {
  return COMPASS[Math.round(normDeg(deg) / 22.5) % 16];
}

/** "087° (E)" */
export function fmtHeading(deg) {
  if (!isNum(deg)) return "-";
  const d = normDeg(deg);
  return `${String(Math.round(d) % 360).padStart(3, "0")}° (${compass(d)})`;
}

/** A current [vn, ve] in m/s as "0.42 m/s toward NE (045°)" (the direction it flows to). */
export function fmtCurrent(ne) {
  if (!Array.isArray(ne) || ne.length < 2 || !isNum(ne[0]) || !isNum(ne[1])) return "-";
  const speed = Math.hypot(ne[0], ne[1]);
  if (speed < 0.005) return "still water";
  const dir = normDeg((Math.atan2(ne[1], ne[0]) * 180) / Math.PI);
  return `${speed.toFixed(2)} m/s toward ${compass(dir)} (${String(Math.round(dir) % 360).padStart(3, "0")}°)`;
}

/** snake_case / kebab-case names in plain words: "replan_motion" -> "replan motion". */
export function words(name) {
  return String(name ?? "").replace(/[_-]+/g, " ").trim();
}

/** A short, readable rendering of an event's data object ("reason: check failed, distance: 12.5"). */
export function fmtData(data, skip = []) {
  if (!data || typeof data !== "object") return "";
  const parts = [];
  for (const [k, v] of Object.entries(data)) {
    if (skip.includes(k) || v === null || v === undefined) continue;
    let s;
    if (isNum(v)) s = Number.isInteger(v) ? String(v) : String(Math.round(v * 100) / 100);
    else if (typeof v === "string") s = words(v);
    else if (typeof v === "boolean") s = v ? "yes" : "no";
    else if (Array.isArray(v) && v.length <= 4 && v.every(isNum)) s = v.map((x) => Math.round(x * 10) / 10).join(", ");
    else if (Array.isArray(v) && v.every((x) => typeof x === "string")) s = v.map(words).join(", ");
    else continue; // nested structures: too technical for the log
    if (s.length > 120) s = s.slice(0, 117) + "...";
    parts.push(`${words(k)}: ${s}`);
  }
  return parts.join(", ");
}

/** Decode base64 to bytes (Uint8Array). */
export function b64ToBytes(b64) {
  const bin = atob(b64);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}
