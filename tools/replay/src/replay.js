// The interactive 3-D replay of an auvplan run (RUN_DIR/replay.html).
//
// tools/make_replay.py writes the run's data as JSON into <script id="auvplan-run"> and
// inlines this file, bundled with three.js and OrbitControls (tools/CMakeLists.txt), after
// it: the page loads nothing from the network.
//
// Frame: the run is in NED (x north, y east, z down = depth). three.js is y-up, so a point
// (x, y, z) is drawn at (y, -z, -x): east to the right, depth downward, north away from the
// default camera; a rotation, not a mirror image.
//
// Time: the slider, the play button, the URL fragment (#t=12.5, #t=end, #t=3&play) and
// window.auvplanReplay.setTime(t) all set the replayed time. <pre id="replay-status"> says
// what the scene holds (counts of vehicles, obstacles, points of interest, ...), for people
// and for tests that read the page's DOM.
//
// The water current (world.current, when the scenario has one) is a grid of arrows in the
// water at a few depths, each as long as the current there is fast (the profile), their
// length following the tide over time; the random Gauss-Markov variation is not drawn (the
// mean current is), and the legend says so.
//
// Net-inspection coverage (coverage.csv, when the run has one): every net patch is a point just
// inside the undeformed wall (one THREE.Points), grey until the time it was first seen and
// green from then on; #replay-status says how much of the net is covered at the time shown.
// When the run covered the net's bottom too (coverage_bottom.csv), its patches are a second
// THREE.Points just above the undeformed bottom, and the coverage line counts wall and bottom
// together (coverage_bottom: the bottom alone).
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const COLOURS = {
  background: 0xeef3f7,
  bounds: 0x9aa5b1,
  water: 0x4a90c2,
  static: 0x8d8d8d,
  moving: 0x8e44ad,
  net: 0x1f77b4,
  start: 0x2ca02c,
  goal: 0x111111,
  poiSeen: 0xffbf00,
  poiUnseen: 0xffffff,
  current: 0x0f8b8d,
  patchUnseen: 0xb0b0b0,
  patchSeen: 0x1faa3c,
};

/** The camera's vertical field of view (deg). */
const FIELD_OF_VIEW = 40;

const data = JSON.parse(document.getElementById('auvplan-run').textContent);
const statusElement = document.getElementById('replay-status');

/** NED point -> three.js scene vector. */
function toScene(p) {
  return new THREE.Vector3(p[1], -p[2], -p[0]);
}

/** Flat [x0, y0, z0, x1, ...] NED -> Float32Array of scene positions. */
function flatToScene(flat) {
  const out = new Float32Array(flat.length);
  for (let i = 0; i + 2 < flat.length; i += 3) {
    out[i] = flat[i + 1];
    out[i + 1] = -flat[i + 2];
    out[i + 2] = -flat[i];
  }
  return out;
}

/** Position of a moving obstacle at time t: the scenario's motion models (environment/MotionModel.cpp). */
function motionPosition(motion, t) {
  if (motion.constant_velocity) {
    const m = motion.constant_velocity;
    return [0, 1, 2].map((k) => m.start[k] + m.velocity[k] * t);
  }
  if (motion.sinusoid) {
    const m = motion.sinusoid;
    const s = Math.sin(m.omega * t + (m.phase || 0));
    return [0, 1, 2].map((k) => m.center[k] + m.amplitude[k] * s);
  }
  const rows = motion.waypoints; // [t, x, y, z], piecewise linear, held at the ends
  if (t <= rows[0][0]) return rows[0].slice(1);
  const last = rows[rows.length - 1];
  if (t >= last[0]) return last.slice(1);
  let i = 0;
  while (i + 1 < rows.length && rows[i + 1][0] <= t) i += 1;
  const a = rows[i];
  const b = rows[i + 1];
  const s = (t - a[0]) / (b[0] - a[0]);
  return [1, 2, 3].map((k) => a[k] + s * (b[k] - a[k]));
}

/** The current's profile factor at a depth: linear between the [depth, factor] rows, held beyond. */
function currentFactor(current, depth) {
  const rows = current.profile;
  if (rows.length === 0) return 1;
  if (depth <= rows[0][0]) return rows[0][1];
  const last = rows[rows.length - 1];
  if (depth >= last[0]) return last[1];
  let i = 0;
  while (i + 1 < rows.length && rows[i + 1][0] <= depth) i += 1;
  const s = (depth - rows[i][0]) / (rows[i + 1][0] - rows[i][0]);
  return rows[i][1] + s * (rows[i + 1][1] - rows[i][1]);
}

