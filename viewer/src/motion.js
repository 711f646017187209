// The motion.json of a rameno solve (include/rameno/io/motion_json.hpp), read for drawing: no
// three.js here, so that node can test it. World = the trial's lab in model axes (+Y up, metres);
// quaternions [w, x, y, z]; joint j maps a point x it carries to c_j + R_j (x − c_j) in its
// parent's frame, and the root joint's world frame is given per frame (root.translation is the
// world position of its centre, root.rotation its orientation).

export const FORMAT = 'rameno-motion';

/** Throws an Error naming what is wrong when `data` is not a motion.json of version 1. */
export function checkMotion(data) {
  if (!data || data.format !== FORMAT) throw new Error('not a rameno motion file (format is not "rameno-motion")');
  if (data.version !== 1) throw new Error(`motion.json version ${data.version} is not supported (expected 1)`);
  const n = data.frames.length;
  const checks = [
    ['times', data.times.length, n],
    ['root.translation', data.root.translation.length, 3 * n],
    ['root.rotation', data.root.rotation.length, 4 * n],
    ['rotations.values', data.rotations.values.length, 4 * n * data.rotations.joints.length],
    ['markers.positions', data.markers.positions.length, 3 * n * data.markers.names.length],
    ['errors.rms_mm', data.errors.rms_mm.length, n],
    ['iterations', data.iterations.length, n],
  ];
  if (data.quality) checks.push(['quality', data.quality.length, n]);
  if (data.isb) data.isb.degrees.forEach((c, i) => checks.push([`isb ${data.isb.labels[i]}`, c.length, n]));
  if (data.untracked) checks.push(['untracked.positions', data.untracked.positions.length, 3 * n * data.untracked.names.length]);
  for (const [what, got, want] of checks)
    if (got !== want) throw new Error(`motion.json: ${what} has ${got} values, ${want} expected for ${n} frames`);
  return n;
}

export function quatMul(a, b) {
  const [aw, ax, ay, az] = a, [bw, bx, by, bz] = b;
  return [aw * bw - ax * bx - ay * by - az * bz,
          aw * bx + ax * bw + ay * bz - az * by,
          aw * by - ax * bz + ay * bw + az * bx,
          aw * bz + ax * by - ay * bx + az * bw];
}

export function rotate(q, v) {
  const [w, x, y, z] = q;
  // v + 2 w (u × v) + 2 u × (u × v), u = (x, y, z)
  const tx = 2 * (y * v[2] - z * v[1]), ty = 2 * (z * v[0] - x * v[2]), tz = 2 * (x * v[1] - y * v[0]);
  return [v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz), v[2] + w * tz + (x * ty - y * tx)];
}

const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];

/** Local rotation of every joint in frame f ([w,x,y,z]; identity for joints that do not move). */
export function jointRotations(data, f) {
  const joints = data.skeleton.joints;
  const out = joints.map(() => [1, 0, 0, 0]);
  out[0] = data.root.rotation.slice(4 * f, 4 * f + 4);
  const moving = data.rotations.joints, values = data.rotations.values, m = moving.length;
  for (let k = 0; k < m; ++k) out[moving[k]] = values.slice(4 * (f * m + k), 4 * (f * m + k) + 4);
  return out;
}

/**
 * Forward kinematics of frame f: world orientation and centre of every joint, and world position
 * of every site. Joints are in pre-order (parents first), as rameno writes them.
 */
export function worldPose(data, f) {
  const joints = data.skeleton.joints;
  const local = jointRotations(data, f);
  const rot = new Array(joints.length), pos = new Array(joints.length);
  for (let j = 0; j < joints.length; ++j) {
    const p = joints[j].parent;
    if (p < 0) {
      rot[j] = local[j];
      pos[j] = data.root.translation.slice(3 * f, 3 * f + 3);
    } else {
      rot[j] = quatMul(rot[p], local[j]);
      pos[j] = add(pos[p], rotate(rot[p], sub(joints[j].center, joints[p].center)));
    }
  }
  const sites = data.skeleton.sites.map((s) => add(pos[s.joint], rotate(rot[s.joint], sub(s.position, joints[s.joint].center))));
  return { rotations: rot, centres: pos, sites };
}

/** Measured position of marker k in frame f, or null in a gap. */
export function markerAt(data, f, k) {
  const m = data.markers.names.length, i = 3 * (f * m + k), p = data.markers.positions;
  return p[i] === null ? null : [p[i], p[i + 1], p[i + 2]];
}

/** Index of the frame whose time is nearest `t` (seconds from the first frame). */
export function frameAtTime(data, t) {
  const times = data.times, t0 = times[0];
  let lo = 0, hi = times.length - 1;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (times[mid] - t0 < t) lo = mid + 1; else hi = mid;
  }
  if (lo > 0 && Math.abs(times[lo - 1] - t0 - t) <= Math.abs(times[lo] - t0 - t)) return lo - 1;
  return lo;
}

/** The angle curves a person most likely wants first: the right shoulder complex, else the first three. */
export function defaultAngles(labels) {
  const prefer = ['r_shoulder.', 'r_sternoclavicular.', 'r_acromioclavicular.'];
  const picked = [];
  for (const p of prefer) labels.forEach((l, i) => { if (l.startsWith(p) && picked.length < 6) picked.push(i); });
  if (picked.length) return picked;
  return labels.slice(0, 3).map((_, i) => i);
}

