// The 3D view: models (meshes, curves, the scan plan), the master tool and
// the slave probe, each fixture's compliance frames and force, the composed
// master force and the slave's measured force, exploration contacts.
// Everything is placed in metres (the protocol's unit) inside `world`, which
// is scaled by 1000: the camera, the grid and the glyph sizes are in mm.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

export const BACKGROUND = 0x14171c;
const MM = 0.001;  // one millimetre in the world's unit (m)
const MAX_ELEMENTS = 64;
const MAX_CONTACTS = 20000;
const TRAIL = 3000;
const AXIS_COLOURS = [new THREE.Color(0xff5050), new THREE.Color(0x50e070), new THREE.Color(0x5090ff)];
const MESH_COLOURS = [0x9fb4c8, 0xd8a0a0, 0xa0d8a8, 0xd8d0a0];
export const FIXTURE_COLOURS = ['#4fc3f7', '#aed581', '#ffb74d', '#f06292', '#ba68c8', '#4db6ac',
  '#fff176', '#90a4ae'];

// Length of a compliance axis glyph in mm for a stiffness k (N/m): log, so
// 10 N/m and 10 kN/m both stay readable; a zero stiffness is a stub.
export function axisLengthMm(k) {
  return k > 0 ? 3 + 4 * Math.log10(1 + k / 10) : 1.5;
}

function softwareRenderer(gl) {
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  const name = String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
  return /swiftshader|llvmpipe|software/i.test(name);
}

// A canvas keeps the context type and attributes it was first given: a
// new context with other attributes needs a new canvas in its place.
function replaceCanvas(old) {
  const c = document.createElement('canvas');
  c.id = old.id;
  c.className = old.className;
  old.replaceWith(c);
  return c;
}

function rotationMatrix(R) {  // the protocol's row-major R_WC, columns = axes
  const m = new THREE.Matrix4();
  m.set(R[0], R[1], R[2], 0, R[3], R[4], R[5], 0, R[6], R[7], R[8], 0, 0, 0, 0, 1);
  return m;
}

function disposeObject(obj) {
  obj.traverse((o) => {
    if (o.geometry) o.geometry.dispose();
    if (o.material) (Array.isArray(o.material) ? o.material : [o.material]).forEach((m) => m.dispose());
  });
}

// The scan plan: dashed green, drawn over the models (depthTest off): the
// plan is x and y (z = 0 as planned; the force control finds the height),
// so it is drawn at the slave probe's height once there is one (setFrame).
const PLAN_COLOUR = 0x9ccc65;
const PLAN_DONE = 0xe6ff9c;
function planLine(geom) {
  const line = new THREE.Line(geom, new THREE.LineDashedMaterial({ color: PLAN_COLOUR, dashSize: 1.5 * MM, gapSize: 1 * MM,
    depthTest: false, transparent: true, opacity: 0.9 }));
  line.computeLineDistances();
  line.renderOrder = 2;
  return line;
}

export class Scene3D {
  constructor(canvas, tooltip) {
    this.canvas = canvas;
    this.tooltip = tooltip;
    // preserveDrawingBuffer: the browser test reads the canvas' pixels.
    // Multisampling only on a GPU: on a software renderer (SwiftShader,
    // llvmpipe) it makes each drawing some 4x dearer, on the engine's CPU.
    // The renderer's name is known only once a context exists: the first
    // is made without multisampling and remade with it on a GPU (cheap
    // there; a software context costs a second to make).
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
    this.software = softwareRenderer(this.renderer.getContext());
    if (!this.software) {
      this.renderer.dispose();
      this.renderer.forceContextLoss();
      this.canvas = canvas = replaceCanvas(canvas);
      this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    }
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(BACKGROUND, 1);
    this.scene = new THREE.Scene();
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.5, 20000);
    this.camera.up.set(0, 0, 1);  // the world frame is z-up
    this.camera.position.set(120, -160, 140);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = false;
    // Drawn only when something changed (a frame, a message, the camera):
    // without a GPU (SwiftShader) every frame drawn is CPU taken from the
    // engine on the same machine.
    this.dirty = true;
    this.lastRender = -Infinity;
    this.controls.addEventListener('change', () => { this.dirty = true; });