/** The mean current at a depth and time t (NED, m/s): f(z) (v0 + d s_tide(t)), as environment/Current.cpp
 *  without its random variation. */
function currentAt(current, depth, t) {
  const v = current.velocity;
  const speed = Math.hypot(v[0], v[1], v[2]);
  let along = speed;
  if (current.tidal) {
    const tide = current.tidal;
    along += tide.amplitude * Math.sin((2 * Math.PI * t) / tide.period_s + tide.phase);
  }
  const f = currentFactor(current, depth);
  return speed > 0 ? v.map((c) => (f * c * along) / speed) : [0, 0, 0];
}

/** How many of the ascending times are <= t. */
function countAtOrBefore(times, t) {
  let lo = 0;
  let hi = times.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (times[mid] <= t + 1e-9) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

/** Largest index i with times[i] <= t (0 when t is before the first). */
function indexAtOrBefore(times, t) {
  let lo = 0;
  let hi = times.length - 1;
  if (hi < 0 || t < times[0]) return 0;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (times[mid] <= t + 1e-9) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

function lineFromFlat(flat, material) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(flatToScene(flat), 3));
  const line = new THREE.Line(geometry, material);
  if (material.isLineDashedMaterial) line.computeLineDistances();
  return line;
}

function translucent(colour, opacity) {
  return new THREE.MeshLambertMaterial({ color: colour, transparent: opacity < 1, opacity, depthWrite: opacity >= 1 });
}

// --- the scene -------------------------------------------------------------------------------

const container = document.getElementById('replay-view');
let renderer;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
} catch (error) {
  statusElement.textContent = `webgl: unavailable (${error.message})`;
  document.getElementById('replay-error').textContent =
    'This browser cannot draw WebGL, which the replay needs.';
  throw error;
}
renderer.setPixelRatio(window.devicePixelRatio || 1);
container.appendChild(renderer.domElement);

const scene = new THREE.Scene();
scene.background = new THREE.Color(COLOURS.background);
scene.add(new THREE.HemisphereLight(0xffffff, 0x556677, 2.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.6);
sun.position.set(-1, 3, 2);
scene.add(sun);

const bmin = data.bounds.min;
const bmax = data.bounds.max;
const lo = bmin.slice();
const hi = bmax.slice();
if (data.cage) {
  const c = data.cage.center;
  const r = data.cage.radius;
  lo[0] = Math.min(lo[0], c[0] - r);
  lo[1] = Math.min(lo[1], c[1] - r);
  hi[0] = Math.max(hi[0], c[0] + r);
  hi[1] = Math.max(hi[1], c[1] + r);
  lo[2] = Math.min(lo[2], 0);
  hi[2] = Math.max(hi[2], data.cage.depth);
}
const span = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1);
const markerSize = Math.max(0.2, 0.012 * span);
const counts = { vehicles: 0, static_obstacles: 0, spheres: 0, boxes: 0, moving_obstacles: 0,
  points_of_interest: 0, net: 0, global_paths: 0, current_arrows: 0, coverage_patches: 0 };

// Bounds (dotted box) and the water surface (depth 0).
{
  const size = [bmax[1] - bmin[1], bmax[2] - bmin[2], bmax[0] - bmin[0]];
  const box = new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.BoxGeometry(...size)),
    new THREE.LineDashedMaterial({ color: COLOURS.bounds, dashSize: markerSize, gapSize: markerSize }));
  box.position.copy(toScene([(bmin[0] + bmax[0]) / 2, (bmin[1] + bmax[1]) / 2, (bmin[2] + bmax[2]) / 2]));
  box.computeLineDistances();
  scene.add(box);
  const water = new THREE.Mesh(new THREE.PlaneGeometry(hi[1] - lo[1], hi[0] - lo[0]),
    new THREE.MeshBasicMaterial({ color: COLOURS.water, transparent: true, opacity: 0.08, side: THREE.DoubleSide,
      depthWrite: false }));
  water.rotation.x = -Math.PI / 2;
  water.position.copy(toScene([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, 0]));
  scene.add(water);
}

