// node --test: the viewer's reading of motion.json (src/motion.js), against hand-computed poses.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  checkMotion, worldPose, frameAtTime, markerAt, defaultAngles, rotate, quatMul, isbAngleName, angleSeries, defaultSeries,
  timelineMarks, alignFrames, alignedValues, markerErrorCurve, worstMarkers, plotCsv,
} from '../src/motion.js';

// Two joints: a root at (0, 1, 0) and an arm joint at (−0.2, 1.4, 0) carrying a hand Site 0.5 m
// below it. Frame 0 at rest; frame 1 moved by (1, 0, 2), the root turned 90° about +Y, the arm
// abducted 90° about +Z (the hand goes from below the shoulder towards +X in the arm's frame).
const s = Math.SQRT1_2;
const motion = () => ({
  format: 'rameno-motion', version: 1, frames: [10, 11], times: [0.5, 0.55],
  skeleton: {
    joints: [{ name: 'HumanoidRoot', parent: -1, center: [0, 1, 0] }, { name: 'r_shoulder', parent: 0, center: [-0.2, 1.4, 0] }],
    sites: [{ name: 'r_hand', joint: 1, position: [-0.2, 0.9, 0], kind: 'marker' }],
  },
  root: { translation: [0, 1, 0, 1, 1, 2], rotation: [1, 0, 0, 0, s, 0, s, 0] },
  rotations: { joints: [1], values: [1, 0, 0, 0, s, 0, 0, s] },
  markers: { names: ['r_hand'], labels: ['r_hand'], sites: [0], positions: [-0.2, 0.9, 0, null, null, null] },
  errors: { rms_mm: [1, null], max_mm: [1, null], per_marker_mm: [1, null] },
  iterations: [3, 4], converged: [true, false],
  angles: { labels: ['r_shoulder.x', 'r_shoulder.z'], degrees: [[0, 0], [0, 90]] },
});

const near = (a, b, eps = 1e-12) => a.forEach((v, i) => assert.ok(Math.abs(v - b[i]) < eps, `${a} vs ${b}`));

test('rotate and multiply follow Hamilton, column vectors', () => {
  near(rotate([s, 0, 0, s], [1, 0, 0]), [0, 1, 0]);  // 90° about +Z takes +X to +Y
  near(quatMul([s, 0, s, 0], [s, 0, s, 0]), [0, 0, 1, 0]);  // two 90° turns about +Y are 180°
});

test('the rest frame puts every Site where the model has it', () => {
  const d = motion();
  assert.equal(checkMotion(d), 2);
  const p = worldPose(d, 0);
  near(p.sites[0], [-0.2, 0.9, 0]);
  near(p.centres[1], [-0.2, 1.4, 0]);
});

test('a moved frame composes placement and joint rotation', () => {
  const p = worldPose(motion(), 1);
  // Arm frame: hand − shoulder = (0, −0.5, 0) turned 90° about +Z → (0.5, 0, 0); then the root's
  // 90° about +Y → (0, 0, −0.5). Shoulder: root (1, 1, 2) + Ry90 (−0.2, 0.4, 0) = (1, 1.4, 2.2).
  near(p.centres[1], [1, 1.4, 2.2]);
  near(p.sites[0], [1, 1.4, 1.7]);
});

test('gaps, times and defaults', () => {
  const d = motion();
  assert.deepEqual(markerAt(d, 0, 0), [-0.2, 0.9, 0]);
  assert.equal(markerAt(d, 1, 0), null);
  assert.equal(frameAtTime(d, 0), 0);
  assert.equal(frameAtTime(d, 0.04), 1);
  assert.equal(frameAtTime(d, 0.02), 0);
  assert.deepEqual(defaultAngles(['a.x', 'r_shoulder.x', 'r_shoulder.z']), [1, 2]);
  assert.deepEqual(defaultAngles(['a', 'b', 'c', 'd']), [0, 1, 2]);
});

