// The page `rameno view` writes: a summary of the solve, the solved skeleton animated, the
// measured markers with the residual to their model Sites (held-out and untracked markers in their
// own colours), the scapula (TS, AI, AA) highlighted, a timeline marking failed and gap-filled
// frames, and plots of the ISB and DOF angles, the marker error, each marker's residual and the
// iterations, each exportable as PNG and CSV. A second solve (`rameno view A --compare B`) is
// overlaid: its curves dashed, its skeleton ghosted. Everything comes from the motion.json files
// embedded in the page (script#rameno-motion, script#rameno-motion-compare); nothing is fetched,
// so the page works offline.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import './style.css';
import {
  checkMotion, worldPose, markerAt, frameAtTime, angleSeries, defaultSeries, timelineMarks, alignFrames, alignedValues,
  markerErrorCurve, worstMarkers, plotCsv,
} from './motion.js';

const $ = (id) => document.getElementById(id);

function fail(message) {
  const box = $('error');
  box.textContent = message;
  box.hidden = false;
  window.ramenoViewer = { ready: false, error: message };
}

function readMotion(id) {
  const el = $(id);
  if (!el) return null;
  const d = JSON.parse(el.textContent);
  checkMotion(d);
  return d;
}

const fmt = (v, digits = 1) => (v === null || v === undefined || Number.isNaN(v) ? '—' : Number(v).toFixed(digits));

// The summary header: what was solved, how, and how well.
function summaryItems(d) {
  const s = d.summary || {};
  const conv = s.frames !== undefined ? `${s.converged} of ${s.frames}` : `${d.converged.filter(Boolean).length} of ${d.frames.length}`;
  const failed = s.failed !== undefined ? s.failed : d.converged.filter((c) => !c).length;
  return [
    ['trial', s.trial || d.source || '—'],
    ['solver', s.solver ? `${s.solver}${s.protocol ? ` (${s.protocol} protocol)` : ''}` : '—'],
    ['model', s.model || d.skeleton.name || '—'],
    ['marker set', s.marker_set || '—'],
    ['marker RMS', s.marker_rms_mm !== undefined ? `${fmt(s.marker_rms_mm)} mm (max ${fmt(s.marker_max_mm)} mm)` : '—'],
    ['worst marker', s.worst_marker ? `${s.worst_marker} ${fmt(s.worst_marker_rms_mm)} mm RMS` : '—'],
    ['converged', conv],
    ['failed frames', String(failed)],
    ['gap-filled frames', s.filled_frames !== undefined ? String(s.filled_frames) : '—'],
  ];
}

function fillSummary(el, d, which) {
  el.textContent = '';
  const h = document.createElement('h2');
  h.textContent = which;
  el.appendChild(h);
  const dl = document.createElement('dl');
  for (const [k, v] of summaryItems(d)) {
    const dt = document.createElement('dt');
    dt.textContent = k;
    const dd = document.createElement('dd');
    dd.textContent = v;
    dd.dataset.field = k;
    dl.append(dt, dd);
  }
  el.appendChild(dl);
}

function download(filename, url) {
  const a = document.createElement('a');
  a.href = url;
  a.download = filename;
  document.body.appendChild(a);
  a.click();
  a.remove();
}