// Static obstacles.
const staticGroup = new THREE.Group();
scene.add(staticGroup);
for (const s of data.spheres) {
  const mesh = new THREE.Mesh(new THREE.SphereGeometry(s.radius, 32, 16), translucent(COLOURS.static, 0.6));
  mesh.position.copy(toScene(s.center));
  staticGroup.add(mesh);
  counts.spheres += 1;
}
for (const b of data.boxes) {
  const size = [b.max[1] - b.min[1], b.max[2] - b.min[2], b.max[0] - b.min[0]];
  const geometry = new THREE.BoxGeometry(...size);
  const mesh = new THREE.Mesh(geometry, translucent(COLOURS.static, 0.4));
  mesh.position.copy(toScene([0, 1, 2].map((k) => (b.min[k] + b.max[k]) / 2)));
  mesh.add(new THREE.LineSegments(new THREE.EdgesGeometry(geometry), new THREE.LineBasicMaterial({ color: 0x555555 })));
  staticGroup.add(mesh);
  counts.boxes += 1;
}
counts.static_obstacles = counts.spheres + counts.boxes;

// A net that deforms (net.csv): the true shapes as a wireframe whose points follow the time.
const netShapes = { lines: null, pairs: [], shown: -1 };
if (data.cage && data.net_shapes) {
  const ns = data.net_shapes;
  const starts = [];
  let total = 0;
  for (const length of ns.strip_lengths) {
    starts.push(total);
    total += length;
  }
  const strips = ns.strip_lengths.length;
  for (let s = 0; s < strips; s += 1) {
    for (let k = 0; k + 1 < ns.strip_lengths[s]; k += 1) netShapes.pairs.push(starts[s] + k, starts[s] + k + 1);
    const next = (s + 1) % strips;
    const rows = Math.min(ns.wall_points[s], ns.wall_points[next]);
    for (let k = 0; k < rows; k += 1) netShapes.pairs.push(starts[s] + k, starts[next] + k);
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(new Float32Array(netShapes.pairs.length * 3), 3));
  netShapes.lines = new THREE.LineSegments(geometry,
    new THREE.LineBasicMaterial({ color: COLOURS.net, transparent: true, opacity: 0.45 }));
  netShapes.lines.name = 'net';
  scene.add(netShapes.lines);
  counts.net = 1;
  updateNet(0);
}

/** The true net shape of time t (the last one written at or before it). */
function updateNet(t) {
  if (!netShapes.lines) return;
  const ns = data.net_shapes;
  let index = 0;
  while (index + 1 < ns.t.length && ns.t[index + 1] <= t + 1e-9) index += 1;
  if (index === netShapes.shown) return;
  netShapes.shown = index;
  const points = ns.points[index];
  const array = netShapes.lines.geometry.attributes.position.array;
  netShapes.pairs.forEach((p, i) => {
    const v = toScene([points[3 * p], points[3 * p + 1], points[3 * p + 2]]);
    array[3 * i] = v.x;
    array[3 * i + 1] = v.y;
    array[3 * i + 2] = v.z;
  });
  netShapes.lines.geometry.attributes.position.needsUpdate = true;
  netShapes.lines.geometry.computeBoundingSphere();
}

// The net: a wireframe cylinder (rings at several depths, vertical lines, the bottom).
if (data.cage && !data.net_shapes) {
  const { center, radius, depth } = data.cage;
  const vertices = [];
  const ringSegments = 72;
  for (let ring = 0; ring <= 5; ring += 1) {
    const z = (depth * ring) / 5;
    for (let k = 0; k < ringSegments; k += 1) {
      for (const a of [k, k + 1].map((j) => (2 * Math.PI * j) / ringSegments)) {
        vertices.push(...toScene([center[0] + radius * Math.cos(a), center[1] + radius * Math.sin(a), z]).toArray());
      }
    }
  }
  for (let k = 0; k < 24; k += 1) {
    const a = (2 * Math.PI * k) / 24;
    const x = center[0] + radius * Math.cos(a);
    const y = center[1] + radius * Math.sin(a);
    vertices.push(...toScene([x, y, 0]).toArray(), ...toScene([x, y, depth]).toArray());
    if (k < 12) {
      const b = a + Math.PI;
      vertices.push(...toScene([x, y, depth]).toArray(),
        ...toScene([center[0] + radius * Math.cos(b), center[1] + radius * Math.sin(b), depth]).toArray());
    }
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(vertices, 3));
  const net = new THREE.LineSegments(geometry,
    new THREE.LineBasicMaterial({ color: COLOURS.net, transparent: true, opacity: 0.45 }));
  net.name = 'net';
  scene.add(net);
  counts.net = 1;
}