    this.scene.add(new THREE.HemisphereLight(0xddeeff, 0x303030, 1.6));
    const sun = new THREE.DirectionalLight(0xffffff, 1.8);
    sun.position.set(0.3, -0.5, 1);
    this.scene.add(sun);
    this.world = new THREE.Group();
    this.world.scale.setScalar(1000);
    this.scene.add(this.world);
    const grid = new THREE.GridHelper(200, 20, 0x3a414d, 0x262b33);
    grid.rotation.x = Math.PI / 2;  // in the xy plane
    this.scene.add(grid);
    const axes = new THREE.AxesHelper(20);  // the world frame W at its origin, 20 mm
    this.scene.add(axes);

    this.models = new Map();  // id -> {name, kind, generation, obj, ghost, triangles}
    this.scanPlan = null;
    this.plan = null;  // the shown scan plan: points, arc lengths, progress objects
    this.arrowScale = 20 * MM;  // m per N (20 mm/N)
    this.show = { elements: true, fixtureForces: true, contacts: true, ghost: true };
    this.meshesDrawn = 0;

    this.master = this.makeTool(0xff9c2a, 'sphere');
    this.slave = this.makeTool(0xe04fd0, 'cone');
    this.masterArrow = this.makeArrow(0xff9c2a);
    this.slaveArrow = this.makeArrow(0xe04fd0);
    this.fixtureArrows = FIXTURE_COLOURS.map((c) => this.makeArrow(new THREE.Color(c).getHex(), 0.6));

