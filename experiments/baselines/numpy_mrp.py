#!/usr/bin/env python3
"""A straightforward numpy implementation of surveil's model, the baseline
`surveil bench --numpy` times beside the Rust one.

The same model, written the plain way: numpy arrays over the cells for the
value of every cell, a Python loop over ticks and UAVs for the rest.

- Grid: `side x side` square cells of side `cell`, row-major ids, centres at
  `((ix + 0.5) cell, (iy + 0.5) cell)`; ages are whole ticks from last-seen
  ticks, the max age of tick t+1 taken after the credits counted for t and
  before those falling on t+1 (world/src/metrics.rs).
- Sensing: the dwell rule of world/src/sensor.rs, as written there: a cell
  is credited after c/V ticks inside its square in one visit (relative
  slack 1e-9), the path cut at every grid line, the instant of a credit
  counting for the tick it falls in; each UAV is told of the cell whose
  credit is already certain (DwellSensor::committed).
- Motion: kinematic (world/src/motion/kinematic.rs), V per tick straight
  toward the commanded point, stopping on it.
- Agents: each with its own map, its own sightings at once and its peers'
  (with their poses) one tick late, in the lockstep order of
  coordinator/src/runtime/inline.rs.
- Decisions: MRP, V_j = max(T_j + w0 d_ij + w1 min_k d_kj, 0) (just the
  target policy with one UAV), flying toward the best cell's centre.

Where it simplifies: the tie-break. surveil offers cells one by one in id
order (agents/src/decide.rs, Best::offer: values within a relative 1e-9
tie, then the least heading change within 1e-12, then the lowest id); here
the ties are the cells within 1e-9 of the maximum, and among them the least
heading change, then the lowest id. The two differ only when near-ties
chain (cells spaced by less than the tolerance over more than its width),
which the bench's identical max-age series show did not happen.

Input: one JSON object on stdin (side, cell, speed, ticks, w0, w1, starts =
[[x, y, heading], ...]). Output: one JSON object on stdout: the wall time
of the tick loop in seconds, its CPU time, and the max age of every
tick.
"""

import json
import math
import sys
import time

import numpy as np

SLACK = 1e-9
TIE = 1e-9
TURN_TIE = 1e-12