// Net-inspection coverage: each patch of coverage.csv a point at its centre on the undeformed
// wall, inset_m inside it (off the net's wireframe), coloured by whether it has been seen
// by the time shown; with the net's bottom (coverage_bottom.csv: data.coverage.bottom) each
// bottom patch a point of a second THREE.Points on the undeformed bottom disk, inset_m above
// the cage depth. The patches first seen are kept in the order of that time, so that moving
// the time recolours only those that changed.

/** One set of patches as a THREE.Points: positions (scene, Float32Array of 3 n), when each was
 *  first seen (s, null never) and the size of a point (three.js units). */
function patchPoints(positions, firstSeen, size, name) {
  const n = firstSeen.length;
  const colours = new Float32Array(3 * n);
  const unseen = new THREE.Color(COLOURS.patchUnseen);
  for (let i = 0; i < n; i += 1) unseen.toArray(colours, 3 * i);
  const order = [];
  for (let i = 0; i < n; i += 1) if (firstSeen[i] !== null) order.push(i);
  order.sort((i, j) => firstSeen[i] - firstSeen[j]);
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  geometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
  const points = new THREE.Points(geometry, new THREE.PointsMaterial({ size, vertexColors: true,
    sizeAttenuation: true }));
  points.name = name;
  scene.add(points);
  return { points, order, times: order.map((i) => firstSeen[i]), shown: 0, total: n };
}

// three.js draws a point of size s at distance d s h / (2 d) pixels wide (h the canvas height),
// as wide as an object of s tan(fov / 2): each patch's square is 0.7 of the patch's size.
const pointSize = (patch) => (0.7 * patch) / Math.tan(THREE.MathUtils.degToRad(FIELD_OF_VIEW / 2));

const coverage = { points: null, sets: [], wall: null, bottom: null };
if (data.cage && data.coverage) {
  const cov = data.coverage;
  const { center, radius, depth } = data.cage;
  const r = radius - cov.inset_m;
  const n = cov.azimuth_deg.length;
  const positions = new Float32Array(3 * n);
  for (let i = 0; i < n; i += 1) {
    const a = THREE.MathUtils.degToRad(cov.azimuth_deg[i]);
    toScene([center[0] + r * Math.cos(a), center[1] + r * Math.sin(a), cov.depth[i]]).toArray(positions, 3 * i);
  }
  const patch = Math.min(r * THREE.MathUtils.degToRad(cov.width_deg), cov.height_m);
  coverage.wall = patchPoints(positions, cov.first_seen_t, pointSize(patch), 'coverage');
  coverage.points = coverage.wall.points;
  coverage.sets.push(coverage.wall);
  counts.coverage_patches = n;
  if (cov.bottom) {
    const b = cov.bottom;
    const m = b.azimuth_deg.length;
    const bottomPositions = new Float32Array(3 * m);
    for (let i = 0; i < m; i += 1) {
      const a = THREE.MathUtils.degToRad(b.azimuth_deg[i]);
      toScene([center[0] + b.radius_m[i] * Math.cos(a), center[1] + b.radius_m[i] * Math.sin(a),
        depth - b.inset_m]).toArray(bottomPositions, 3 * i);
    }
    coverage.bottom = patchPoints(bottomPositions, b.first_seen_t, pointSize(Math.min(b.ring_m, b.width_m)),
      'coverage-bottom');
    coverage.sets.push(coverage.bottom);
    counts.coverage_patches += m;
    counts.coverage_bottom_patches = m;
  }
}

/** The patches of one set seen by time t green, the others grey. */
function updatePatches(set, t) {
  const seen = countAtOrBefore(set.times, t);
  if (seen !== set.shown) {
    const attribute = set.points.geometry.attributes.color;
    const colour = new THREE.Color();
    for (let k = Math.min(seen, set.shown); k < Math.max(seen, set.shown); k += 1) {
      colour.set(k < seen ? COLOURS.patchSeen : COLOURS.patchUnseen).toArray(attribute.array, 3 * set.order[k]);
    }
    attribute.needsUpdate = true;
    set.shown = seen;
  }
  return seen;
}

/** Every patch (the wall's and the bottom's) seen by time t green, the others grey; returns how many are seen. */
function updateCoverage(t) {
  return coverage.sets.reduce((seen, set) => seen + updatePatches(set, t), 0);
}

/** A covered part for #replay-status: "X % (k of n patches)". */
function patchesText(seen, total) {
  return `${(total ? (100 * seen) / total : 0).toFixed(1)} % (${seen} of ${total} patches)`;
}