test('a wrong file is refused with a reason', () => {
  assert.throws(() => checkMotion({ format: 'other' }), /not a rameno motion/);
  const d = motion();
  d.root.rotation.pop();
  assert.throws(() => checkMotion(d), /root.rotation has 7 values, 8 expected/);
});

test('ISB columns get their anatomical names; other labels none', () => {
  assert.equal(isbAngleName('ht.plane_of_elevation'), 'humerothoracic plane of elevation');
  assert.equal(isbAngleName('st.posterior_tilt'), 'scapulothoracic posterior tilt');
  assert.equal(isbAngleName('sc.retraction'), 'sternoclavicular retraction');
  assert.equal(isbAngleName('ac.x'), 'acromioclavicular X (2nd of Y–X–Z)');
  assert.equal(isbAngleName('r_shoulder.z'), null);
});

test('the angle list puts the ISB angles first and picks the humerothoracic and scapulothoracic ones', () => {
  const d = motion();
  d.isb = { labels: ['ht.elevation', 'gh.elevation', 'st.upward_rotation'], degrees: [[1, 2], [3, 4], [5, 6]] };
  const s = angleSeries(d);
  assert.deepEqual(s.map((x) => x.key), ['isb:ht.elevation', 'isb:gh.elevation', 'isb:st.upward_rotation', 'dof:r_shoulder.x', 'dof:r_shoulder.z']);
  assert.equal(s[0].name, 'humerothoracic elevation (ht.elevation)');
  assert.deepEqual(s[2].degrees, [5, 6]);
  assert.deepEqual(defaultSeries(s), ['isb:ht.elevation', 'isb:st.upward_rotation']);
  // Without ISB angles: the right shoulder's DOFs, as before.
  assert.deepEqual(defaultSeries(angleSeries(motion())), ['dof:r_shoulder.x', 'dof:r_shoulder.z']);
});

test('the timeline marks the not converged and the gap-filled frames, in runs', () => {
  const d = motion();
  d.frames = [1, 2, 3, 4, 5, 6];
  d.quality = ['ok', 'not_converged', 'not_converged+filled', 'filled', 'jump', 'filled+wrapped'];
  const m = timelineMarks(d);
  assert.deepEqual(m.failed, [1, 2]);
  assert.deepEqual(m.filled, [2, 3, 5]);
  assert.deepEqual(m.failedRuns, [[1, 2]]);
  assert.deepEqual(m.filledRuns, [[2, 3], [5, 5]]);
  // A motion.json without quality flags: the converged flags.
  assert.deepEqual(timelineMarks(motion()).failed, [1]);
});

test('a compared solve is matched frame by frame number', () => {
  const a = { frames: [10, 11, 12, 13] }, b = { frames: [11, 13, 14] };
  const al = alignFrames(a, b);
  assert.deepEqual(al, [null, 0, null, 1]);
  assert.deepEqual(alignedValues(al, [[7, 8, 9]]), [[null, 7, null, 8]]);
});

test('per-marker residual curves, the worst markers, and the CSV of a plot', () => {
  const d = motion();
  d.markers.names = ['a', 'b'];
  d.errors.per_marker_mm = [1, 5, null, 7];
  assert.deepEqual(markerErrorCurve(d, 1), [5, 7]);
  assert.deepEqual(markerErrorCurve(d, 0), [1, null]);
  assert.deepEqual(worstMarkers(d, 1), [1]);
  assert.equal(plotCsv(['frame', 'x, y'], [[1, 2], [0.5, null]]), 'frame,"x, y"\n1,0.5\n2,\n');
});

test('the lab fields are checked against the frame count too', () => {
  const d = motion();
  d.isb = { labels: ['ht.elevation'], degrees: [[1]] };
  assert.throws(() => checkMotion(d), /isb ht.elevation has 1 values, 2 expected/);
  const e = motion();
  e.untracked = { names: ['x'], sites: [-1], positions: [0, 0, 0] };
  assert.throws(() => checkMotion(e), /untracked.positions has 3 values, 6 expected/);
  const q = motion();
  q.quality = ['ok', 'ok'];
  assert.equal(checkMotion(q), 2);
});