// --- the lab's view: angle names, timeline marks, exports, comparison ---------------------------

const ISB_JOINTS = {
  ht: 'humerothoracic', gh: 'glenohumeral', st: 'scapulothoracic', sc: 'sternoclavicular', ac: 'acromioclavicular',
};

/**
 * The anatomical name of an angles-isb.csv column ("ht.elevation" → "humerothoracic elevation";
 * "ac.y" → "acromioclavicular Y (1st of Y–X–Z)"), or null for a label that is not one.
 */
export function isbAngleName(label) {
  const [joint, angle] = label.split('.');
  const name = ISB_JOINTS[joint];
  if (!name || !angle) return null;
  if (/^[xyz]$/.test(angle)) {
    const order = { y: '1st', x: '2nd', z: '3rd' }[angle];
    return `${name} ${angle.toUpperCase()} (${order} of Y–X–Z)`;
  }
  return `${name} ${angle.replaceAll('_', ' ')}`;
}

/**
 * Every curve the angle list offers: the ISB angles first (motion.isb, angles-isb.csv's columns,
 * with their anatomical names), then the joint model's DOFs (angles.csv's columns). Each is
 * {key, group, label, name, degrees}; `key` is unique ("isb:ht.elevation", "dof:r_shoulder.z").
 */
export function angleSeries(data) {
  const out = [];
  if (data.isb)
    data.isb.labels.forEach((l, i) => out.push({
      key: `isb:${l}`, group: 'ISB (Wu et al. 2005), angles-isb.csv', label: l, name: `${isbAngleName(l) ?? l} (${l})`,
      degrees: data.isb.degrees[i],
    }));
  data.angles.labels.forEach((l, i) => out.push({
    key: `dof:${l}`, group: 'joint model DOFs, angles.csv', label: l, name: l, degrees: data.angles.degrees[i],
  }));
  return out;
}

/** The curves shown first: the humerothoracic and scapulothoracic angles, else defaultAngles. */
export function defaultSeries(series) {
  const isb = series.filter((s) => s.key.startsWith('isb:ht.') || s.key.startsWith('isb:st.')).map((s) => s.key);
  if (isb.length) return isb;
  const dofs = series.filter((s) => s.key.startsWith('dof:'));
  return defaultAngles(dofs.map((s) => s.label)).map((i) => dofs[i].key);
}

/**
 * The frames the timeline marks: `failed` (not converged or not placed: angles.csv's
 * not_converged) and `filled` (a tracked marker gap-filled), as sorted frame indices, and the same
 * as runs [first, last] of consecutive indices for drawing.
 */
export function timelineMarks(data) {
  const n = data.frames.length, failed = [], filled = [];
  for (let f = 0; f < n; ++f) {
    const q = data.quality ? data.quality[f] : (data.converged[f] ? 'ok' : 'not_converged');
    const flags = q.split('+');
    if (flags.includes('not_converged')) failed.push(f);
    if (flags.includes('filled')) filled.push(f);
  }
  const runs = (list) => {
    const out = [];
    for (const f of list) {
      if (out.length && out[out.length - 1][1] === f - 1) out[out.length - 1][1] = f;
      else out.push([f, f]);
    }
    return out;
  };
  return { failed, filled, failedRuns: runs(failed), filledRuns: runs(filled) };
}

/** For each frame of `a`, the index of the frame of `b` with the same trial frame number, or null. */
export function alignFrames(a, b) {
  const index = new Map(b.frames.map((fr, i) => [fr, i]));
  return a.frames.map((fr) => (index.has(fr) ? index.get(fr) : null));
}

/** `values` (one array per series, frame-aligned with `b`) taken at the frames of `a`. */
export function alignedValues(align, values) {
  return values.map((v) => align.map((i) => (i === null ? null : v[i])));
}

/** Marker k's error curve (mm, null where missing) from errors.per_marker_mm (frames × markers). */
export function markerErrorCurve(data, k) {
  const nm = data.markers.names.length;
  return data.frames.map((_, f) => data.errors.per_marker_mm[f * nm + k]);
}

/** The markers with the largest mean error, worst first (for the residual plot's first choice). */
export function worstMarkers(data, count = 3) {
  const nm = data.markers.names.length;
  const mean = [];
  for (let k = 0; k < nm; ++k) {
    const c = markerErrorCurve(data, k).filter((v) => v !== null);
    mean.push([k, c.length ? c.reduce((a, b) => a + b, 0) / c.length : -1]);
  }
  return mean.filter(([, m]) => m >= 0).sort((a, b) => b[1] - a[1]).slice(0, count).map(([k]) => k);
}

/** A plot's curves as CSV: a header of the names, then one row per frame (empty for null). */
export function plotCsv(names, columns) {
  const field = (s) => (/[",\n]/.test(s) ? `"${s.replaceAll('"', '""')}"` : s);
  const lines = [names.map(field).join(',')];
  const n = columns.length ? columns[0].length : 0;
  for (let i = 0; i < n; ++i) lines.push(columns.map((c) => (c[i] === null || c[i] === undefined ? '' : String(c[i]))).join(','));
  return `${lines.join('\n')}\n`;
}