/** The covered part of the net (wall and bottom together) at the time shown, for #replay-status. */
function coverageStatus() {
  return patchesText(coverage.sets.reduce((seen, set) => seen + set.shown, 0), counts.coverage_patches);
}

// Moving obstacles: a sphere at the current time and the path it sweeps over the run.
const movingGroup = new THREE.Group();
scene.add(movingGroup);
const moving = data.moving.map((m) => {
  const mesh = new THREE.Mesh(new THREE.SphereGeometry(m.radius, 32, 16), translucent(COLOURS.moving, 0.7));
  movingGroup.add(mesh);
  const samples = [];
  for (let k = 0; k <= 400; k += 1) samples.push(...motionPosition(m.motion, (data.t_end * k) / 400));
  scene.add(lineFromFlat(samples, new THREE.LineBasicMaterial({ color: COLOURS.moving, transparent: true,
    opacity: 0.3 })));
  counts.moving_obstacles += 1;
  return { mesh, motion: m.motion };
});

// The current: arrows on a grid of the world at depths from the top of the water to the bottom,
// centred on their grid point; the fastest the current gets (profile, tide) is 0.8 of a spacing.
const current = { arrows: [], depths: [] };
if (data.current && data.current.max_speed > 0) {
  const across = 4;
  const spacing = Math.max(hi[0] - lo[0], hi[1] - lo[1]) / across;
  current.scale = (0.8 * spacing) / data.current.max_speed; // m per m/s
  const top = Math.max(lo[2], 0);
  current.depths = hi[2] > top ? [top, (top + hi[2]) / 2, hi[2]] : [top];
  const centres = (a, b) => {
    const n = Math.max(1, Math.round((b - a) / spacing));
    return Array.from({ length: n }, (_, k) => a + ((k + 0.5) * (b - a)) / n);
  };
  const group = new THREE.Group();
  group.name = 'current';
  scene.add(group);
  for (const depth of current.depths) {
    for (const x of centres(lo[0], hi[0])) {
      for (const y of centres(lo[1], hi[1])) {
        const arrow = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 1, COLOURS.current);
        group.add(arrow);
        current.arrows.push({ arrow, depth, centre: toScene([x, y, depth]) });
      }
    }
  }
  current.headLength = 0.25 * 0.8 * spacing;
  counts.current_arrows = current.arrows.length;
}

/** The current's arrows at time t; returns [depth, speed (m/s)] of each row of arrows, top first. */
function updateCurrent(t) {
  for (const a of current.arrows) {
    const v = currentAt(data.current, a.depth, t);
    const speed = Math.hypot(v[0], v[1], v[2]);
    a.arrow.visible = speed > 1e-9;
    if (!a.arrow.visible) continue;
    const direction = toScene(v).normalize();
    const length = speed * current.scale;
    const head = Math.min(0.4 * length, current.headLength);
    a.arrow.setDirection(direction);
    a.arrow.setLength(length, head, 0.45 * head);
    a.arrow.position.copy(a.centre).addScaledVector(direction, -length / 2);
  }
  const speedAt = (depth) => Math.hypot(...currentAt(data.current, depth, t));
  return current.depths.map((depth) => [depth, speedAt(depth)]);
}

// Points of interest: gold once observed, red before.
const poiGroup = new THREE.Group();
scene.add(poiGroup);
const poiMaterials = { seen: new THREE.MeshLambertMaterial({ color: COLOURS.poiSeen }),
  unseen: new THREE.MeshLambertMaterial({ color: COLOURS.poiUnseen }) };
const poiGeometry = new THREE.OctahedronGeometry(1.6 * markerSize);
const poiEdges = new THREE.EdgesGeometry(poiGeometry);
const pois = data.pois.map((p, k) => {
  const mesh = new THREE.Mesh(poiGeometry, poiMaterials.unseen);
  mesh.add(new THREE.LineSegments(poiEdges, new THREE.LineBasicMaterial({ color: 0x222222 })));
  mesh.position.copy(toScene(p));
  poiGroup.add(mesh);
  const ring = new THREE.Mesh(new THREE.RingGeometry(data.observation_distance * 0.97, data.observation_distance, 48),
    new THREE.MeshBasicMaterial({ color: 0x666666, transparent: true, opacity: 0.35, side: THREE.DoubleSide }));
  ring.rotation.x = -Math.PI / 2;
  mesh.add(ring);
  counts.points_of_interest += 1;
  const when = data.poi_observed_time[String(k)];
  const observedAt = when !== undefined ? when : (data.pois_observed.includes(k) ? data.t_end : Infinity);
  return { mesh, observedAt };
});

