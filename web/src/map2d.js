// The 2-D map (#map2d): north up, east right, as on a chart. The true seabed shaded by depth, the
// landmarks and the canyon's entry and exit with their names, the planned path with its waypoints,
// the flown trail, and the vehicle as an arrow along its heading; a scale bar. Drawn on a canvas,
// on demand (after a message changed something).

import { isNum } from "./format.js";
import { niceStep, seabedColour, spacing } from "./scene3d.js";

function rampRGB(t) {
  return seabedColour(t).map((c) => Math.round(255 * c));
}

export function createMap2d(canvas) {
  const g = canvas.getContext("2d");
  let world = null;
  let seabed = null; // an offscreen canvas of the seabed, one pixel per grid cell
  let bounds = null; // {n0, n1, e0, e1}
  let trail = [];
  let plan = [];
  let vehicle = null; // {n, e, yaw}
  let raf = 0;
  const stat = { draws: 0, trailPoints: 0, waypoints: 0, landmarks: 0 };

  function request() {
    if (!raf) raf = requestAnimationFrame(draw);
  }

  function setWorld(w) {
    world = w;
    trail = [];
    plan = [];
    vehicle = null;
    seabed = null;
    bounds = null;
    if (!w || !Array.isArray(w.shape) || !Array.isArray(w.depth_m) || w.depth_m.length !== w.shape[0] * w.shape[1]) {
      request();
      return;
    }
    const [nx, ny] = w.shape;
    const [dn, de] = spacing(w.resolution_m);
    const [n0, e0] = w.origin_ne_m;
    bounds = { n0, n1: n0 + (nx - 1) * dn, e0, e1: e0 + (ny - 1) * de };
    let dmin = Infinity;
    let dmax = -Infinity;
    for (const d of w.depth_m) {
      if (d < dmin) dmin = d;
      if (d > dmax) dmax = d;
    }
    const off = document.createElement("canvas");
    off.width = ny;
    off.height = nx;
    const og = off.getContext("2d");
    const img = og.createImageData(ny, nx);
    for (let i = 0; i < nx; i++) {
      for (let j = 0; j < ny; j++) {
        const d = w.depth_m[i * ny + j];
        const c = d < 0 ? [107, 128, 77] : rampRGB((d - Math.max(0, dmin)) / Math.max(1e-6, dmax - Math.max(0, dmin)));
        const o = ((nx - 1 - i) * ny + j) * 4; // row 0 of the image is the north edge
        img.data[o] = c[0];
        img.data[o + 1] = c[1];
        img.data[o + 2] = c[2];
        img.data[o + 3] = 255;
      }
    }
    og.putImageData(img, 0, 0);
    seabed = off;
    stat.landmarks = (w.landmarks || []).length;
    if (Array.isArray(w.start_ned_m)) vehicle = { n: w.start_ned_m[0], e: w.start_ned_m[1], yaw: 0 };
    request();
  }

  function telemetry(t) {
    const p = Array.isArray(t.true_position_ned_m) ? t.true_position_ned_m : t.position_ned_m;
    if (Array.isArray(p) && p.length >= 2) {
      const yaw = isNum(t.yaw_rad) ? t.yaw_rad : isNum(t.heading_deg) ? (t.heading_deg * Math.PI) / 180 : 0;
      vehicle = { n: p[0], e: p[1], yaw };
    }
    if (Array.isArray(t.trail_ne_m)) for (const q of t.trail_ne_m) trail.push([q[0], q[1]]);
    if (Array.isArray(t.planned_path_ne_m)) plan = t.planned_path_ne_m.map((q) => [q[0], q[1]]);
    stat.trailPoints = trail.length;
    stat.waypoints = plan.length;
    request();
  }

  function reset() {
    trail = [];
    plan = [];
    request();
  }

  function draw() {
    raf = 0;
    const w = Math.max(1, canvas.clientWidth);
    const h = Math.max(1, canvas.clientHeight);
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
    }
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.fillStyle = "#061626";
    g.fillRect(0, 0, w, h);
    stat.draws++;
    if (!bounds) return;
    const spanN = bounds.n1 - bounds.n0;
    const spanE = bounds.e1 - bounds.e0;
    const scale = Math.min((w - 16) / Math.max(spanE, 1), (h - 16) / Math.max(spanN, 1)); // px per metre
    const ox = (w - spanE * scale) / 2;
    const oy = (h - spanN * scale) / 2;
    const X = (e) => ox + (e - bounds.e0) * scale;
    const Y = (n) => oy + (bounds.n1 - n) * scale;
    g.imageSmoothingEnabled = true;
    if (seabed) g.drawImage(seabed, ox, oy, spanE * scale, spanN * scale);
    const line = (pts, colour, width) => {
      if (pts.length < 2) return;
      g.strokeStyle = colour;
      g.lineWidth = width;
      g.beginPath();
      g.moveTo(X(pts[0][1]), Y(pts[0][0]));
      for (const q of pts) g.lineTo(X(q[1]), Y(q[0]));
      g.stroke();
    };
    line(trail, "#ffa94d", 2);
    line(plan, "#36e0ff", 1.2);
    g.fillStyle = "#36e0ff";
    for (const q of plan) g.fillRect(X(q[1]) - 1.5, Y(q[0]) - 1.5, 3, 3); // the waypoints
    g.font = "11px system-ui, sans-serif";
    const mark = (ne, colour, text) => {
      g.fillStyle = colour;
      g.beginPath();
      g.arc(X(ne[1]), Y(ne[0]), 4, 0, 2 * Math.PI);
      g.fill();
      g.fillStyle = "#fff";
      g.fillText(text, X(ne[1]) + 6, Y(ne[0]) - 4);
    };
    for (const lm of (world && world.landmarks) || []) {
      const p = lm.position_ned_m || [0, 0];
      mark(p, "#ffb347", lm.id || lm.kind || "");
    }
    if (world && Array.isArray(world.entry_ne_m)) mark(world.entry_ne_m, "#40c057", "Entry");
    if (world && Array.isArray(world.exit_ne_m)) mark(world.exit_ne_m, "#ff6b6b", "Exit");
    if (vehicle) {
      // an arrow along the heading (clockwise from north), long enough to read
      const x = X(vehicle.e);
      const y = Y(vehicle.n);
      const s = 9;
      g.save();
      g.translate(x, y);
      g.rotate(vehicle.yaw);
      g.fillStyle = "#ffd43b";
      g.strokeStyle = "#000";
      g.lineWidth = 1;
      g.beginPath();
      g.moveTo(0, -s * 1.4);
      g.lineTo(s * 0.7, s);
      g.lineTo(0, s * 0.5);
      g.lineTo(-s * 0.7, s);
      g.closePath();
      g.fill();
      g.stroke();
      g.restore();
    }
    // scale bar and north
    const metres = niceStep((w * 0.3) / scale);
    const px = metres * scale;
    g.fillStyle = "rgba(4, 19, 33, 0.75)";
    g.fillRect(6, h - 24, px + 54, 18);
    g.fillStyle = "#fff";
    g.fillRect(10, h - 12, px, 3);
    g.fillText(metres >= 1000 ? `${metres / 1000} km` : `${metres} m`, px + 14, h - 10);
    g.fillText("N \u2191", w - 26, 14);
    canvas.dataset.scaleMetres = String(metres);
  }

  if (window.ResizeObserver) new ResizeObserver(request).observe(canvas);
  return { setWorld, telemetry, reset, stats: () => ({ ...stat, hasWorld: !!bounds, vehicle }) };
}
