// The dashboard's decimated plot line (web/dashboard/line-path.mjs): a stroke breaks where samples
// are missing and nowhere else, and the minimum and maximum of every pixel column stay drawn.
// usage: node line-path-test.mjs   (FCS_SOURCE_DIR: the repository)
import assert from "node:assert/strict";
import path from "node:path";

const { linePath } = await import(path.join(process.env.FCS_SOURCE_DIR, "web/dashboard/line-path.mjs"));
const gap = 0.05;  // config/bridge.yaml line_gap_s

// 20 s at 1 kHz on a 250-pixel plot: 80 samples a column, decimated points up to 0.16 s apart.
const n = 20000;
const t = Array.from({ length: n }, (_, k) => k * 1e-3);
const y = t.map((s) => Math.sin(7 * s) + (Math.round(s * 1e3) === 12345 ? 5 : 0));
const stride = Math.floor(n / 250);
let points = linePath(t, y, 0, stride, gap);
assert.equal(points[0].join, false, "the first point starts the stroke");
assert.equal(points.filter((p) => !p.join).length, 1, "a complete series is one stroke");
assert.ok(points.length <= 2 * Math.ceil(n / stride), "two points a column at most");
assert.ok(points.some((p) => p.k === 12345), "the spike is drawn");
for (let i = 1; i < points.length; i++) assert.ok(points[i].k > points[i - 1].k, "in time order");

// 0.3 s of messages that never came, from 8 s: exactly one more stroke, starting after the gap.
const keep = t.map((s) => !(s > 8.0005 && s < 8.3));
const tg = t.filter((_, k) => keep[k]);
const yg = y.filter((_, k) => keep[k]);
points = linePath(tg, yg, 0, stride, gap);
const starts = points.filter((p) => !p.join);
assert.equal(starts.length, 2, "one break for one gap");
assert.ok(tg[starts[1].k] >= 8.3, "the second stroke starts after the gap");

// A gap shorter than line_gap_s (30 ms) is joined; a first sample past the window start is honoured.
const ts = t.filter((s) => !(s > 5 && s < 5.03));
points = linePath(ts, ts.map(Math.cos), 1000, stride, gap);
assert.equal(points.filter((p) => !p.join).length, 1, "a short gap is no break");
assert.ok(points[0].k >= 1000, "drawing starts at the first sample in the window");
console.log("line-path: ok");