// Vehicles: sphere at their radius, executed trail, the plan of the current cycle, global path.
const vehicles = data.vehicles.map((v) => {
  const colour = new THREE.Color(v.colour);
  const group = new THREE.Group();
  scene.add(group);
  const body = new THREE.Mesh(new THREE.SphereGeometry(v.radius, 32, 16), new THREE.MeshLambertMaterial({ color: colour }));
  group.add(body);
  const ghost = lineFromFlat(v.path, new THREE.LineBasicMaterial({ color: colour, transparent: true, opacity: 0.18 }));
  group.add(ghost);
  const trail = lineFromFlat(v.path, new THREE.LineBasicMaterial({ color: colour }));
  group.add(trail);
  for (const leg of v.global_legs) {
    group.add(lineFromFlat(leg, new THREE.LineDashedMaterial({ color: colour, dashSize: 2 * markerSize,
      gapSize: 1.5 * markerSize, transparent: true, opacity: 0.8 })));
    counts.global_paths += 1;
  }
  const replans = v.replans.map((r) => {
    const line = lineFromFlat(r.path, new THREE.LineDashedMaterial({ color: colour, dashSize: markerSize,
      gapSize: markerSize }));
    group.add(line);
    return { line, t: r.t };
  });
  let longest = 2;
  for (let k = 0; k + 1 < v.plan_offsets.length; k += 1) {
    longest = Math.max(longest, v.plan_offsets[k + 1] - v.plan_offsets[k]);
  }
  const planGeometry = new THREE.BufferGeometry();
  planGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * longest), 3));
  const planColour = colour.clone().lerp(new THREE.Color(0x000000), 0.35);
  const planLine = new THREE.Line(planGeometry, new THREE.LineBasicMaterial({ color: planColour }));
  const planPoints = new THREE.Points(planGeometry, new THREE.PointsMaterial({ color: planColour,
    size: 1.3 * markerSize, sizeAttenuation: true }));
  planLine.frustumCulled = false;
  planPoints.frustumCulled = false;
  group.add(planLine, planPoints);
  const markers = [];
  if (v.start) {
    const start = new THREE.Mesh(new THREE.SphereGeometry(markerSize, 16, 8),
      new THREE.MeshLambertMaterial({ color: COLOURS.start }));
    start.position.copy(toScene(v.start));
    markers.push(start);
  }
  for (const g of v.goals) {
    const goal = new THREE.Mesh(new THREE.BoxGeometry(1.6 * markerSize, 1.6 * markerSize, 1.6 * markerSize),
      new THREE.MeshLambertMaterial({ color: COLOURS.goal }));
    goal.position.copy(toScene(g));
    markers.push(goal);
  }
  group.add(...markers);
  counts.vehicles += 1;
  return { data: v, body, trail, replans, planGeometry, planLine, planPoints, cycle: -1 };
});

// --- camera and controls ---------------------------------------------------------------------

const centre = toScene([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2]);
const worldRadius = 0.5 * Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
const camera = new THREE.PerspectiveCamera(FIELD_OF_VIEW, 1, 0.01 * span, 50 * span);
const controls = new OrbitControls(camera, renderer.domElement);
controls.target.copy(centre);
let cameraMoved = false;
controls.addEventListener('start', () => { cameraMoved = true; });

/** The whole world in view, from above the south-west corner (until the user moves the camera). */
function fitCamera() {
  const halfFov = THREE.MathUtils.degToRad(camera.fov / 2);
  const distance = (1.02 * worldRadius) / Math.sin(halfFov) / Math.min(1, camera.aspect);
  camera.position.copy(centre).add(new THREE.Vector3(-0.5, 0.75, 0.9).normalize().multiplyScalar(distance));
  controls.update();
}

// --- time ------------------------------------------------------------------------------------

const slider = document.getElementById('replay-time');
const timeLabel = document.getElementById('replay-time-label');
const playButton = document.getElementById('replay-play');
const speedSelect = document.getElementById('replay-speed');
slider.max = String(data.t_end);
let currentTime = 0;
let playing = false;
let frames = 0;