    // One LineSegments for every element's six half axes (k_pos along +axis,
    // k_neg along -axis), and a small sphere at each frame origin for hover.
    const eg = new THREE.BufferGeometry();
    eg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(MAX_ELEMENTS * 12 * 3), 3));
    eg.setAttribute('color', new THREE.BufferAttribute(new Float32Array(MAX_ELEMENTS * 12 * 3), 3));
    eg.setDrawRange(0, 0);
    this.elementLines = new THREE.LineSegments(eg, new THREE.LineBasicMaterial({ vertexColors: true }));
    this.elementLines.frustumCulled = false;
    this.world.add(this.elementLines);
    const dotGeom = new THREE.SphereGeometry(0.9 * MM, 10, 8);
    this.elementDots = [];
    for (let i = 0; i < MAX_ELEMENTS; ++i) {
      const dot = new THREE.Mesh(dotGeom, new THREE.MeshBasicMaterial({ color: 0xffffff }));
      dot.visible = false;
      this.world.add(dot);
      this.elementDots.push(dot);
    }
    this.elementInfo = [];  // per visible dot: {fixture, element, name}

    const trailGeom = new THREE.BufferGeometry();
    trailGeom.setAttribute('position', new THREE.BufferAttribute(new Float32Array(TRAIL * 3), 3));
    trailGeom.setDrawRange(0, 0);
    this.trail = new THREE.Line(trailGeom, new THREE.LineBasicMaterial({ color: 0xff9c2a, transparent: true, opacity: 0.45 }));
    this.trail.frustumCulled = false;
    this.trailCount = 0;
    this.world.add(this.trail);

    const cg = new THREE.BufferGeometry();
    cg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(MAX_CONTACTS * 3), 3));
    cg.setDrawRange(0, 0);
    this.contactPoints = new THREE.Points(cg, new THREE.PointsMaterial({ color: 0xffe066, size: 4, sizeAttenuation: false }));
    this.contactPoints.frustumCulled = false;
    const ng = new THREE.BufferGeometry();
    ng.setAttribute('position', new THREE.BufferAttribute(new Float32Array(MAX_CONTACTS * 6), 3));
    ng.setDrawRange(0, 0);
    this.contactNormals = new THREE.LineSegments(ng, new THREE.LineBasicMaterial({ color: 0xffe066, transparent: true, opacity: 0.6 }));
    this.contactNormals.frustumCulled = false;
    this.contactCount = 0;
    this.world.add(this.contactPoints, this.contactNormals);

    this.raycaster = new THREE.Raycaster();
    this.hoverElement = null;
    this.onHover = null;
    canvas.addEventListener('pointermove', (e) => this.pointerMove(e));
    canvas.addEventListener('pointerleave', () => { this.tooltip.hidden = true; this.setHover(null); });
  }

  makeTool(colour, shape) {
    const g = new THREE.Group();
    const geom = shape === 'cone' ? new THREE.ConeGeometry(1.2 * MM, 4 * MM, 16) : new THREE.SphereGeometry(1.5 * MM, 20, 14);
    const body = new THREE.Mesh(geom, new THREE.MeshLambertMaterial({ color: colour, emissive: colour, emissiveIntensity: 0.35 }));
    if (shape === 'cone') { body.rotation.x = -Math.PI / 2; body.position.z = 2 * MM; }  // tip at the origin, along +z of the tool
    g.add(body);
    const triad = new THREE.AxesHelper(8 * MM);
    g.add(triad);
    g.matrixAutoUpdate = false;
    g.visible = false;
    this.world.add(g);
    return g;
  }

  makeArrow(colour, opacity = 1) {
    const a = new THREE.ArrowHelper(new THREE.Vector3(0, 0, 1), new THREE.Vector3(), 1 * MM, colour, 2 * MM, 1.2 * MM);
    if (opacity < 1) {
      a.line.material.transparent = a.cone.material.transparent = true;
      a.line.material.opacity = a.cone.material.opacity = opacity;
    }
    a.visible = false;
    this.world.add(a);
    return a;
  }

  // True when the canvas was resized (which clears its drawing buffer).
  resize() {
    const w = this.canvas.clientWidth, h = this.canvas.clientHeight;
    if (w === 0 || h === 0) return false;
    if (this.canvas.width !== Math.floor(w * this.renderer.getPixelRatio()) ||
        this.canvas.height !== Math.floor(h * this.renderer.getPixelRatio())) {
      this.renderer.setSize(w, h, false);
      this.camera.aspect = w / h;
      this.camera.updateProjectionMatrix();
      this.dirty = true;
      return true;
    }
    return false;
  }

  render(now = performance.now()) {
    const resized = this.resize();
    if (!this.dirty) return;
    // A software renderer draws on the CPU the engine runs on: at most 10
    // drawings a second there (a GPU takes every change, up to the display's
    // rate). A resize is drawn at once: it cleared the canvas (a replay's
    // timeline appearing shrinks it), which would otherwise show blank.
    if (this.software && !resized && now - this.lastRender < 100) return;
    this.lastRender = now;
    this.dirty = false;
    this.renderer.render(this.scene, this.camera);
  }

  // A new connection: a new run, nothing of the old one stays.
  clear() {
    this.dirty = true;
    for (const m of this.models.values()) {
      if (m.obj) { this.world.remove(m.obj); disposeObject(m.obj); }
      if (m.ghost) { this.world.remove(m.ghost); disposeObject(m.ghost); }
    }
    this.models.clear();
    if (this.scanPlan) { this.world.remove(this.scanPlan); disposeObject(this.scanPlan); this.scanPlan = null; }
    this.plan = null;
    this.master.visible = this.slave.visible = false;
    this.masterArrow.visible = this.slaveArrow.visible = false;
    this.fixtureArrows.forEach((a) => { a.visible = false; });
    this.elementLines.geometry.setDrawRange(0, 0);
    this.elementDots.forEach((d) => { d.visible = false; });
    this.clearTrail();
    this.contactCount = 0;
    this.contactPoints.geometry.setDrawRange(0, 0);
    this.contactNormals.geometry.setDrawRange(0, 0);
    this.fitted = false;
  }

  clearTrail() {
    this.dirty = true;
    this.trailCount = 0;
    this.trail.geometry.setDrawRange(0, 0);
  }

  // The old model of a live update stays as a faint ghost (one per model).
  retire(entry) {
    this.dirty = true;
    if (entry.ghost) { this.world.remove(entry.ghost); disposeObject(entry.ghost); entry.ghost = null; }
    if (!entry.obj) return;
    entry.obj.traverse((o) => {
      if (!o.material) return;
      const old = o.material;
      o.material = new THREE.MeshBasicMaterial({ color: 0x8080ff, transparent: true, opacity: 0.12,
        depthWrite: false, wireframe: entry.kind === 'mesh', side: THREE.DoubleSide });
      old.dispose();
    });
    entry.ghost = entry.obj;
    entry.ghost.visible = this.show.ghost;
    entry.obj = null;
  }

  // The scene message: curves come inline, meshes follow as binary messages.
  setScene(msg) {
    this.dirty = true;
    for (const m of msg.models || []) {
      let entry = this.models.get(m.id);
      if (!entry) { entry = { id: m.id, obj: null, ghost: null }; this.models.set(m.id, entry); }
      entry.name = m.name;
      entry.kind = m.kind;
      entry.triangles = m.triangles;
      entry.displayedTriangles = m.displayed_triangles;
      // Over the server's budget: decimated (method, measured error), or
      // still being decimated (no vertices in this scene: what was drawn
      // stays until they come).
      entry.decimated = m.decimated === true;
      entry.decimation = m.decimation || null;
      entry.pending = m.pending === true;
      entry.refining = m.refining === true;
      if (m.kind === 'curve' && Array.isArray(m.points)) {
        // A new scene generation resends every curve; only a changed one
        // becomes a ghost (a mesh is retired when its new vertices arrive).
        const key = JSON.stringify(m.points);
        if (entry.obj && entry.pointsKey === key) { entry.generation = msg.generation; continue; }
        if (entry.obj) this.retire(entry);
        entry.pointsKey = key;
        const geom = new THREE.BufferGeometry().setFromPoints(m.points.map((p) => new THREE.Vector3(p[0], p[1], p[2])));
        entry.scanPlan = m.scan_plan === true;
        entry.obj = entry.scanPlan ? planLine(geom) : new THREE.Line(geom, new THREE.LineBasicMaterial({ color: 0x4fc3f7 }));
        entry.obj.name = m.name;
        entry.points = m.points.length;
        this.world.add(entry.obj);
      }
      entry.generation = msg.generation;
    }
    if (this.scanPlan) { this.world.remove(this.scanPlan); disposeObject(this.scanPlan); this.scanPlan = null; }
    this.plan = null;
    // The shown scan plan (docs/view.md): its model is drawn dashed above;
    // here the part scanned so far (solid, brighter) and the probe's place
    // on it, from the frames' "scan". Without a model of its own (an older
    // server sent the points alone) the points are drawn dashed here too.
    const sp = Array.isArray(msg.scan_plan) ? { points: msg.scan_plan } : msg.scan_plan;
    if (sp && Array.isArray(sp.points) && sp.points.length > 1) {
      const pts = sp.points.map((p) => new THREE.Vector3(p[0], p[1], p[2]));
      const cum = [0];
      for (let i = 1; i < pts.length; ++i) cum.push(cum[i - 1] + pts[i].distanceTo(pts[i - 1]));
      this.scanPlan = new THREE.Group();
      const own = sp.model !== undefined && this.models.has(sp.model) && this.models.get(sp.model).scanPlan;
      if (!own) this.scanPlan.add(planLine(new THREE.BufferGeometry().setFromPoints(pts)));
      const dg = new THREE.BufferGeometry();
      dg.setAttribute('position', new THREE.BufferAttribute(new Float32Array((pts.length + 1) * 3), 3));
      dg.setDrawRange(0, 0);
      const done = new THREE.Line(dg, new THREE.LineBasicMaterial({ color: PLAN_DONE, depthTest: false, transparent: true }));
      done.renderOrder = 3;
      done.frustumCulled = false;
      const marker = new THREE.Mesh(new THREE.RingGeometry(1.2 * MM, 2 * MM, 24),
        new THREE.MeshBasicMaterial({ color: PLAN_DONE, depthTest: false, transparent: true, side: THREE.DoubleSide }));
      marker.renderOrder = 3;
      marker.visible = false;
      this.scanPlan.add(done, marker);
      this.world.add(this.scanPlan);
      this.plan = { name: sp.name, points: pts, cum, done, marker, progress: null };
    }
    if (!this.fitted) this.fit();
  }

  // A binary mesh message (docs/view.md): "VFXM", u32 id, u32 generation,
  // u32 V, u32 T, V*3 float32 (m), T*3 uint32.
  addMesh(buffer) {
    this.dirty = true;
    const dv = new DataView(buffer);
    if (buffer.byteLength < 20) throw new Error(`mesh message of ${buffer.byteLength} bytes: shorter than its 20-byte header`);
    const magic = String.fromCharCode(dv.getUint8(0), dv.getUint8(1), dv.getUint8(2), dv.getUint8(3));
    if (magic !== 'VFXM') throw new Error(`binary message starts with '${magic}', expected 'VFXM'`);
    const id = dv.getUint32(4, true), generation = dv.getUint32(8, true);
    const V = dv.getUint32(12, true), T = dv.getUint32(16, true);
    const need = 20 + V * 12 + T * 12;
    if (buffer.byteLength !== need) throw new Error(`mesh ${id}: ${buffer.byteLength} bytes, expected ${need} for ${V} vertices and ${T} triangles`);
    const positions = new Float32Array(buffer, 20, V * 3);
    const indices = new Uint32Array(buffer, 20 + V * 12, T * 3);
    for (let i = 0; i < indices.length; ++i) {
      if (indices[i] >= V) throw new Error(`mesh ${id}: triangle ${Math.floor(i / 3)} names vertex ${indices[i]} of ${V}`);
    }
    let entry = this.models.get(id);
    if (!entry) { entry = { id, name: `model ${id}`, kind: 'mesh', obj: null, ghost: null }; this.models.set(id, entry); }
    if (entry.obj && entry.meshGeneration !== undefined && entry.meshGeneration !== generation) this.retire(entry);
    else if (entry.obj) { this.world.remove(entry.obj); disposeObject(entry.obj); entry.obj = null; }
    const geom = new THREE.BufferGeometry();
    geom.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    geom.setIndex(new THREE.BufferAttribute(indices, 1));
    geom.computeVertexNormals();
    geom.computeBoundingBox();
    // The first mesh opaque grey-blue; further ones (the deformed tissue the
    // slave touches, beside the a-priori surface) tinted and see-through, so
    // that both show where they overlap.
    const order = [...this.models.values()].filter((m) => m.kind === 'mesh').indexOf(entry);
    const tint = MESH_COLOURS[Math.max(order, 0) % MESH_COLOURS.length];
    const mesh = new THREE.Mesh(geom, new THREE.MeshLambertMaterial({ color: tint, side: THREE.DoubleSide, transparent: order > 0, opacity: order > 0 ? 0.45 : 1,
      depthWrite: order <= 0 }));
    mesh.renderOrder = order > 0 ? 1 : 0;
    mesh.name = entry.name;
    entry.obj = mesh;
    entry.meshGeneration = generation;
    entry.generation = generation;
    entry.vertices = V;
    entry.drawnTriangles = T;
    this.world.add(mesh);
    this.meshesDrawn += 1;
    if (!this.fitted) this.fit();  // a live update keeps the user's camera
    return entry;
  }

  fit() {
    this.dirty = true;
    const box = new THREE.Box3();
    for (const m of this.models.values()) if (m.obj) box.expandByObject(m.obj);
    if (box.isEmpty()) return;
    // fitted for good once a mesh is in view: curves alone are refitted
    // when the meshes arrive
    this.fitted = [...this.models.values()].some((m) => m.obj && m.kind === 'mesh');
    const c = box.getCenter(new THREE.Vector3());
    const r = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 5);
    const dir = new THREE.Vector3(0.45, -0.75, 0.6).normalize();
    const dist = r / Math.sin((this.camera.fov * Math.PI) / 360) * 1.05;
    this.controls.target.copy(c);
    this.camera.position.copy(c).addScaledVector(dir, dist);
    this.camera.near = Math.max(dist / 100, 0.1);
    this.camera.far = dist * 20;
    this.camera.updateProjectionMatrix();
    this.controls.update();
  }

  placeTool(tool, state) {
    if (!state || !state.p) { tool.visible = false; return; }
    const m = state.R && state.R.length === 9 ? rotationMatrix(state.R) : new THREE.Matrix4();
    m.setPosition(state.p[0], state.p[1], state.p[2]);
    tool.matrix.copy(m);
    tool.matrixWorldNeedsUpdate = true;
    tool.visible = true;
  }

  placeArrow(arrow, origin, f, visible = true) {
    const n = f ? Math.hypot(f[0], f[1], f[2]) : 0;
    if (!visible || !origin || n < 1e-6) { arrow.visible = false; return; }
    arrow.position.set(origin[0], origin[1], origin[2]);
    arrow.setDirection(new THREE.Vector3(f[0] / n, f[1] / n, f[2] / n));
    const len = n * this.arrowScale;
    const head = Math.min(2 * MM, len * 0.5);
    arrow.setLength(len, head, head * 0.6);
    arrow.visible = true;
  }

  setFrame(frame, fixtureNames) {
    this.dirty = true;
    this.placeTool(this.master, frame.master);
    this.placeTool(this.slave, frame.slave);
    this.placeArrow(this.masterArrow, frame.master && frame.master.p, frame.master && frame.master.f);
    this.placeArrow(this.slaveArrow, frame.slave && frame.slave.p, frame.slave && frame.slave.f);
    const fixtures = frame.fixtures || [];
    this.fixtureArrows.forEach((a, i) => {
      const fx = fixtures[i];
      this.placeArrow(a, frame.master && frame.master.p, fx && fx.f, this.show.fixtureForces && fx && fx.active);
    });
    if (frame.master && frame.master.p && frame.tick !== this.trailTick) this.pushTrail(frame.master.p);
    this.trailTick = frame.tick;
    this.setElements(fixtures, fixtureNames, frame.other_elements || []);
    this.setScanProgress(frame.scan);
    // The plan is x and y; its height is the force control's: drawn at the
    // slave probe's, so that the scanned part and the ring lie under its tip.
    if (frame.slave && frame.slave.p) {
      const z = frame.slave.p[2];
      if (this.scanPlan) this.scanPlan.position.z = z;
      for (const m of this.models.values()) if (m.scanPlan && m.obj) m.obj.position.z = z;
    }
  }

  // The frames' "scan" (s along the plan, its segment): the scanned part up
  // to s and a ring there. A frame without it (another mode) keeps the part
  // scanned so far and hides the ring.
  setScanProgress(scan) {
    const plan = this.plan;
    if (!plan) return;
    if (!scan || !Number.isFinite(scan.s)) { plan.marker.visible = false; return; }
    const n = plan.points.length;
    const seg = Math.min(Math.max(scan.segment | 0, 0), n - 2);
    const a = plan.points[seg], b = plan.points[seg + 1];
    const len = plan.cum[seg + 1] - plan.cum[seg];
    const u = len > 0 ? Math.min(Math.max((scan.s - plan.cum[seg]) / len, 0), 1) : 0;
    const at = new THREE.Vector3().lerpVectors(a, b, u);
    const arr = plan.done.geometry.attributes.position.array;
    for (let i = 0; i <= seg; ++i) arr.set([plan.points[i].x, plan.points[i].y, plan.points[i].z], i * 3);
    arr.set([at.x, at.y, at.z], (seg + 1) * 3);
    plan.done.geometry.attributes.position.needsUpdate = true;
    plan.done.geometry.setDrawRange(0, seg + 2);
    plan.marker.position.copy(at);
    plan.marker.visible = true;
    plan.progress = scan.progress;
  }

  pushTrail(p) {
    const arr = this.trail.geometry.attributes.position.array;
    if (this.trailCount === TRAIL) { arr.copyWithin(0, 3); this.trailCount -= 1; }
    arr.set(p, this.trailCount * 3);
    this.trailCount += 1;
    this.trail.geometry.attributes.position.needsUpdate = true;
    this.trail.geometry.setDrawRange(0, this.trailCount);
  }

  // `other` (the frame's other_elements): elements no fixture is known for,
  // a behaviour's; drawn the same way with a grey dot.
  setElements(fixtures, fixtureNames, other = []) {
    const pos = this.elementLines.geometry.attributes.position.array;
    const col = this.elementLines.geometry.attributes.color.array;
    let n = 0;
    this.elementInfo = [];
    if (this.show.elements) {
      const groups = other.length ? [...fixtures, { index: -1, elements: other }] : fixtures;
      for (const fx of groups) {
        for (const [ei, el] of (fx.elements || []).entries()) {
          if (n >= MAX_ELEMENTS) break;
          const R = el.R, p = el.p;
          for (let axis = 0; axis < 3; ++axis) {
            const ax = [R[axis], R[3 + axis], R[6 + axis]];  // column = the axis in W
            for (const [sign, k] of [[1, el.k_pos[axis]], [-1, el.k_neg[axis]]]) {
              const len = axisLengthMm(k) * MM * sign;
              const o = (n * 12 + axis * 4 + (sign > 0 ? 0 : 2)) * 3;
              pos[o] = p[0]; pos[o + 1] = p[1]; pos[o + 2] = p[2];
              pos[o + 3] = p[0] + ax[0] * len; pos[o + 4] = p[1] + ax[1] * len; pos[o + 5] = p[2] + ax[2] * len;
              // brighter for stiffer, grey where the axis is free (k = 0)
              const c = k > 0 ? AXIS_COLOURS[axis] : new THREE.Color(0x555555);
              const s = k > 0 ? 0.55 + 0.45 * Math.min(1, Math.log10(1 + k / 10) / 3) : 1;
              for (const v of [0, 3]) { col[o + v] = c.r * s; col[o + v + 1] = c.g * s; col[o + v + 2] = c.b * s; }
            }
          }
          const dot = this.elementDots[n];
          dot.position.set(p[0], p[1], p[2]);
          dot.material.color.set(fx.index < 0 ? '#9e9e9e' : FIXTURE_COLOURS[fx.index % FIXTURE_COLOURS.length]);
          dot.visible = true;
          const name = fx.index < 0 ? 'not a fixture\'s (a behaviour\'s)' : fixtureNames[fx.index] || `fixture ${fx.index}`;
          this.elementInfo.push({ fixture: fx.index, element: ei, name, el });
          n += 1;
        }
      }
    }
    for (let i = n; i < MAX_ELEMENTS; ++i) this.elementDots[i].visible = false;
    this.elementLines.geometry.attributes.position.needsUpdate = true;
    this.elementLines.geometry.attributes.color.needsUpdate = true;
    this.elementLines.geometry.setDrawRange(0, n * 12);
  }

  addContacts(points) {
    this.dirty = true;
    const pa = this.contactPoints.geometry.attributes.position.array;
    const na = this.contactNormals.geometry.attributes.position.array;
    for (const c of points) {
      if (this.contactCount >= MAX_CONTACTS) break;
      const i = this.contactCount++;
      pa.set(c.p, i * 3);
      const n = c.n || [0, 0, 0];
      na.set(c.p, i * 6);
      na[i * 6 + 3] = c.p[0] + n[0] * 3 * MM; na[i * 6 + 4] = c.p[1] + n[1] * 3 * MM; na[i * 6 + 5] = c.p[2] + n[2] * 3 * MM;
    }
    this.contactPoints.geometry.attributes.position.needsUpdate = true;
    this.contactNormals.geometry.attributes.position.needsUpdate = true;
    this.contactPoints.geometry.setDrawRange(0, this.contactCount);
    this.contactNormals.geometry.setDrawRange(0, this.contactCount * 2);
  }

  setShow(key, on) {
    this.dirty = true;
    this.show[key] = on;
    if (key === 'contacts') this.contactPoints.visible = this.contactNormals.visible = on;
    if (key === 'ghost') for (const m of this.models.values()) if (m.ghost) m.ghost.visible = on;
    if (key === 'elements') { this.elementLines.visible = on; if (!on) this.elementDots.forEach((d) => { d.visible = false; }); }
  }

  setHover(info) {
    const key = info ? `${info.fixture}:${info.element}` : null;
    if (key === this.hoverKey) return;
    this.hoverKey = key;
    if (this.onHover) this.onHover(info);
  }

  pointerMove(e) {
    const rect = this.canvas.getBoundingClientRect();
    const ndc = new THREE.Vector2(((e.clientX - rect.left) / rect.width) * 2 - 1, -((e.clientY - rect.top) / rect.height) * 2 + 1);
    this.raycaster.setFromCamera(ndc, this.camera);
    const visible = this.elementDots.filter((d) => d.visible);
    const hit = this.raycaster.intersectObjects(visible, false)[0];
    if (!hit) { this.tooltip.hidden = true; this.setHover(null); return; }
    const info = this.elementInfo[this.elementDots.indexOf(hit.object)];
    if (!info) return;
    this.tooltip.textContent = elementText(info);
    this.tooltip.style.left = `${e.clientX - rect.left + 14}px`;
    this.tooltip.style.top = `${e.clientY - rect.top + 14}px`;
    this.tooltip.hidden = false;
    this.setHover(info);
  }
}

const fmt = (x, d = 0) => (Number.isFinite(x) ? x.toFixed(d) : '-');

// The gains of one element, in the units a script writes them in.
export function elementText(info) {
  const el = info.el;
  const row = (label, a, d = 0) => `${label.padEnd(9)}${a.map((x) => fmt(x, d).padStart(8)).join('')}`;
  return [
    `${info.name}, element ${info.element}`,
    `origin   (${el.p.map((x) => fmt(x * 1000, 2)).join(', ')}) mm`,
    `                x       y       z`,
    row('k+ N/m', el.k_pos), row('k- N/m', el.k_neg),
    row('b+ Ns/m', el.b_pos, 1), row('b- Ns/m', el.b_neg, 1),
    row('a+ N', el.a_pos, 3), row('a- N', el.a_neg, 3),
  ].join('\n');
}
