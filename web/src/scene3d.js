// The 3-D view (#view3d): true seabed, the vehicle's belief map, vehicle, paths, beams, landmarks,
// entry/exit markers and currents.
//
// Frames: the server speaks NED (north, east, down; depth positive down). three.js is y-up and
// right-handed, so a NED point (n, e, d) is drawn at (x, y, z) = (e, -d, -n): east to the right,
// up is up, north into the screen. Seen from above, the map reads like a chart (north up, east
// right). See ned() below; every position goes through it.
//
// Rendering is on demand (after a message changed something, or the operator moved the camera), not
// a continuous loop: the page stays cheap on slow machines and software WebGL.

import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { CSS2DRenderer, CSS2DObject } from "three/examples/jsm/renderers/CSS2DRenderer.js";
import { b64ToBytes, isNum } from "./format.js";

/** NED metres -> three.js world position. */
export function ned(n, e, d) {
  return new THREE.Vector3(e, -d, -n);
}

/** Grid spacing [north, east] in metres from `resolution_m` (one number, or [dn, de]). */
export function spacing(res) {
  if (Array.isArray(res)) return [Number(res[0]), Number(res[1] ?? res[0])];
  return [Number(res), Number(res)];
}

const MAX_ARROWS = 16;

/** A round grid or scale-bar step (1, 2 or 5 x 10^k) not above `x`. */
export function niceStep(x) {
  const k = Math.floor(Math.log10(Math.max(x, 1e-6)));
  for (const m of [5, 2, 1]) if (m * 10 ** k <= x) return m * 10 ** k;
  return 10 ** k;
}

const COLORS = {
  background: 0x061626,
  plan: 0x36e0ff,
  trail: 0xffa94d,
  beam: 0x33ff66,
  beamMiss: 0x1f9e45,
  hit: 0xff4040,
  vehicle: 0xffd43b,
  occupied: 0xff4b3e,
  current: 0x8fd3ff,
  entry: 0x40c057,
  exit: 0xff6b6b,
  bounds: 0x3b6b8f,
};

// Landmark look by kind: shape and colour (sizes follow the bounding radius from the server).
const LANDMARK_STYLE = {
  coral_reef: { color: 0xff8a7a, shape: "mound" },
  shipwreck: { color: 0x8c5a3c, shape: "hull" },
  warship: { color: 0x8a96a3, shape: "capsule" },
  glider: { color: 0xffe066, shape: "capsule" },
  pipeline: { color: 0xb0ae9c, shape: "pipe" },
  rock: { color: 0x7a746c, shape: "sphere" },
};

// Seabed colour ramp, shallow -> deep (t = 0 .. 1).
const RAMP = [
  [0.0, [0.86, 0.8, 0.58]],
  [0.3, [0.45, 0.66, 0.52]],
  [0.65, [0.14, 0.42, 0.6]],
  [1.0, [0.06, 0.13, 0.34]],
];
const LAND = [0.42, 0.5, 0.3];

/** The seabed colour at t (0 shallow .. 1 deep) as [r, g, b] in 0..1 (the 3-D view and the 2-D map). */
export function seabedColour(t) {
  t = Math.min(1, Math.max(0, t));
  for (let s = 1; s < RAMP.length; s++) {
    if (t <= RAMP[s][0] || s === RAMP.length - 1) {
      const [t0, c0] = RAMP[s - 1];
      const [t1, c1] = RAMP[s];
      const u = (t - t0) / (t1 - t0 || 1);
      return c0.map((c, k) => c + (c1[k] - c) * u);
    }
  }
  return RAMP[RAMP.length - 1][1];
}

function ramp(t, out, k) {
  const c = seabedColour(t);
  out[k] = c[0];
  out[k + 1] = c[1];
  out[k + 2] = c[2];
}

/** Why WebGL 2 cannot be used here, or null when it can. */
function webglProblem() {
  try {
    const canvas = document.createElement("canvas");
    if (canvas.getContext("webgl2")) return null;
    return window.WebGLRenderingContext
      ? "this browser or graphics driver does not offer WebGL 2"
      : "this browser has no WebGL";
  } catch (err) {
    return `WebGL failed to start (${err && err.message ? err.message : err})`;
  }
}

/** Free the GPU resources of an object tree. */
function dispose(obj) {
  obj.traverse((o) => {
    if (o.geometry) o.geometry.dispose();
    const mats = Array.isArray(o.material) ? o.material : o.material ? [o.material] : [];
    for (const m of mats) {
      if (m.map) m.map.dispose();
      m.dispose();
    }
  });
}

/** Remove the DOM elements of the CSS2D labels in an object tree. (three.js removes a label's
 * element only when the label itself is removed; a label inside a removed group would stay on the
 * page, which is how a reef's labels once floated over the next canyon.) */