function updateVehicle(v, t) {
  const d = v.data;
  const n = d.t.length;
  if (n > 0) {
    const i = indexAtOrBefore(d.t, t);
    const j = Math.min(i + 1, n - 1);
    const s = j > i && d.t[j] > d.t[i] ? Math.min(Math.max((t - d.t[i]) / (d.t[j] - d.t[i]), 0), 1) : 0;
    const p = [0, 1, 2].map((k) => d.path[3 * i + k] + s * (d.path[3 * j + k] - d.path[3 * i + k]));
    v.body.position.copy(toScene(p));
    v.trail.geometry.setDrawRange(0, i + 1);
  }
  for (const r of v.replans) r.line.visible = t >= r.t;
  const cycles = d.plan_t.length;
  if (cycles === 0) {
    v.planLine.visible = false;
    v.planPoints.visible = false;
    return;
  }
  const c = indexAtOrBefore(d.plan_t, t);
  if (c !== v.cycle) {
    v.cycle = c;
    const from = d.plan_offsets[c];
    const to = d.plan_offsets[c + 1];
    const positions = v.planGeometry.attributes.position;
    const scenePoints = flatToScene(d.plans.slice(3 * from, 3 * to));
    positions.array.set(scenePoints);
    positions.needsUpdate = true;
    v.planGeometry.setDrawRange(0, to - from);
    v.planGeometry.computeBoundingSphere();
  }
  v.planLine.visible = true;
  v.planPoints.visible = true;
}

/** A depth for people: at most two decimals. */
function metres(depth) {
  return String(Number(depth.toFixed(2)));
}

/** What the current's arrows show now, for the legend. */
function currentText() {
  const speeds = current.speeds;
  const where = (depth) => (depth === 0 ? 'surface' : `${metres(depth)} m`);
  let text = `${speeds[0][1].toFixed(2)} m/s (${where(speeds[0][0])})`;
  if (data.current.profile.length > 0 && speeds.length > 1) {
    const bottom = speeds[speeds.length - 1];
    text += ` to ${bottom[1].toFixed(2)} m/s (${where(bottom[0])})`;
  }
  const tidal = data.current.tidal;
  const sigma = data.current.gauss_markov ? data.current.gauss_markov.sigma : 0;
  const lines = [`${sigma > 0 ? 'mean current' : 'current'} ${text}${tidal ? ' now' : ''}`];
  if (tidal) lines.push(`tide +-${tidal.amplitude.toFixed(2)} m/s, period ${metres(tidal.period_s)} s`);
  if (sigma > 0) lines.push(`random variation (sigma ${sigma.toFixed(2)} m/s) not drawn`);
  return lines.join('\n');
}

function netStatus() {
  if (!counts.net) return 'no';
  if (!netShapes.lines) return 'yes';
  const shown = Math.max(0, netShapes.shown);
  return `deforming (${data.net_shapes.t.length} shapes, shape ${shown + 1} from t = ${data.net_shapes.t[shown].toFixed(2)} s)`;
}

function writeStatus() {
  const observed = pois.filter((p) => p.observedAt <= currentTime + 1e-9).length;
  const cycles = vehicles.map((v) => `${v.data.name}=${v.cycle}`).join(' ');
  const size = renderer.getSize(new THREE.Vector2());
  statusElement.textContent = [
    `scenario: ${data.scenario}`,
    `vehicles: ${counts.vehicles}`,
    `static_obstacles: ${counts.static_obstacles} (spheres ${counts.spheres}, boxes ${counts.boxes})`,
    `moving_obstacles: ${counts.moving_obstacles}`,
    `points_of_interest: ${counts.points_of_interest} (observed by now ${observed})`,
    `net: ${netStatus()}`,
    ...(coverage.points ? [`coverage: ${coverageStatus()}`] : []),
    ...(coverage.bottom ? [`coverage_bottom: ${patchesText(coverage.bottom.shown, coverage.bottom.total)}`] : []),
    `global_paths: ${counts.global_paths}`,
    `current: ${counts.current_arrows ? `${counts.current_arrows} arrows` : 'none'}`,
    `current_speed: ${counts.current_arrows
      ? current.speeds.map(([depth, speed]) => `${speed.toFixed(3)} m/s at ${metres(depth)} m`).join(', ') : '-'}`,
    `time: ${currentTime.toFixed(2)} / ${data.t_end.toFixed(2)}`,
    `plan_cycle: ${cycles}`,
    `canvas: ${size.x}x${size.y}`,
    `frames: ${frames}`,
    'webgl: ok',
  ].join('\n');
}

function render() {
  renderer.render(scene, camera);
  frames += 1;
}

