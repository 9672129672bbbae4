"use strict";
// The trial's data, with no drawing: the typed arrays of the blob (base64,
// sections named by the JSON header), the truth map and one agent's
// belief rebuilt from the sightings at any tick, and the colour ramp.
// `replay.js` (inlined after this file, in the same script) draws them.
function replayData(H, text) {
  const raw = decode(text);
  const A = {};
  const TYPES = { f32: Float32Array, u32: Uint32Array, i32: Int32Array, u8: Uint8Array };
  for (const s of H.sections) A[s.name] = new TYPES[s.ty](raw.buffer, s.offset, s.len);
  const N = H.grid.nx * H.grid.ny, T = H.ticks;

  function decode(text) {
    const bin = atob(text);
    const out = new Uint8Array(new ArrayBuffer(bin.length + 4));
    for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
    return out;
  }

  // ---- maps rebuilt from the trace ----
  // Truth: `at` = t means every sighting stamped before t is applied.
  const truth = { seen: new Int32Array(N), at: -1 };
  function truthReset() {
    truth.seen.fill(0);
    const c = A.initial_cell, s = A.initial_seen;
    for (let i = 0; i < c.length; i++) truth.seen[c[i]] = s[i];
    truth.at = 0;
  }
  function truthTo(t) {
    if (truth.at < 0 || t < truth.at) truthReset();
    const start = A.sight_start, cell = A.sight_cell, seen = truth.seen;
    while (truth.at < t) {
      const st = truth.at;
      for (let i = start[st]; i < start[st + 1]; i++) seen[cell[i]] = st;
      truth.at++;
    }
  }
  // A belief: `at` = t means every cell the agent learned up to tick t - 1.
  const belief = { seen: new Int32Array(N), at: -1, agent: -1 };
  function beliefTo(agent, t) {
    const pre = "learned_" + agent;
    if (!A[pre + "_start"]) return false;
    if (belief.agent !== agent || belief.at < 0 || t + 1 < belief.at) {
      belief.seen.fill(0);
      const c = A.initial_cell, s = A.initial_seen;
      for (let i = 0; i < c.length; i++) belief.seen[c[i]] = s[i];
      belief.at = 0;
      belief.agent = agent;
    }
    const start = A[pre + "_start"], cell = A[pre + "_cell"], val = A[pre + "_seen"];
    const seen = belief.seen;
    while (belief.at <= t && belief.at <= T) {
      const k = belief.at;
      for (let i = start[k]; i < start[k + 1]; i++) if (val[i] > seen[cell[i]]) seen[cell[i]] = val[i];
      belief.at++;
    }
    return true;
  }

  // ---- colours ----
  const STOPS = [[252, 253, 191], [252, 137, 97], [183, 55, 121], [81, 18, 124], [0, 0, 4]];
  const LUT = new Uint32Array(256);
  const rampCss = [];
  for (let i = 0; i < 256; i++) {
    const x = (i / 255) * (STOPS.length - 1), k = Math.min(STOPS.length - 2, Math.floor(x)), f = x - k;
    const c = [0, 1, 2].map((j) => Math.round(STOPS[k][j] + f * (STOPS[k + 1][j] - STOPS[k][j])));
    LUT[i] = (255 << 24) | (c[2] << 16) | (c[1] << 8) | c[0];
    rampCss.push("rgb(" + c.join(",") + ")");
  }
  let maxSeries = 1;
  for (let i = 0; i < A.max_age.length; i++) maxSeries = Math.max(maxSeries, A.max_age[i]);
  const SCALE = maxSeries;

  return { A, truth, truthTo, belief, beliefTo, LUT, rampCss, SCALE };
}