function removeLabels(obj) {
  obj.traverse((o) => {
    if (o.isCSS2DObject && o.element && o.element.parentNode) o.element.parentNode.removeChild(o.element);
  });
}

function clearGroup(group) {
  for (const child of [...group.children]) {
    group.remove(child);
    removeLabels(child);
    dispose(child);
  }
}

function label(text, className, detail) {
  const div = document.createElement("div");
  div.className = "label3d " + (className || "");
  div.textContent = text;
  if (detail && detail !== text) {
    const small = document.createElement("small");
    small.textContent = detail;
    div.appendChild(small);
  }
  return new CSS2DObject(div);
}

/**
 * A line whose vertex buffer grows as points are appended (the flown trail) or is replaced
 * wholesale (the planned path, the beams).
 */
class GrowingLine {
  constructor(kind, material, initial = 1024, withColors = false) {
    this.geometry = new THREE.BufferGeometry();
    this.withColors = withColors;
    this.capacity = 0;
    this.count = 0;
    this._alloc(initial);
    this.geometry.setDrawRange(0, 0); // nothing drawn until points are pushed
    this.object = kind === "segments" ? new THREE.LineSegments(this.geometry, material)
      : kind === "points" ? new THREE.Points(this.geometry, material) : new THREE.Line(this.geometry, material);
    this.object.frustumCulled = false;
  }

  _alloc(capacity) {
    const pos = new Float32Array(capacity * 3);
    const old = this.geometry.getAttribute("position");
    if (old) pos.set(old.array.subarray(0, this.count * 3));
    this.geometry.setAttribute("position", new THREE.BufferAttribute(pos, 3).setUsage(THREE.DynamicDrawUsage));
    if (this.withColors) {
      const col = new Float32Array(capacity * 3);
      const oldc = this.geometry.getAttribute("color");
      if (oldc) col.set(oldc.array.subarray(0, this.count * 3));
      this.geometry.setAttribute("color", new THREE.BufferAttribute(col, 3).setUsage(THREE.DynamicDrawUsage));
    }
    this.capacity = capacity;
  }

  clear() {
    this.count = 0;
    this.geometry.setDrawRange(0, 0);
  }

  push(v, color) {
    if (this.count >= this.capacity) this._alloc(this.capacity * 2);
    this.geometry.getAttribute("position").setXYZ(this.count, v.x, v.y, v.z);
    if (this.withColors && color) this.geometry.getAttribute("color").setXYZ(this.count, color.r, color.g, color.b);
    this.count++;
  }

  commit() {
    this.geometry.setDrawRange(0, this.count);
    this.geometry.getAttribute("position").needsUpdate = true;
    if (this.withColors) this.geometry.getAttribute("color").needsUpdate = true;
    this.geometry.computeBoundingSphere();
  }

  last() {
    if (this.count === 0) return null;
    const p = this.geometry.getAttribute("position");
    return new THREE.Vector3(p.getX(this.count - 1), p.getY(this.count - 1), p.getZ(this.count - 1));
  }
}

/** A stand-in with the same methods when WebGL is missing: the rest of the page keeps working. */
function nullScene(container, reason) {
  container.dataset.webgl = "0";
  const note = document.createElement("div");
  note.id = "view3d-note";
  note.className = "view3d-note";
  note.innerHTML =
    "<strong>The 3-D view is not available.</strong><br>" +
    `Reason: ${reason}.<br>Chat, camera pictures, telemetry and the logs keep working.`;
  container.appendChild(note);
  let view = "true";
  let follow = true;
  const noop = () => {};
  return {
    webgl: false,
    setWorld: noop,
    showWholeMap: noop,
    setBelief: noop,
    telemetry: noop,
    resetMission: noop,
    setView: (v) => (view = v),
    setFollow: (f) => (follow = f),
    stats: () => ({ webgl: false, reason, view, follow }),
  };
}