class Grid:
    def __init__(self, side, cell):
        self.n = side
        self.cell = cell
        self.size = side * cell
        idx = np.arange(side * side)
        self.cx = ((idx % side).astype(np.float64) + 0.5) * cell
        self.cy = ((idx // side).astype(np.float64) + 0.5) * cell

    def square_at(self, x, y):
        if not (0.0 <= x <= self.size and 0.0 <= y <= self.size):
            return None
        ix = min(int(max(math.floor(x / self.cell), 0.0)), self.n - 1)
        iy = min(int(max(math.floor(y / self.cell), 0.0)), self.n - 1)
        return iy * self.n + ix


def crossings(x0, x1, cell, n, out):
    if x0 == x1:
        return
    lo, hi = min(x0, x1), max(x0, x1)
    i = max(math.ceil(lo / cell), 0.0)
    last = min(math.floor(hi / cell), float(n))
    while i <= last:
        s = (i * cell - x0) / (x1 - x0)
        if 0.0 < s < 1.0:
            out.append(s)
        i += 1.0


class Sensor:
    """DwellSensor of world/src/sensor.rs."""

    def __init__(self, grid, speed, x, y):
        self.need = grid.cell / speed
        self.cell = grid.square_at(x, y)
        self.since = 0.0

    def committed(self, g, x, y):
        c = self.cell
        if c is None or g.square_at(x, y) != c:
            return None
        x0, y0 = (c % g.n) * g.cell, (c // g.n) * g.cell
        edge = max(min(x - x0, x0 + g.cell - x, y - y0, y0 + g.cell - y), 0.0)
        leaving = edge / g.cell * self.need
        return c if -self.since + leaving >= self.need * (1.0 - SLACK) else None

    def sense(self, g, path):
        end, passed = [], []
        for (a_at, ax, ay), (b_at, bx, by) in zip(path, path[1:]):
            if b_at <= a_at:
                continue
            br = [0.0]
            crossings(ax, bx, g.cell, g.n, br)
            crossings(ay, by, g.cell, g.n, br)
            br.append(1.0)
            br.sort()

            def at(s):
                return a_at if s == 0.0 else b_at if s == 1.0 else a_at + s * (b_at - a_at)

            for s0, s1 in zip(br, br[1:]):
                if s1 > s0:
                    m = 0.5 * (s0 + s1)
                    self.dwell(g.square_at(ax + m * (bx - ax), ay + m * (by - ay)), at(s0), at(s1), end, passed)
        self.since -= 1.0
        return sorted(set(end)), sorted(set(passed))

    def dwell(self, cell, t0, t1, end, passed):
        if cell != self.cell:
            self.cell, self.since = cell, t0
        if cell is None:
            return
        while t1 - self.since >= self.need * (1.0 - SLACK):
            t = min(self.since + self.need, t1)
            (end if t >= 1.0 else passed).append(cell)
            self.since = t


def advance(pose, target, speed):
    """Kinematic::advance: the new pose and the timed path of the tick."""
    x, y, h = pose
    tx, ty = target
    d = float(np.hypot(x - tx, y - ty))
    if d == 0.0:
        return pose, [(0.0, x, y), (1.0, x, y)]
    h = math.atan2(ty - y, tx - x)
    if d < speed:
        return (tx, ty, h), [(0.0, x, y), (d / speed, tx, ty), (1.0, tx, ty)]
    if d == speed:
        return (tx, ty, h), [(0.0, x, y), (1.0, tx, ty)]
    k = speed / d
    nx, ny = x + k * (tx - x), y + k * (ty - y)
    return (nx, ny, h), [(0.0, x, y), (1.0, nx, ny)]


def wrap(a):
    r = np.fmod(a, 2.0 * math.pi)
    r = np.where(r < 0.0, r + 2.0 * math.pi, r)
    return np.where(r > math.pi, r - 2.0 * math.pi, r)


def decide(g, seen, now, pose, peers, w0, w1):
    """MRP: the centre of the best cell."""
    x, y, h = pose
    value = (now - seen).astype(np.float64) + w0 * np.hypot(x - g.cx, y - g.cy)
    if peers:
        px = np.array([p[0] for p in peers])[:, None]
        py = np.array([p[1] for p in peers])[:, None]
        near = np.sqrt(((px - g.cx) ** 2 + (py - g.cy) ** 2).min(axis=0))
        value = value + w1 * near
    value = np.maximum(value, 0.0)
    top = value.max()
    ties = np.flatnonzero(value >= top - TIE * max(abs(top), 1.0))
    dx, dy = g.cx[ties] - x, g.cy[ties] - y
    turn = np.abs(wrap(np.arctan2(dy, dx) - h))
    turn = np.where(dx * dx + dy * dy < 1e-18, math.pi + 1.0, turn)
    best = ties[np.flatnonzero(turn <= turn.min() + TURN_TIE)[0]]
    return g.cx[best], g.cy[best]


def simulate(cfg):
    g = Grid(cfg["side"], cfg["cell"])
    speed, ticks, w0, w1 = cfg["speed"], cfg["ticks"], cfg["w0"], cfg["w1"]
    poses = [tuple(s) for s in cfg["starts"]]
    n = len(poses)
    truth = np.zeros(g.n * g.n, dtype=np.int64)
    maps = [np.zeros(g.n * g.n, dtype=np.int64) for _ in range(n)]
    sensors = [Sensor(g, speed, p[0], p[1]) for p in poses]
    targets = [(p[0], p[1]) for p in poses]
    sweeps = [([s.cell] if s.cell is not None else [], []) for s in sensors]
    for end, _ in sweeps:
        for c in end:
            truth[c] = max(truth[c], 0)
    heard = [dict() for _ in range(n)]  # peer -> (x, y)
    inbox = []  # (t, from, x, y, seen, passed)
    max_age = []
    for now in range(ticks):
        outbox = []
        for u in range(n):
            x, y, h = poses[u]
            end, passed = sweeps[u]
            seen = list(end)
            c = sensors[u].committed(g, x, y)
            if c is not None and c not in seen:
                seen = sorted(seen + [c])
            m = maps[u]
            for t, frm, px, py, s_seen, s_passed in inbox:
                if frm == u:
                    continue
                for c in s_passed:
                    m[c] = max(m[c], t - 1)
                for c in s_seen:
                    m[c] = max(m[c], t)
                heard[u][frm] = (px, py)
            for c in passed:
                m[c] = max(m[c], now - 1)
            for c in seen:
                m[c] = max(m[c], now)
            peers = [heard[u][k] for k in sorted(heard[u]) if k != u]
            tx, ty = decide(g, m, now, poses[u], peers, w0, w1)
            targets[u] = (min(max(tx, 0.0), g.size), min(max(ty, 0.0), g.size))
            outbox.append((now, u, x, y, seen, list(passed)))
        for u in range(n):
            poses[u], path = advance(poses[u], targets[u], speed)
            sweeps[u] = sensors[u].sense(g, path)
        for _, passed in sweeps:
            for c in passed:
                truth[c] = max(truth[c], now)
        max_age.append(int(now + 1 - truth.min()))
        for end, _ in sweeps:
            for c in end:
                truth[c] = max(truth[c], now + 1)
        inbox = outbox
    return max_age


def main():
    cfg = json.load(sys.stdin)
    start, cpu = time.perf_counter(), time.process_time()
    max_age = simulate(cfg)
    seconds = time.perf_counter() - start
    cpu_seconds = time.process_time() - cpu
    json.dump({"seconds": seconds, "cpu_seconds": cpu_seconds, "max_age": max_age}, sys.stdout)


if __name__ == "__main__":
    main()
