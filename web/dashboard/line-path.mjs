// The points a plot line is drawn through, decimated: each block of `stride` samples (one pixel
// wide) becomes its minimum and maximum, in time order, so the line costs two points per pixel
// whatever the rate and keeps every spike. A point starts a new stroke (`join` false) when any two
// consecutive samples between it and the previous point lie further apart than lineGapS: a gap
// shows messages that never came, and only those (the decimated points themselves may lie further
// apart than lineGapS).
export function linePath(t, y, first, stride, lineGapS) {
  const points = [];
  let drawn = -1;
  const add = (k) => {
    let join = drawn >= 0;
    for (let m = drawn + 1; join && m <= k; m++) if (m > 0 && t[m] - t[m - 1] > lineGapS) join = false;
    points.push({ k, join });
    drawn = k;
  };
  for (let k0 = first; k0 < t.length; k0 += stride) {
    const k1 = Math.min(t.length, k0 + stride);
    let lo = k0;
    let hi = k0;
    for (let k = k0 + 1; k < k1; k++) {
      if (y[k] < y[lo]) lo = k;
      if (y[k] > y[hi]) hi = k;
    }
    add(Math.min(lo, hi));
    if (lo !== hi) add(Math.max(lo, hi));
  }
  return points;
}