/** Build the 3-D view inside `container`; returns its interface (see the object at the end). */
export function createScene3d(container) {
  const problem = webglProblem();
  if (problem) return nullScene(container, problem);

  let renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, powerPreference: "high-performance" });
  } catch (err) {
    return nullScene(container, `WebGL failed to start (${err && err.message ? err.message : err})`);
  }
  container.dataset.webgl = "1";
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  renderer.setClearColor(COLORS.background);
  renderer.domElement.className = "view3d-canvas";
  container.appendChild(renderer.domElement);

  const labels = new CSS2DRenderer();
  labels.domElement.className = "view3d-labels";
  container.appendChild(labels.domElement);

  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(55, 1, 0.5, 20000);
  camera.position.set(300, 300, 300);
  const controls = new OrbitControls(camera, renderer.domElement);
  controls.enableDamping = false; // damping needs a continuous loop; we render on demand
  controls.maxPolarAngle = Math.PI * 0.98;
  controls.screenSpacePanning = true;

  scene.add(new THREE.HemisphereLight(0xcfe8ff, 0x10283c, 1.1));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(0.35, 1, 0.25);
  scene.add(sun);

  // Groups: the static world, the belief ("as known"), and the live things.
  const trueGroup = new THREE.Group(); // true bathymetry
  const knownGroup = new THREE.Group(); // belief plane + occupied columns
  const worldGroup = new THREE.Group(); // landmarks, entry/exit, currents, map outline (both views)
  scene.add(trueGroup, knownGroup, worldGroup);

  // Live objects, created once and reused across missions.
  const trail = new GrowingLine("line", new THREE.LineBasicMaterial({ color: COLORS.trail }), 4096);
  const plan = new GrowingLine("line", new THREE.LineBasicMaterial({ color: COLORS.plan, transparent: true, opacity: 0.9 }), 512);
  const beams = new GrowingLine("segments", new THREE.LineBasicMaterial({ vertexColors: true }), 256, true);
  // laser hit dots: a buffer that grows as needed and a draw range (setFromPoints would keep the
  // first buffer's size and drop or keep stale dots: "Buffer size too small for points data")
  const hitDots = new GrowingLine("points", new THREE.PointsMaterial({ color: COLORS.hit, size: 5, sizeAttenuation: false }), 64);
  scene.add(trail.object, plan.object, beams.object, hitDots.object);
  const gridGroup = new THREE.Group(); // the metric grid at the operating depth and the depth scale
  scene.add(gridGroup);

  const vehicle = makeVehicle();
  vehicle.visible = false;
  scene.add(vehicle);

  let world = null; // the last world message
  let view = "true";
  let follow = true;
  let followed = false; // the camera has been brought to the vehicle since follow was switched on
  let lastVehiclePos = null;
  let vehicleDepth = null;
  let occupied = null; // InstancedMesh of occupied columns
  let occupiedCount = 0;
  let belief = null; // {mesh, texture, shape}
  let frames = 0;
  const stat = { terrainVertices: 0, landmarks: 0, currents: 0, pathPoints: 0, beams: 0, hits: 0, beliefShape: null };

  // ------------------------------------------------------------------ rendering on demand
  let raf = 0;
  function requestRender() {
    if (!raf) raf = requestAnimationFrame(frame);
  }
  // the scale bar and north arrow (HTML overlays, see index.html), updated at every frame
  const scaleBar = document.getElementById("view3d-scale");
  const northArrow = document.getElementById("view3d-north");
  const tmpV = new THREE.Vector3();
  function updateOverlays() {
    const h = Math.max(1, container.clientHeight);
    if (scaleBar) {
      const dist = camera.position.distanceTo(controls.target);
      const mpp = (2 * dist * Math.tan((camera.fov * Math.PI) / 360)) / h; // metres per pixel at the target
      const metres = niceStep(mpp * 120);
      const px = metres / mpp;
      scaleBar.querySelector(".bar").style.width = `${Math.round(px)}px`;
      scaleBar.querySelector(".txt").textContent = metres >= 1000 ? `${metres / 1000} km` : `${metres} m`;
      scaleBar.dataset.metres = String(metres);
    }
    if (northArrow) {
      camera.getWorldDirection(tmpV);
      const fwd = new THREE.Vector2(tmpV.x, tmpV.z);
      const right = new THREE.Vector2(-tmpV.z, tmpV.x); // camera right, horizontal
      if (fwd.lengthSq() < 1e-8) { // looking straight down: use the camera's up vector
        const up = new THREE.Vector3(0, 1, 0).applyQuaternion(camera.quaternion);
        fwd.set(up.x, up.z);
        right.set(-up.z, up.x);
      }
      // north is -z in the scene: its angle on screen, clockwise from up
      const deg = (Math.atan2(-right.y, -fwd.y) * 180) / Math.PI;
      northArrow.style.transform = `rotate(${deg.toFixed(1)}deg)`;
      northArrow.dataset.deg = deg.toFixed(1);
    }
  }
  // Labels stay clear of the toolbar and the edges: a label whose anchor is in view but whose box
  // would cross an edge, or sit under the toolbar, is moved just inside (anchors out of view are left
  // to the clipping of the labels layer).
  const TOOLBAR_PX = 44;
  const anchor = new THREE.Vector3();
  function keepLabelsInside() {
    const w = container.clientWidth;
    const h = container.clientHeight;
    scene.traverse((o) => {
      if (!o.isCSS2DObject || !o.element.isConnected || o.element.style.display === "none" || !o.visible) return;
      anchor.setFromMatrixPosition(o.matrixWorld).project(camera);
      if (anchor.z > 1) return;
      const x = (anchor.x * 0.5 + 0.5) * w;
      const y = (-anchor.y * 0.5 + 0.5) * h;
      if (x < 0 || x > w || y < 0 || y > h) return;
      const hw = o.element.offsetWidth / 2;
      const hh = o.element.offsetHeight / 2;
      const cx = Math.min(Math.max(x, hw + 4), w - hw - 4);
      const cy = Math.min(Math.max(y, TOOLBAR_PX + hh), h - hh - 4);
      if (cx !== x || cy !== y) o.element.style.transform = `translate(-50%,-50%) translate(${cx}px,${cy}px)`;
    });
  }
  function frame() {
    raf = 0;
    renderer.render(scene, camera);
    labels.render(scene, camera);
    keepLabelsInside();
    updateOverlays();
    frames++;
  }
  controls.addEventListener("change", requestRender);

  function resize() {
    const w = Math.max(1, container.clientWidth);
    const h = Math.max(1, container.clientHeight);
    renderer.setSize(w, h, false);
    renderer.domElement.style.width = w + "px";
    renderer.domElement.style.height = h + "px";
    labels.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    requestRender();
  }
  if (window.ResizeObserver) new ResizeObserver(resize).observe(container);
  else window.addEventListener("resize", resize);
  resize();

  // ------------------------------------------------------------------ building blocks
  function makeVehicle() {
    // A torpedo pointing along local -z (three.js "forward"); rotation.y = -yaw turns it to the
    // NED heading. Drawn 6 m long (about 4x a real small AUV) so that it can be found on the map.
    const g = new THREE.Group();
    const mat = new THREE.MeshLambertMaterial({ color: COLORS.vehicle, emissive: 0x553300 });
    const body = new THREE.Mesh(new THREE.CylinderGeometry(0.55, 0.55, 4.4, 16).rotateX(-Math.PI / 2), mat);
    const nose = new THREE.Mesh(new THREE.ConeGeometry(0.55, 1.6, 16).rotateX(-Math.PI / 2), mat);
    nose.position.z = -3.0;
    const fin = new THREE.Mesh(new THREE.BoxGeometry(0.08, 1.6, 0.7), mat);
    fin.position.z = 2.0;
    const fin2 = new THREE.Mesh(new THREE.BoxGeometry(1.6, 0.08, 0.7), mat);
    fin2.position.z = 2.0;
    g.add(body, nose, fin, fin2);
    // the heading: a line 25 m ahead of the nose, so the direction reads from far away
    const ahead = new THREE.Line(
      new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(0, 0, -3.8), new THREE.Vector3(0, 0, -28)]),
      new THREE.LineBasicMaterial({ color: COLORS.vehicle }),
    );
    ahead.name = "heading";
    g.add(ahead);
    const tag = label("vehicle", "vehicle");
    tag.position.set(0, 3, 0);
    g.add(tag);
    return g;
  }

  function terrainMesh(w) {
    const [nx, ny] = w.shape;
    const [dn, de] = spacing(w.resolution_m);
    const [n0, e0] = w.origin_ne_m;
    const depth = w.depth_m;
    // Keep the mesh under ~1.2 M vertices on very large maps (decimate by a stride).
    const stride = Math.max(1, Math.ceil(Math.sqrt((nx * ny) / 1.2e6)));
    const mx = Math.floor((nx - 1) / stride) + 1;
    const my = Math.floor((ny - 1) / stride) + 1;
    let dmin = Infinity;
    let dmax = -Infinity;
    for (let k = 0; k < depth.length; k++) {
      const d = depth[k];
      if (d < dmin) dmin = d;
      if (d > dmax) dmax = d;
    }
    const shallow = Math.max(0, dmin);
    const span = Math.max(1e-6, dmax - shallow);
    const pos = new Float32Array(mx * my * 3);
    const col = new Float32Array(mx * my * 3);
    let k = 0;
    for (let a = 0; a < mx; a++) {
      const i = a * stride;
      const n = n0 + i * dn;
      for (let b = 0; b < my; b++) {
        const j = b * stride;
        const d = depth[i * ny + j];
        pos[k] = e0 + j * de;
        pos[k + 1] = -d;
        pos[k + 2] = -n;
        if (d < 0) {
          col[k] = LAND[0];
          col[k + 1] = LAND[1];
          col[k + 2] = LAND[2];
        } else ramp((d - shallow) / span, col, k);
        k += 3;
      }
    }
    const quads = (mx - 1) * (my - 1);
    const index = mx * my > 65535 ? new Uint32Array(quads * 6) : new Uint16Array(quads * 6);
    let q = 0;
    for (let a = 0; a < mx - 1; a++) {
      for (let b = 0; b < my - 1; b++) {
        const sw = a * my + b; // (i, j)
        const se = sw + 1; // (i, j+1): east
        const nw = sw + my; // (i+1, j): north
        const ne = nw + 1;
        // counter-clockwise seen from above, so normals point up
        index[q++] = sw;
        index[q++] = se;
        index[q++] = ne;
        index[q++] = sw;
        index[q++] = ne;
        index[q++] = nw;
      }
    }
    const geom = new THREE.BufferGeometry();
    geom.setAttribute("position", new THREE.BufferAttribute(pos, 3));
    geom.setAttribute("color", new THREE.BufferAttribute(col, 3));
    geom.setIndex(new THREE.BufferAttribute(index, 1));
    geom.computeVertexNormals();
    stat.terrainVertices = mx * my;
    const mesh = new THREE.Mesh(geom, new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide }));
    mesh.name = "true-bathymetry";
    return { mesh, dmin, dmax };
  }

  function landmarkObject(lm) {
    const style = LANDMARK_STYLE[lm.kind] || { color: 0xcccccc, shape: "sphere" };
    const r = Math.max(2, isNum(lm.radius_m) ? lm.radius_m : 5);
    const mat = new THREE.MeshLambertMaterial({ color: style.color });
    let geom;
    switch (style.shape) {
      case "mound":
        geom = new THREE.SphereGeometry(r, 24, 12).scale(1, 0.7, 1);
        break;
      case "hull":
        geom = new THREE.BoxGeometry(r * 0.4, r * 0.32, r * 1.8);
        break;
      case "capsule":
        geom = new THREE.CapsuleGeometry(Math.max(0.8, r * 0.1), r * 1.6, 6, 16).rotateX(Math.PI / 2);
        break;
      case "pipe":
        geom = new THREE.CylinderGeometry(1.0, 1.0, r * 2, 12).rotateZ(Math.PI / 2);
        break;
      default:
        geom = new THREE.SphereGeometry(r, 20, 12);
    }
    const g = new THREE.Group();
    g.add(new THREE.Mesh(geom, mat));
    const p = lm.position_ned_m || [0, 0, 0];
    g.position.copy(ned(p[0], p[1], p[2] ?? 0));
    // the id is the name the chat uses ("reef-east"); the label says what it is ("a patch coral reef")
    const tag = label(lm.id || lm.label || lm.kind, "landmark", lm.label);
    tag.position.set(0, r * 0.6 + 4, 0);
    g.add(tag);
    g.name = `landmark:${lm.id}`;
    return g;
  }

  function gateMarker(ne, depth, color, text) {
    const g = new THREE.Group();
    // a thin translucent post through the operating depth with a ring at it
    const mat = new THREE.MeshBasicMaterial({ color, transparent: true, opacity: 0.25, depthWrite: false });
    const post = new THREE.Mesh(new THREE.CylinderGeometry(0.8, 0.8, 30, 12, 1, true), mat);
    const ring = new THREE.Mesh(
      new THREE.TorusGeometry(6, 0.35, 8, 32).rotateX(Math.PI / 2),
      new THREE.MeshBasicMaterial({ color, transparent: true, opacity: 0.8 }),
    );
    g.add(post, ring);
    g.position.copy(ned(ne[0], ne[1], depth));
    const tag = label(text, "gate");
    tag.position.set(0, 17, 0);
    g.add(tag);
    return g;
  }

  function mapOutline(w, depth) {
    const [nx, ny] = w.shape;
    const [n0, e0] = w.origin_ne_m;
    const [dn, de] = spacing(w.resolution_m);
    const n1 = n0 + (nx - 1) * dn;
    const e1 = e0 + (ny - 1) * de;
    const pts = [ned(n0, e0, depth), ned(n0, e1, depth), ned(n1, e1, depth), ned(n1, e0, depth)];
    const line = new THREE.LineLoop(
      new THREE.BufferGeometry().setFromPoints(pts),
      new THREE.LineBasicMaterial({ color: COLORS.bounds, transparent: true, opacity: 0.7 }),
    );
    line.name = "map-outline";
    return line;
  }

  function opDepth() {
    return world && isNum(world.operating_depth_m) ? world.operating_depth_m : 0;
  }

  function mapExtent(w) {
    const [nx, ny] = w.shape;
    const [dn, de] = spacing(w.resolution_m);
    return Math.max(50, (nx - 1) * dn, (ny - 1) * de);
  }

  /** A metric grid at the operating depth (lines every `step` m) and a depth scale at the map's
   * south-west corner with labels every 10 or 20 m down to the deepest seabed. */
  function buildGrid(w, od, dmax) {
    clearGroup(gridGroup);
    const [nx, ny] = w.shape;
    const [n0, e0] = w.origin_ne_m;
    const [dn, de] = spacing(w.resolution_m);
    const n1 = n0 + (nx - 1) * dn;
    const e1 = e0 + (ny - 1) * de;
    const step = niceStep(mapExtent(w) / 8);
    const pts = [];
    for (let n = Math.ceil(n0 / step) * step; n <= n1; n += step) pts.push(ned(n, e0, od), ned(n, e1, od));
    for (let e = Math.ceil(e0 / step) * step; e <= e1; e += step) pts.push(ned(n0, e, od), ned(n1, e, od));
    const grid = new THREE.LineSegments(
      new THREE.BufferGeometry().setFromPoints(pts),
      new THREE.LineBasicMaterial({ color: COLORS.bounds, transparent: true, opacity: 0.25, depthWrite: false }),
    );
    grid.name = "grid";
    gridGroup.add(grid);
    const gl = label(`grid ${step} m, at ${Math.round(od)} m depth`, "grid");
    gl.position.copy(ned(n0, e1, od));
    gridGroup.add(gl);
    // depth scale: a vertical post with ticks
    const deep = Math.max(10, Math.ceil((isNum(dmax) ? dmax : od + 10) / 10) * 10);
    const tick = deep > 80 ? 20 : 10;
    const post = [ned(n0, e0, 0), ned(n0, e0, deep)];
    for (let d = 0; d <= deep; d += tick) {
      post.push(ned(n0, e0, d), ned(n0, e0 - step * 0.08, d));
      const t = label(`${d} m`, "depth-tick");
      t.position.copy(ned(n0, e0 - step * 0.2, d));
      gridGroup.add(t);
    }
    const scaleLine = new THREE.LineSegments(
      new THREE.BufferGeometry().setFromPoints(post),
      new THREE.LineBasicMaterial({ color: 0xbcd7ea }),
    );
    scaleLine.name = "depth-scale";
    gridGroup.add(scaleLine);
  }

  // ------------------------------------------------------------------ world
  function setWorld(w) {
    clearGroup(trueGroup);
    clearGroup(knownGroup);
    clearGroup(worldGroup);
    occupied = null;
    occupiedCount = 0;
    belief = null;
    stat.beliefShape = null;
    world = w;
    resetMission();
    if (!w || !Array.isArray(w.shape) || !Array.isArray(w.depth_m)) {
      requestRender();
      return;
    }
    if (w.depth_m.length !== w.shape[0] * w.shape[1]) {
      console.warn(`world: ${w.depth_m.length} depths for shape ${w.shape}; the seabed is not drawn`);
      requestRender();
      return;
    }
    const { mesh, dmin, dmax } = terrainMesh(w);
    trueGroup.add(mesh);
    const od = opDepth();
    worldGroup.add(mapOutline(w, od));

    stat.landmarks = 0;
    for (const lm of w.landmarks || []) {
      worldGroup.add(landmarkObject(lm));
      stat.landmarks++;
    }
    if (Array.isArray(w.entry_ne_m)) worldGroup.add(gateMarker(w.entry_ne_m, od, COLORS.entry, "Entry"));
    if (Array.isArray(w.exit_ne_m)) worldGroup.add(gateMarker(w.exit_ne_m, od, COLORS.exit, "Exit"));

    stat.currents = 0;
    const ext = mapExtent(w);
    const cur = (w.currents || []).filter((c) => Array.isArray(c.velocity_ne_m_s) && Math.hypot(...c.velocity_ne_m_s) > 1e-3);
    // a uniform current needs few arrows: at most MAX_ARROWS, every k-th of the server's grid, thin
    const keep = Math.max(1, Math.ceil(cur.length / MAX_ARROWS));
    for (let k = 0; k < cur.length; k += keep) {
      const c = cur[k];
      const [vn, ve] = c.velocity_ne_m_s;
      const speed = Math.hypot(vn, ve);
      const dir = new THREE.Vector3(ve, 0, -vn).normalize();
      const len = ext * (0.02 + 0.06 * Math.min(speed, 1.5));
      const p = c.position_ne_m;
      const head = Math.min(len * 0.25, ext * 0.012);
      const arrow = new THREE.ArrowHelper(dir, ned(p[0], p[1], od - 2), len, COLORS.current, head, head * 0.45);
      arrow.line.material.transparent = true;
      arrow.line.material.opacity = 0.6;
      arrow.name = "current";
      worldGroup.add(arrow);
      stat.currents++;
    }
    buildGrid(w, od, dmax);

    if (Array.isArray(w.start_ned_m)) {
      const s = w.start_ned_m;
      vehicle.position.copy(ned(s[0], s[1], s[2] ?? od));
      vehicle.visible = true;
    }
    frameWorld(w, dmin, dmax);
    applyView();
  }

  let framing = null; // the last world's depth range, for showWholeMap()

  /** Look at the whole map from the south, above (the canyon runs away from the viewer). */
  function frameWorld(w, dmin, dmax) {
    framing = { w, dmin, dmax };
    const [nx, ny] = w.shape;
    const [n0, e0] = w.origin_ne_m;
    const [dn, de] = spacing(w.resolution_m);
    const len = (nx - 1) * dn;
    const wid = (ny - 1) * de;
    const ext = Math.max(len, wid, 50);
    const target = ned(n0 + len / 2, e0 + wid / 2, (dmin + dmax) / 2);
    controls.target.copy(target);
    // from the south (+z), above, a little east: far enough for the whole map to fit
    const fit = ext / (2 * Math.tan((camera.fov * Math.PI) / 360));
    camera.position.copy(target).addScaledVector(new THREE.Vector3(0.15, 0.62, 0.77).normalize(), fit * 1.2);
    camera.near = Math.max(0.3, ext / 20000);
    camera.far = ext * 8;
    camera.updateProjectionMatrix();
    controls.update();
    followed = false;
    lastVehiclePos = null;
  }

  // ------------------------------------------------------------------ belief ("as known")
  function setBelief(m) {
    const shape = m.shape;
    if (!Array.isArray(shape) || typeof m.states_b64 !== "string") return;
    const [nx, ny] = shape;
    const bytes = b64ToBytes(m.states_b64);
    if (bytes.length !== nx * ny) {
      console.warn(`belief: ${bytes.length} cells for shape ${nx}x${ny}; ignored`);
      return;
    }
    // Cell (i, j) covers north [n0 + i*rn, n0 + (i+1)*rn) and east [e0 + j*re, e0 + (j+1)*re):
    // the origin is the corner of cell (0, 0), not its centre.
    const [rn, re] = spacing(m.resolution_m);
    const [n0, e0] = m.origin_ne_m;
    const od = opDepth();
    const key = `${nx}x${ny}@${rn},${re}:${n0},${e0}`;
    if (!belief || belief.key !== key) {
      if (belief) {
        knownGroup.remove(belief.mesh);
        dispose(belief.mesh);
      }
      // DataTexture: width = ny (east, u), height = nx (north, v); row i of the grid = texture row i.
      const data = new Uint8Array(nx * ny * 4);
      const texture = new THREE.DataTexture(data, ny, nx, THREE.RGBAFormat);
      texture.magFilter = THREE.NearestFilter;
      texture.minFilter = THREE.NearestFilter;
      texture.generateMipmaps = false;
      // The plane spans the cells; after rotateX(-90 deg) +u is east and +v is north, matching the
      // texture layout.
      const geom = new THREE.PlaneGeometry(ny * re, nx * rn).rotateX(-Math.PI / 2);
      const mat = new THREE.MeshBasicMaterial({ map: texture, transparent: true, depthWrite: false, side: THREE.DoubleSide });
      const mesh = new THREE.Mesh(geom, mat);
      mesh.name = "belief-plane";
      mesh.position.copy(ned(n0 + (nx * rn) / 2, e0 + (ny * re) / 2, od));
      knownGroup.add(mesh);
      belief = { mesh, texture, data, key };
      if (occupied) {
        // the cell size may have changed: rebuild the columns
        knownGroup.remove(occupied);
        dispose(occupied);
        occupied = null;
      }
      stat.beliefShape = [nx, ny];
    }
    const data = belief.data;
    let occ = 0;
    for (let k = 0; k < bytes.length; k++) {
      const s = (bytes[k] << 24) >> 24; // int8
      const o = k * 4;
      if (s > 0) {
        data[o] = 240; data[o + 1] = 60; data[o + 2] = 50; data[o + 3] = 235; // occupied: red
        occ++;
      } else if (s === 0) {
        data[o] = 60; data[o + 1] = 150; data[o + 2] = 240; data[o + 3] = 110; // free: faint blue
      } else {
        data[o] = 2; data[o + 1] = 6; data[o + 2] = 12; data[o + 3] = 170; // unknown: dark
      }
    }
    belief.texture.needsUpdate = true;
    updateColumns(bytes, nx, ny, rn, re, n0, e0, od, occ);
    requestRender();
  }

  const MAX_COLUMNS = 60000;
  function updateColumns(bytes, nx, ny, rn, re, n0, e0, od, occ) {
    const want = Math.min(occ, MAX_COLUMNS);
    if (!occupied || occupied.userData.capacity < want) {
      if (occupied) {
        knownGroup.remove(occupied);
        dispose(occupied);
      }
      let capacity = 1024;
      while (capacity < want) capacity *= 2;
      capacity = Math.min(capacity, MAX_COLUMNS);
      occupied = new THREE.InstancedMesh(
        new THREE.BoxGeometry(re * 0.9, 6, rn * 0.9),
        new THREE.MeshLambertMaterial({ color: COLORS.occupied }),
        capacity,
      );
      occupied.userData.capacity = capacity;
      occupied.name = "occupied-columns";
      occupied.frustumCulled = false;
      knownGroup.add(occupied);
    }
    const m = new THREE.Matrix4();
    let c = 0;
    for (let k = 0; k < bytes.length && c < want; k++) {
      if (((bytes[k] << 24) >> 24) > 0) {
        const i = Math.floor(k / ny);
        const j = k - i * ny;
        m.makeTranslation(e0 + (j + 0.5) * re, -od, -(n0 + (i + 0.5) * rn));
        occupied.setMatrixAt(c++, m);
      }
    }
    occupied.count = c;
    occupied.instanceMatrix.needsUpdate = true;
    occupiedCount = c;
  }

  // ------------------------------------------------------------------ live telemetry
  const tmpColor = new THREE.Color();
  function telemetry(t) {
    const p = Array.isArray(t.true_position_ned_m) ? t.true_position_ned_m : t.position_ned_m;
    if (Array.isArray(p) && p.length >= 2) {
      const d = isNum(p[2]) ? p[2] : isNum(t.depth_m) ? t.depth_m : opDepth();
      vehicleDepth = d;
      const pos = ned(p[0], p[1], d);
      vehicle.position.copy(pos);
      vehicle.visible = true;
      if (isNum(t.yaw_rad)) vehicle.rotation.set(0, -t.yaw_rad, 0);
      else if (isNum(t.heading_deg)) vehicle.rotation.set(0, (-t.heading_deg * Math.PI) / 180, 0);
      followVehicle(pos);
    }
    const depthNow = vehicleDepth ?? opDepth();

    // flown trail: append, skipping points closer than 0.3 m to the last one
    if (Array.isArray(t.trail_ne_m) && t.trail_ne_m.length) {
      let last = trail.last();
      for (const q of t.trail_ne_m) {
        const v = ned(q[0], q[1], isNum(q[2]) ? q[2] : depthNow);
        if (last && last.distanceToSquared(v) < 0.09) continue;
        trail.push(v);
        last = v;
      }
      trail.commit();
    }

    // planned path: replaced when present (only sent when plan_id changed)
    if (Array.isArray(t.planned_path_ne_m)) {
      plan.clear();
      for (const q of t.planned_path_ne_m) plan.push(ned(q[0], q[1], isNum(q[2]) ? q[2] : opDepth()));
      plan.commit();
      stat.pathPoints = plan.count;
    }

    // laser beams of this telemetry: green lines, red dots where they hit something
    if (Array.isArray(t.beams)) {
      beams.clear();
      const hitPts = [];
      for (const b of t.beams) {
        const hit = b[4] ? 1 : 0;
        tmpColor.set(hit ? COLORS.beam : COLORS.beamMiss);
        const a = ned(b[0], b[1], depthNow);
        const z = ned(b[2], b[3], depthNow);
        beams.push(a, tmpColor);
        beams.push(z, tmpColor);
        if (hit) hitPts.push(z);
      }
      beams.commit();
      hitDots.clear();
      for (const z of hitPts) hitDots.push(z);
      hitDots.commit();
      stat.beams = t.beams.length;
      stat.hits = hitPts.length;
    }
    requestRender();
  }

  function followVehicle(pos) {
    if (!follow) {
      lastVehiclePos = pos.clone();
      return;
    }
    if (!followed || controls.target.distanceTo(pos) > 400) {
      // bring the camera close: behind and above the vehicle
      const fwd = new THREE.Vector3(0, 0, -1).applyEuler(vehicle.rotation);
      controls.target.copy(pos);
      camera.position.copy(pos).addScaledVector(fwd, -70).add(new THREE.Vector3(0, 45, 0));
      followed = true;
    } else if (lastVehiclePos) {
      // keep the operator's viewing angle; move with the vehicle
      const delta = pos.clone().sub(lastVehiclePos);
      controls.target.add(delta);
      camera.position.add(delta);
    }
    controls.update();
    lastVehiclePos = pos.clone();
  }

  /** Clear the live things (a new mission or replay starts). */
  function resetMission() {
    trail.clear();
    plan.clear();
    beams.clear();
    hitDots.clear();
    stat.pathPoints = 0;
    stat.beams = 0;
    stat.hits = 0;
    vehicleDepth = null;
    requestRender();
  }

  function applyView() {
    trueGroup.visible = view === "true";
    knownGroup.visible = view === "known";
    requestRender();
  }

  return {
    webgl: true,
    setWorld,
    setBelief,
    telemetry,
    resetMission,
    setView(v) {
      view = v === "known" ? "known" : "true";
      applyView();
    },
    /** Back to the overview of the whole map (the caller switches following off). */
    showWholeMap() {
      if (framing) frameWorld(framing.w, framing.dmin, framing.dmax);
      requestRender();
    },
    setFollow(f) {
      follow = !!f;
      followed = false;
      if (follow && vehicle.visible) followVehicle(vehicle.position.clone());
      requestRender();
    },
    /** Counts for tests and debugging. */
    stats() {
      return {
        webgl: true,
        view,
        follow,
        frames,
        trailPoints: trail.count,
        occupiedCells: occupiedCount,
        vehicle: vehicle.visible ? { x: vehicle.position.x, y: vehicle.position.y, z: vehicle.position.z, yaw: -vehicle.rotation.y } : null,
        ...stat,
      };
    },
    three: { scene, camera, renderer, controls },
  };
}