function setTime(t) {
  currentTime = Math.min(Math.max(Number(t) || 0, 0), data.t_end);
  for (const v of vehicles) updateVehicle(v, currentTime);
  for (const m of moving) m.mesh.position.copy(toScene(motionPosition(m.motion, currentTime)));
  for (const p of pois) p.mesh.material = p.observedAt <= currentTime + 1e-9 ? poiMaterials.seen : poiMaterials.unseen;
  updateNet(currentTime);
  updateCoverage(currentTime);
  if (current.arrows.length) {
    current.speeds = updateCurrent(currentTime);
    if (current.legendText) current.legendText.textContent = currentText();
  }
  slider.value = String(currentTime);
  timeLabel.textContent = `t = ${currentTime.toFixed(2)} s / ${data.t_end.toFixed(2)} s`;
  render();
  writeStatus();
}

function setPlaying(on) {
  playing = on && data.t_end > 0;
  if (playing && currentTime >= data.t_end) setTime(0);
  playButton.textContent = playing ? 'Pause' : 'Play';
}

function resize() {
  const width = container.clientWidth || window.innerWidth;
  const height = container.clientHeight || window.innerHeight;
  renderer.setSize(width, height);
  camera.aspect = width / Math.max(height, 1);
  camera.updateProjectionMatrix();
  if (!cameraMoved) fitCamera();
  render();
  writeStatus();
}

function readFragment() {
  const params = new URLSearchParams(window.location.hash.replace(/^#/, ''));
  if (params.has('t')) setTime(params.get('t') === 'end' ? data.t_end : parseFloat(params.get('t')));
  if (params.has('play')) setPlaying(true);
}

slider.addEventListener('input', () => {
  setPlaying(false);
  setTime(parseFloat(slider.value));
});
playButton.addEventListener('click', () => setPlaying(!playing));
controls.addEventListener('change', render);
window.addEventListener('resize', resize);
window.addEventListener('hashchange', readFragment);

// Default speed: the offered one that plays the run in about 30 s.
{
  const wanted = Math.max(data.t_end / 30, 1);
  const offered = Array.from(speedSelect.options, (o) => Number(o.value));
  const best = offered.reduce((a, b) => (Math.abs(Math.log(b / wanted)) < Math.abs(Math.log(a / wanted)) ? b : a));
  speedSelect.value = String(best);
}

let last = performance.now();
function tick(now) {
  const dt = Math.min((now - last) / 1000, 0.25);
  last = now;
  if (playing) {
    const next = currentTime + dt * Number(speedSelect.value);
    setTime(next);
    if (next >= data.t_end) setPlaying(false);
  }
  requestAnimationFrame(tick);
}

// Legend.
{
  const legend = document.getElementById('replay-legend');
  const hex = (c) => `#${new THREE.Color(c).getHexString()}`;
  const entries = data.vehicles.map((v) => [v.colour, `${v.name} (trail, plan: points, global path: dashed)`]);
  entries.push([hex(COLOURS.start), 'start'], [hex(COLOURS.goal), 'goal']);
  if (counts.static_obstacles) entries.push([hex(COLOURS.static), 'static obstacle']);
  if (counts.moving_obstacles) entries.push([hex(COLOURS.moving), 'moving obstacle (now; line: its path)']);
  if (counts.net) entries.push([hex(COLOURS.net), 'net']);
  if (counts.coverage_patches) {
    const which = coverage.bottom ? 'net patch (wall, bottom)' : 'net patch';
    entries.push([hex(COLOURS.patchSeen), `${which}, seen (coverage)`],
      [hex(COLOURS.patchUnseen), `${which}, not yet seen`]);
  }
  if (counts.points_of_interest) {
    entries.push([hex(COLOURS.poiSeen), 'point of interest, observed'], [hex(COLOURS.poiUnseen), 'not yet observed']);
  }
  if (current.arrows.length) {
    current.speeds = updateCurrent(currentTime);
    entries.push([hex(COLOURS.current), currentText(), 'replay-current']);
  }
  for (const [colour, text, id] of entries) {
    const row = document.createElement('div');
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = colour;
    const node = document.createTextNode(text);
    row.append(swatch, node);
    legend.appendChild(row);
    if (id === 'replay-current') {
      row.id = id;
      row.style.whiteSpace = 'pre-line'; // currentText()'s lines
      current.legendText = node;
    }
  }
}

window.auvplanReplay = { setTime, play: () => setPlaying(true), pause: () => setPlaying(false),
  time: () => currentTime, counts, data, renderer, scene, camera };
resize();
setTime(0);
readFragment();
requestAnimationFrame(tick);
