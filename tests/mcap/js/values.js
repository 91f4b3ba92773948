"use strict";
// Decoded values -> plain JSON-comparable values (BigInt -> Number when exact, typed arrays ->
// arrays), so that two decoders' outputs compare; shared by check-mcap.js and the bridge's clients.
function plain(v) {
  if (typeof v === "bigint") return Number.isSafeInteger(Number(v)) ? Number(v) : v.toString();
  if (ArrayBuffer.isView(v)) return Array.from(v, plain);
  if (Array.isArray(v)) return v.map(plain);
  if (v && typeof v === "object") {
    const o = {};
    for (const [k, x] of Object.entries(v)) o[k] = plain(x);
    return o;
  }
  return v;
}

module.exports = { plain };