function main() {
  let data, cmp;
  try {
    data = readMotion('rameno-motion');
    cmp = readMotion('rameno-motion-compare');
  } catch (e) {
    fail(`This page holds no readable motion: ${e.message}`);
    return;
  }
  const n = data.frames.length;
  const joints = data.skeleton.joints, sites = data.skeleton.sites;
  $('title').textContent = data.title || data.source || 'rameno';
  $('subtitle').textContent =
    `${joints.length} joints · ${n} frames · ${data.markers.names.length} markers` +
    (data.smoothing_hz ? ` · smoothed at ${data.smoothing_hz} Hz` : '') +
    (cmp ? ` · compared with ${cmp.title || cmp.source}` : '');
  fillSummary($('summary-a'), data, cmp ? 'A (solid)' : 'solve');
  if (cmp) {
    $('summary-b').hidden = false;
    fillSummary($('summary-b'), cmp, 'B (dashed, ghosted)');
  }
  const align = cmp ? alignFrames(data, cmp) : null;

  // --- 3-D scene -------------------------------------------------------------------------------
  const canvas = $('scene');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f4f1);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8a80, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(2, 4, 3);
  scene.add(sun);

  // Where the subject is: the mean root position; which way it faces at the first frame.
  const centre = new THREE.Vector3();
  for (let f = 0; f < n; ++f) centre.add(new THREE.Vector3(...data.root.translation.slice(3 * f, 3 * f + 3)));
  centre.divideScalar(n);
  // The model's origin is on the floor between the feet (rameno's model space), so the floor lies
  // the root centre's rest height below the root.
  const grid = new THREE.GridHelper(6, 24, 0x9a9a92, 0xcfcfc8);
  grid.position.set(centre.x, centre.y - joints[0].center[1], centre.z);
  scene.add(grid);
  const q0 = data.root.rotation.slice(0, 4);
  const facing = new THREE.Vector3(0, 0, 1).applyQuaternion(new THREE.Quaternion(q0[1], q0[2], q0[3], q0[0]));
  facing.y = 0;
  if (facing.lengthSq() < 1e-6) facing.set(0, 0, 1);
  facing.normalize();
  // The whole figure from its front-right, the right shoulder (the point of it all) towards the
  // camera: the subject's right is facing × up.
  const right = new THREE.Vector3().crossVectors(facing, new THREE.Vector3(0, 1, 0));
  // Framed to hold the figure from the floor to the highest joint of the trial (an arm raised
  // overhead included), sampled over some 40 frames.
  const floor = grid.position.y;
  let top = floor + 1.8;
  for (let f = 0; f < n; f += Math.max(1, Math.floor(n / 40)))
    for (const c of worldPose(data, f).centres) top = Math.max(top, c[1]);
  const scale = (top - floor) / 1.8;
  const target = new THREE.Vector3(centre.x, Math.max(centre.y + 0.05, (floor + top) / 2), centre.z);
  const camera = new THREE.PerspectiveCamera(35, 1, 0.05, 100);
  camera.position.copy(target).addScaledVector(facing, 3.0 * scale).addScaledVector(right, 1.9 * scale)
    .add(new THREE.Vector3(0, 0.45, 0));
  const controls = new OrbitControls(camera, canvas);
  controls.target.copy(target);
  controls.update();

  const material = (color, opts = {}) => new THREE.MeshStandardMaterial({ color, roughness: 0.6, metalness: 0.0, ...opts });
  const boneMat = material(0xd9d2bd), jointMat = material(0x5a5f6b), siteMat = material(0x2f6ff2),
    scapMat = material(0xe31b0f), markerMat = material(0xffc400), otherSiteMat = material(0x9aa0aa),
    heldOutMat = material(0x00a6a6), untrackedMat = material(0x8e44ad);
  const ghostOpts = { transparent: true, opacity: 0.4, depthWrite: false };
  const ghostBoneMat = material(0x2a6fdb, ghostOpts), ghostJointMat = material(0x2a6fdb, ghostOpts);
  const sphereGeo = new THREE.SphereGeometry(1, 20, 14);
  const ball = (r, mat) => {
    const m = new THREE.Mesh(sphereGeo, mat);
    m.scale.setScalar(r);
    return m;
  };

  // One group per joint, at its centre, in its parent's group: the H-Anim hierarchy.
  const buildSkeleton = (d, bones, balls) => {
    const js = d.skeleton.joints;
    const gs = js.map(() => new THREE.Group());
    js.forEach((j, k) => {
      if (j.parent < 0) scene.add(gs[k]);
      else {
        const p = js[j.parent];
        gs[k].position.set(j.center[0] - p.center[0], j.center[1] - p.center[1], j.center[2] - p.center[2]);
        gs[j.parent].add(gs[k]);
        // The bone from the parent's centre to this one, carried by the parent.
        const dv = gs[k].position.clone(), len = dv.length();
        if (len > 1e-3) {
          const bone = new THREE.Mesh(new THREE.CylinderGeometry(0.007, 0.007, len, 10), bones);
          bone.position.copy(dv).multiplyScalar(0.5);
          bone.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), dv.clone().normalize());
          gs[j.parent].add(bone);
        }
      }
      gs[k].add(ball(0.011, balls));
    });
    return gs;
  };
  const tmpQ = new THREE.Quaternion();
  const poseSkeleton = (d, gs, f) => {
    const t = d.root.translation, r = d.root.rotation;
    gs[0].position.set(t[3 * f], t[3 * f + 1], t[3 * f + 2]);
    gs[0].quaternion.set(r[4 * f + 1], r[4 * f + 2], r[4 * f + 3], r[4 * f]);
    const mv = d.rotations.joints, v = d.rotations.values, m = mv.length;
    for (let k = 0; k < m; ++k) {
      const o = 4 * (f * m + k);
      gs[mv[k]].quaternion.copy(tmpQ.set(v[o + 1], v[o + 2], v[o + 3], v[o]));
    }
  };
  const groups = buildSkeleton(data, boneMat, jointMat);
  const ghost = cmp ? buildSkeleton(cmp, ghostBoneMat, ghostJointMat) : null;

  const otherSites = [];
  sites.forEach((st) => {
    const j = joints[st.joint];
    const kind = st.kind;
    const mesh = ball(kind === 'scapula' ? 0.016 : kind === 'marker' ? 0.01 : 0.006,
      kind === 'scapula' ? scapMat : kind === 'marker' ? siteMat : otherSiteMat);
    mesh.position.set(st.position[0] - j.center[0], st.position[1] - j.center[1], st.position[2] - j.center[2]);
    groups[st.joint].add(mesh);
    if (kind === 'site') otherSites.push(mesh);
  });
  otherSites.forEach((m) => { m.visible = false; });

  // Measured markers and the residual lines to their Sites; the held-out markers (left out of the
  // solve: --exclude-markers, rameno validate) in their own colour, as the model's prediction test.
  const nm = data.markers.names.length;
  const heldOut = new Set(data.markers.excluded || []);
  const markerMeshes = data.markers.names.map((_, k) => {
    const m = ball(heldOut.has(k) ? 0.014 : 0.012, heldOut.has(k) ? heldOutMat : markerMat);
    scene.add(m);
    return m;
  });
  const residualGeo = new THREE.BufferGeometry();
  residualGeo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(nm * 6), 3));
  const residuals = new THREE.LineSegments(residualGeo, new THREE.LineBasicMaterial({ color: 0xd0006f }));
  scene.add(residuals);
  // The trial's markers the solve did not use, and the line to the model Site of the same name.
  const un = data.untracked || { names: [], sites: [], positions: [] };
  const nu = un.names.length;
  const untrackedMeshes = un.names.map(() => {
    const m = ball(0.012, untrackedMat);
    scene.add(m);
    return m;
  });
  const untrackedGeo = new THREE.BufferGeometry();
  untrackedGeo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(Math.max(nu, 1) * 6), 3));
  const untrackedLines = new THREE.LineSegments(untrackedGeo, new THREE.LineBasicMaterial({ color: 0x8e44ad }));
  scene.add(untrackedLines);
  const untrackedAt = (f, k) => {
    const i = 3 * (f * nu + k), p = un.positions;
    return p[i] === null ? null : [p[i], p[i + 1], p[i + 2]];
  };
  if (!nu) $('legend-untracked').hidden = true;
  if (!heldOut.size) $('legend-held-out').hidden = true;
  if (!cmp) $('legend-ghost').hidden = true;

  // The scapula as a triangle TS–AI–AA (right side when present).
  const scapIdx = ['r_trigonum_spinae', 'r_angulus_inferior', 'r_angulus_acromialis']
    .map((name) => sites.findIndex((st) => st.name === name));
  let scapula = null;
  if (scapIdx.every((i) => i >= 0)) {
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(9), 3));
    scapula = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ color: 0xe31b0f, transparent: true, opacity: 0.35, side: THREE.DoubleSide }));
    scene.add(scapula);
  }

  const resize = () => {
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (canvas.width !== Math.floor(w * renderer.getPixelRatio()) || canvas.height !== Math.floor(h * renderer.getPixelRatio())) {
      renderer.setSize(w, h, false);
      camera.aspect = w / Math.max(h, 1);
      camera.updateProjectionMatrix();
    }
  };

  // --- timeline marks -------------------------------------------------------------------------------
  const marks = timelineMarks(data);
  const marksEl = $('marks');
  const addRuns = (runs, cls, what) => {
    for (const [a, b] of runs) {
      const el = document.createElement('div');
      el.className = `mark ${cls}`;
      const span = Math.max(n - 1, 1);
      el.style.left = `${(100 * a) / span}%`;
      el.style.width = `max(2px, ${(100 * (b - a)) / span}%)`;
      el.dataset.first = String(a);
      el.dataset.last = String(b);
      el.title = a === b ? `${what}: frame ${data.frames[a]}` : `${what}: frames ${data.frames[a]}–${data.frames[b]}`;
      el.addEventListener('click', () => { pause(); setFrame(a); });
      marksEl.appendChild(el);
    }
  };
  addRuns(marks.filledRuns, 'filled', 'gap-filled');
  addRuns(marks.failedRuns, 'failed', 'not converged');
  $('marks-legend').textContent =
    `${marks.failed.length} failed frame${marks.failed.length === 1 ? '' : 's'} (red), ` +
    `${marks.filled.length} gap-filled (amber)`;

  // --- plots ------------------------------------------------------------------------------------
  const x = data.times.map((t) => t - data.times[0]);
  const palette = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22'];
  const dashB = [6, 4];
  let current = 0;
  const cursorPlugin = () => ({
    hooks: {
      draw: (u) => {
        const cx = u.valToPos(x[current], 'x', true);
        const ctx = u.ctx;
        ctx.save();
        ctx.strokeStyle = '#111';
        ctx.lineWidth = 1.5 * devicePixelRatio;
        ctx.beginPath();
        ctx.moveTo(cx, u.bbox.top);
        ctx.lineTo(cx, u.bbox.top + u.bbox.height);
        ctx.stroke();
        ctx.restore();
      },
    },
  });
  // Each plot: its uPlot, and what its CSV holds (the curves as plotted, B's at A's frames).
  const plots = new Map();
  // The legend shows the values of the current frame, always: at load, after a jump, and when the
  // mouse leaves a plot (uPlot would otherwise show the hovered or the last frame).
  const syncPlot = (u) => {
    u.setCursor({ left: u.valToPos(x[current], 'x'), top: 4 }, false);
    u.setLegend({ idx: current }, false);
  };
  const valueOf = (_, v) => (v === null || v === undefined ? '–' : v.toFixed(2));
  const makePlot = (id, title, yLabel, series, values) => {
    const box = $(id);
    const el = box.querySelector('.plot');
    if (plots.has(id)) plots.get(id).u.destroy();
    el.textContent = '';
    box.hidden = !series.length;
    if (!series.length) {
      plots.delete(id);
      return null;
    }
    const width = Math.max(280, el.clientWidth || 420);
    const opts = {
      title, width, height: 170, plugins: [cursorPlugin()],
      scales: { x: { time: false } },
      axes: [{ label: 'time (s)' }, { label: yLabel }],
      series: [{ label: 'time (s)', value: (_, v) => (v === null || v === undefined ? '–' : v.toFixed(3)) },
        ...series.map((sr) => ({ value: valueOf, width: 1.5, ...sr }))],
      cursor: { y: false, drag: { x: false, y: false } },
    };
    const u = new uPlot(opts, [x, ...values], el);
    u.over.addEventListener('click', () => {
      const idx = u.cursor.idx;
      if (idx !== null && idx !== undefined) setFrame(idx);
    });
    u.over.addEventListener('mouseleave', () => syncPlot(u));
    plots.set(id, { u, title, yLabel, names: series.map((sr) => sr.label), values });
    syncPlot(u);
    return u;
  };
  // PNG: the plot's canvas (curves and axes) under its title, over a legend of its curves.
  const plotPng = (id) => {
    const { u, title, names } = plots.get(id);
    const src = u.ctx.canvas, ratio = src.width / Math.max(u.width, 1);
    const c = document.createElement('canvas');
    const lineH = 16 * ratio;
    c.width = src.width;
    c.height = src.height + 2 * lineH + Math.ceil(names.length / 3) * lineH;
    const g = c.getContext('2d');
    g.fillStyle = '#fff';
    g.fillRect(0, 0, c.width, c.height);
    g.fillStyle = '#111';
    g.font = `${13 * ratio}px sans-serif`;
    g.fillText(title, 8 * ratio, lineH);
    g.drawImage(src, 0, 1.5 * lineH);
    names.forEach((name, k) => {
      const sr = u.series[k + 1];
      const cx = (8 + (k % 3) * 200) * ratio, cy = src.height + 2.5 * lineH + Math.floor(k / 3) * lineH;
      g.strokeStyle = sr.stroke();
      g.lineWidth = 2 * ratio;
      g.setLineDash(sr.dash ? sr.dash.map((v) => v * ratio) : []);
      g.beginPath();
      g.moveTo(cx, cy - 4 * ratio);
      g.lineTo(cx + 18 * ratio, cy - 4 * ratio);
      g.stroke();
      g.fillStyle = '#111';
      g.font = `${11 * ratio}px sans-serif`;
      g.fillText(name, cx + 24 * ratio, cy);
    });
    return c.toDataURL('image/png');
  };
  const plotCsvText = (id) => {
    const { names, values } = plots.get(id);
    return plotCsv(['frame', 'time', ...names], [data.frames, data.times, ...values]);
  };
  const stem = (data.summary && data.summary.trial) || 'rameno';
  document.querySelectorAll('.plot-box').forEach((box) => {
    const id = box.id;
    box.querySelector('.png').addEventListener('click', () => download(`${stem}-${id}.png`, plotPng(id)));
    box.querySelector('.csv').addEventListener('click', () =>
      download(`${stem}-${id}.csv`, URL.createObjectURL(new Blob([plotCsvText(id)], { type: 'text/csv' }))));
  });

  // The angle list: the ISB angles by their anatomical names, then the joint model's DOFs.
  const series = angleSeries(data);
  const cmpSeries = cmp ? new Map(angleSeries(cmp).map((sr) => [sr.key, sr])) : null;
  const chosen = new Set(defaultSeries(series));
  const picker = $('angle-picker');
  const optgroups = new Map();
  series.forEach((sr, i) => {
    if (!optgroups.has(sr.group)) {
      const g = document.createElement('optgroup');
      g.label = sr.group;
      optgroups.set(sr.group, g);
      picker.appendChild(g);
    }
    const o = document.createElement('option');
    o.value = String(i);
    o.textContent = sr.name;
    o.selected = chosen.has(sr.key);
    optgroups.get(sr.group).appendChild(o);
  });
  const buildAnglePlot = () => {
    const picked = [...picker.selectedOptions].map((o) => series[Number(o.value)]);
    const specs = [], values = [];
    picked.forEach((sr, k) => {
      specs.push({ label: `${cmp ? 'A ' : ''}${sr.label}`, stroke: palette[k % palette.length] });
      values.push(sr.degrees);
    });
    if (cmp)
      picked.forEach((sr, k) => {
        const b = cmpSeries.get(sr.key);
        if (!b) return;
        specs.push({ label: `B ${sr.label}`, stroke: palette[k % palette.length], dash: dashB });
        values.push(...alignedValues(align, [b.degrees]));
      });
    makePlot('plot-angles', 'Joint angles', 'degrees', specs, values);
  };
  buildAnglePlot();
  picker.addEventListener('change', () => {
    buildAnglePlot();
    setFrame(current);
  });
  const firstPicked = [...picker.options].find((o) => o.selected);
  if (firstPicked) picker.scrollTop = firstPicked.offsetTop - picker.offsetTop;

  const errSpecs = [{ label: `${cmp ? 'A ' : ''}RMS`, stroke: '#1f77b4' }, { label: `${cmp ? 'A ' : ''}max`, stroke: '#d62728', width: 1.2 }];
  const errValues = [data.errors.rms_mm, data.errors.max_mm];
  if (cmp) {
    errSpecs.push({ label: 'B RMS', stroke: '#1f77b4', dash: dashB }, { label: 'B max', stroke: '#d62728', width: 1.2, dash: dashB });
    errValues.push(...alignedValues(align, [cmp.errors.rms_mm, cmp.errors.max_mm]));
  }
  makePlot('plot-error', 'Marker error (tracked markers)', 'mm', errSpecs, errValues);

  // Per-marker residuals, mm: the markers chosen in their list (the worst three first).
  const mpicker = $('marker-picker');
  const worst = new Set(worstMarkers(data, 3));
  const label = (k) => `${data.markers.labels[k]}${heldOut.has(k) ? ' (held out)' : ''}`;
  data.markers.labels.forEach((_, k) => {
    const o = document.createElement('option');
    o.value = String(k);
    o.textContent = label(k);
    o.selected = worst.has(k);
    mpicker.appendChild(o);
  });
  const cmpMarker = (k) => (cmp ? cmp.markers.names.indexOf(data.markers.names[k]) : -1);
  const buildResidualPlot = () => {
    const picked = [...mpicker.selectedOptions].map((o) => Number(o.value));
    const specs = [], values = [];
    picked.forEach((k, i) => {
      specs.push({ label: `${cmp ? 'A ' : ''}${label(k)}`, stroke: palette[i % palette.length] });
      values.push(markerErrorCurve(data, k));
    });
    if (cmp)
      picked.forEach((k, i) => {
        const kb = cmpMarker(k);
        if (kb < 0) return;
        specs.push({ label: `B ${label(k)}`, stroke: palette[i % palette.length], dash: dashB });
        values.push(...alignedValues(align, [markerErrorCurve(cmp, kb)]));
      });
    makePlot('plot-residuals', 'Residual per marker', 'mm', specs, values);
  };
  buildResidualPlot();
  mpicker.addEventListener('change', () => {
    buildResidualPlot();
    setFrame(current);
  });

  const itSpecs = [{ label: `${cmp ? 'A ' : ''}iterations`, stroke: '#2ca02c', paths: uPlot.paths.stepped({ align: 1 }) }];
  const itValues = [data.iterations];
  if (cmp) {
    itSpecs.push({ label: 'B iterations', stroke: '#2ca02c', dash: dashB, paths: uPlot.paths.stepped({ align: 1 }) });
    itValues.push(...alignedValues(align, [cmp.iterations]));
  }
  makePlot('plot-iterations', 'Iterations per frame (all chains)', 'iterations', itSpecs, itValues);

  // --- one frame ---------------------------------------------------------------------------------
  const slider = $('scrub');
  slider.max = String(n - 1);
  function setFrame(i) {
    current = Math.max(0, Math.min(n - 1, Math.round(Number(i)) || 0));
    const f = current;
    poseSkeleton(data, groups, f);
    if (ghost) {
      const fb = align[f];
      ghost[0].visible = fb !== null;
      if (fb !== null) poseSkeleton(cmp, ghost, fb);
    }
    const pose = worldPose(data, f);
    const lines = residualGeo.attributes.position.array;
    for (let k = 0; k < nm; ++k) {
      const p = markerAt(data, f, k);
      const st = data.markers.sites[k];
      markerMeshes[k].visible = p !== null;
      if (p) markerMeshes[k].position.set(p[0], p[1], p[2]);
      const q = st >= 0 ? pose.sites[st] : null;
      const a = p || q || [0, 0, 0], b = (p && q) ? q : a;
      lines.set([a[0], a[1], a[2], b[0], b[1], b[2]], 6 * k);
    }
    residualGeo.attributes.position.needsUpdate = true;
    residualGeo.computeBoundingSphere();
    const ulines = untrackedGeo.attributes.position.array;
    for (let k = 0; k < nu; ++k) {
      const p = untrackedAt(f, k);
      untrackedMeshes[k].visible = p !== null;
      if (p) untrackedMeshes[k].position.set(p[0], p[1], p[2]);
      const q = un.sites[k] >= 0 ? pose.sites[un.sites[k]] : null;
      const a = p || [0, 0, 0], b = (p && q) ? q : a;
      ulines.set([a[0], a[1], a[2], b[0], b[1], b[2]], 6 * k);
    }
    untrackedGeo.attributes.position.needsUpdate = true;
    untrackedGeo.computeBoundingSphere();
    if (scapula) {
      const arr = scapula.geometry.attributes.position.array;
      scapIdx.forEach((si, k) => arr.set(pose.sites[si], 3 * k));
      scapula.geometry.attributes.position.needsUpdate = true;
      scapula.geometry.computeBoundingSphere();
    }
    slider.value = String(f);
    $('frame-number').textContent = String(data.frames[f]);
    $('frame-index').textContent = `${f + 1} / ${n}`;
    $('frame-time').textContent = `${x[f].toFixed(3)} s`;
    const rms = data.errors.rms_mm[f], mx = data.errors.max_mm[f];
    $('frame-error').textContent = rms === null ? '—' : `${rms.toFixed(1)} mm RMS, ${mx.toFixed(1)} mm max`;
    $('frame-iterations').textContent = `${data.iterations[f]}${data.converged[f] ? '' : ' (not converged)'}`;
    $('frame-quality').textContent = data.quality ? data.quality[f] : (data.converged[f] ? 'ok' : 'not_converged');
    $('frame-worst').textContent = worstMarker(f);
    for (const { u } of plots.values()) syncPlot(u);
    render();
    return f;
  }
  function worstMarker(f) {
    const per = data.errors.per_marker_mm;
    let best = -1, name = '—';
    for (let k = 0; k < nm; ++k) {
      const e = per[f * nm + k];
      if (e !== null && e > best && !heldOut.has(k)) {
        best = e;
        name = `${data.markers.labels[k]} ${e.toFixed(1)} mm`;
      }
    }
    return name;
  }
  function render() {
    resize();
    renderer.render(scene, camera);
  }
  controls.addEventListener('change', render);
  window.addEventListener('resize', () => {
    render();
    for (const { u } of plots.values()) u.setSize({ width: Math.max(280, u.root.parentElement.clientWidth), height: 170 });
  });

  // --- timeline -------------------------------------------------------------------------------------
  let playing = false, startWall = 0, startTime = 0;
  const playButton = $('play');
  const speed = $('speed');
  const tick = (now) => {
    if (!playing) return;
    const elapsed = ((now - startWall) / 1000) * Number(speed.value) + startTime;
    const total = x[n - 1];
    const t = total > 0 ? elapsed % total : 0;
    setFrame(frameAtTime(data, t));
    requestAnimationFrame(tick);
  };
  const play = () => {
    if (playing || n < 2) return;
    playing = true;
    playButton.textContent = 'Pause';
    startWall = performance.now();
    startTime = x[current];
    requestAnimationFrame(tick);
  };
  const pause = () => {
    playing = false;
    playButton.textContent = 'Play';
  };
  playButton.addEventListener('click', () => (playing ? pause() : play()));
  slider.addEventListener('input', () => {
    pause();
    setFrame(slider.value);
  });
  $('prev').addEventListener('click', () => { pause(); setFrame(current - 1); });
  $('next').addEventListener('click', () => { pause(); setFrame(current + 1); });
  $('show-sites').addEventListener('change', (e) => {
    otherSites.forEach((st) => { st.visible = e.target.checked; });
    render();
  });
  window.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLSelectElement) return;
    if (e.key === ' ') { e.preventDefault(); playing ? pause() : play(); }
    if (e.key === 'ArrowRight') { pause(); setFrame(current + 1); }
    if (e.key === 'ArrowLeft') { pause(); setFrame(current - 1); }
  });

  setFrame(0);
  // After the first layout the plots may have been sized again: put their legends on the frame.
  requestAnimationFrame(() => { for (const { u } of plots.values()) syncPlot(u); });

  // What the page shows, for tests and scripts.
  const state = () => ({
    frame: current,
    frameNumber: data.frames[current],
    readout: Number($('frame-number').textContent),
    plots: [...plots.entries()].map(([id, { u, names }]) => ({
      id,
      names,
      legendIdx: u.legend.idx,
      cursorIdx: u.cursor.idx,
      legendValues: [...u.root.querySelectorAll('.u-legend .u-series')].slice(1)
        .map((tr) => tr.querySelector('.u-value')?.textContent ?? ''),
    })),
    marks: {
      failed: [...marksEl.querySelectorAll('.mark.failed')].map((el) => [Number(el.dataset.first), Number(el.dataset.last)]),
      filled: [...marksEl.querySelectorAll('.mark.filled')].map((el) => [Number(el.dataset.first), Number(el.dataset.last)]),
    },
    heldOut: [...heldOut].map((k) => ({
      name: data.markers.names[k], visible: markerMeshes[k].visible, colour: markerMeshes[k].material.color.getHex(),
      position: markerMeshes[k].position.toArray(),
    })),
    untracked: un.names.map((name, k) => ({
      name, site: un.sites[k], visible: untrackedMeshes[k].visible, colour: untrackedMeshes[k].material.color.getHex(),
      position: untrackedMeshes[k].position.toArray(),
      line: Array.from(untrackedGeo.attributes.position.array.slice(6 * k, 6 * k + 6)),
    })),
    markerColour: nm ? markerMeshes.find((_, k) => !heldOut.has(k))?.material.color.getHex() : null,
    ghost: ghost ? { visible: ghost[0].visible, opacity: ghostBoneMat.opacity, frame: align[current] } : null,
  });
  window.ramenoViewer = {
    ready: true,
    frameCount: n,
    setFrame,
    frame: () => current,
    frameNumber: () => data.frames[current],
    play,
    pause,
    state,
    plotPng,
    plotCsv: plotCsvText,
  };
}

main();
