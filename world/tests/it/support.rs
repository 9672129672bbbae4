//! Adversarial flights for the sensing tests (`sensing_bound.rs`,
//! `disc_exploits.rs`): path families, pilots that turn a path into
//! per-tick commands, and two referees flying the same commands in
//! lockstep: the real [`World`] under a sensing rule, and (one UAV) a
//! strict disc rule kept here for comparison only.
#![allow(dead_code)] // the strict disc and some paths serve one test module only

use surveil_world::geometry::dist_point_segment;
use surveil_world::messages::Command;
use surveil_world::motion::kinematic::Kinematic;
use surveil_world::motion::{Motion, MotionSpec};
use surveil_world::sensor::SensingRule;
use surveil_world::{AgeMap, CellId, Grid, Point, Pose, Tick, TimedPoint, World, WorldConfig};

/// How a path becomes commands.
#[derive(Clone, Debug)]
pub enum Pilot {
    /// A closed path flown at full speed: at tick `t` the target is the
    /// point `(t + 1)·V` along it, so every tick is one chord of length
    /// at most `V` (corners are cut).
    Arc { pts: Vec<Point>, cum: Vec<f64> },
    /// A closed path flown vertex by vertex: each vertex is commanded
    /// until reached (the kinematic UAV stops on it and hovers out the
    /// tick), so corners are flown exactly.
    Vertices { pts: Vec<Point>, k: usize },
    /// Arbitrary targets, each held for its number of ticks, cycled.
    Commands {
        list: Vec<(Point, u32)>,
        k: usize,
        held: u32,
    },
}

impl Pilot {
    pub fn arc(pts: Vec<Point>) -> Self {
        let mut cum = vec![0.0];
        for i in 0..pts.len() {
            let next = pts[(i + 1) % pts.len()];
            cum.push(cum[i] + pts[i].dist(next));
        }
        Pilot::Arc { pts, cum }
    }

    pub fn vertices(pts: Vec<Point>) -> Self {
        Pilot::Vertices { pts, k: 0 }
    }

    pub fn commands(list: Vec<(Point, u32)>) -> Self {
        Pilot::Commands {
            list,
            k: 0,
            held: 0,
        }
    }

    pub fn start(&self) -> Point {
        match self {
            Pilot::Arc { pts, .. } | Pilot::Vertices { pts, .. } => pts[0],
            Pilot::Commands { list, .. } => list[0].0,
        }
    }

    /// The target for tick `t`, the UAV being at `pos`, flying `v`.
    pub fn target(&mut self, t: Tick, pos: Point, v: f64) -> Point {
        match self {
            Pilot::Arc { pts, cum } => {
                let len = *cum.last().unwrap();
                let s = ((t + 1) as f64 * v) % len;
                let i = cum.partition_point(|&c| c <= s) - 1;
                let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
                let f = (s - cum[i]) / (cum[i + 1] - cum[i]).max(1e-300);
                Point::new(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y))
            }
            Pilot::Vertices { pts, k } => {
                // Reached up to rounding: a step of exactly V may land a
                // hair short, and commanding that hair would waste a tick.
                for _ in 0..pts.len() {
                    if pos.dist(pts[*k % pts.len()]) >= 1e-9 {
                        break;
                    }
                    *k += 1;
                }
                pts[*k % pts.len()]
            }
            Pilot::Commands { list, k, held } => {
                if *held >= list[*k % list.len()].1 {
                    *k += 1;
                    *held = 0;
                }
                *held += 1;
                list[*k % list.len()].0
            }
        }
    }
}

/// Along the row boundaries `y = (2j+1)·c` (each between rows `2j` and
/// `2j+1`), serpentine, from column centre to column centre; `wiggle`
/// zigzags across each boundary at every column by `±eps` (points
/// `c/4` either side of the column centre, above then below).
pub fn row_boundaries(g: &Grid, eps: Option<f64>) -> Vec<Point> {
    let c = g.cell;
    let mut pts = vec![];
    for (j, iy) in (1..g.ny).step_by(2).enumerate() {
        let y = iy as f64 * c;
        let mut line = vec![];
        for ix in 0..g.nx {
            let x = (ix as f64 + 0.5) * c;
            match eps {
                None => line.push(Point::new(x, y)),
                Some(e) => {
                    line.push(Point::new(x - c / 4.0, y + e));
                    line.push(Point::new(x + c / 4.0, y - e));
                }
            }
        }
        if j % 2 == 1 {
            line.reverse();
        }
        pts.extend(line);
    }
    pts
}

/// The wiggle amplitude at which every zigzag step is exactly `v` long
/// (so a kinematic UAV flies one step per tick): `√(v² − c²/4)/2`; it
/// needs `v > c/2`.
pub fn wiggle_for_speed(c: f64, v: f64) -> f64 {
    (v * v - c * c / 4.0).max(0.0).sqrt() / 2.0
}

/// 45° lines `y − x = (2j + ½)·c + offset`, midway between two diagonal
/// lines of centres, serpentine (up-right, then down-left), joined
/// through the area's border.
pub fn diagonals(g: &Grid, offset: f64) -> Vec<Point> {
    let c = g.cell;
    let (w, h) = (g.width(), g.height());
    let mut pts = vec![];
    let mut j = -(g.nx as i64) / 2 - 1;
    let mut up = true;
    loop {
        let d = (2 * j) as f64 * c + 0.5 * c + offset;
        j += 1;
        if d <= -w {
            continue;
        }
        if d >= h {
            break;
        }
        let lo = Point::new((-d).max(0.0), d.max(0.0));
        let hi = Point::new(w.min(h - d), h.min(w + d));
        if up {
            pts.extend([lo, hi]);
        } else {
            pts.extend([hi, lo]);
        }
        up = !up;
    }
    pts
}

/// A closed tour of every cell centre (a Hamiltonian cycle; `ny` even):
/// along row 0, serpentine over columns 1.. of the other rows, back
/// down column 0.
pub fn centre_tour(g: &Grid) -> Vec<Point> {
    assert!(g.ny.is_multiple_of(2) && g.nx >= 2);
    let mut cells: Vec<(u32, u32)> = (0..g.nx).map(|ix| (ix, 0)).collect();
    for iy in 1..g.ny {
        let mut row: Vec<u32> = (1..g.nx).collect();
        if iy % 2 == 1 {
            row.reverse();
        }
        cells.extend(row.into_iter().map(|ix| (ix, iy)));
    }
    cells.extend((1..g.ny).rev().map(|iy| (0, iy)));
    cells.into_iter().map(|(x, y)| g.centre_of(x, y)).collect()
}

/// A disc rule: cells whose centre lies within `r` of the tick's path,
/// strictly or with the old `1e-9` tolerance.
#[derive(Clone, Copy, Debug)]
pub struct Disc {
    pub r: f64,
    pub strict: bool,
}

impl Disc {
    fn covers(&self, d: f64) -> bool {
        if self.strict {
            d < self.r
        } else {
            d <= self.r + self.r * 1e-9 + 1e-12
        }
    }

    /// Cells within reach of the polyline (a single point: of it).
    fn cells(&self, g: &Grid, path: &[Point]) -> Vec<CellId> {
        let mut out: Vec<CellId> = (0..g.len() as CellId)
            .filter(|&c| {
                let p = g.centre(c);
                let d = match path {
                    [a] => p.dist(*a),
                    _ => path
                        .windows(2)
                        .map(|w| dist_point_segment(p, w[0], w[1]))
                        .fold(f64::INFINITY, f64::min),
                };
                self.covers(d)
            })
            .collect();
        out.dedup();
        out
    }
}

/// What one flight measured.
pub struct Flight {
    /// Worst age after the warm-up under the world's rule.
    pub worst: Tick,
    /// Each cell's own worst age after the warm-up under the world's
    /// rule, rebuilt from every UAV's credits exactly as the world
    /// measures (checked against the world's series every tick).
    pub cell_worst: Vec<Tick>,
    /// The same flight under the disc referee (one UAV only), measured
    /// as the swept rule measures (before the tick's sightings; the cells
    /// under the end at `t + 1`, the others at `t`); 0 without a referee.
    pub disc: Tick,
    /// The world's max-age series (index `i` is tick `i + 1`).
    pub series: Vec<Tick>,
    /// The disc referee's series (empty without one).
    pub disc_series: Vec<Tick>,
}

/// Flies `pilots` (one per UAV) for `ticks` at `v` per tick over `g`
/// through the real world under `rule`, and with one UAV and a `disc`,
/// in lockstep with the same commands, a kinematic UAV sensed by the disc;
/// checks after every tick that both are at the same place.
pub fn fly(
    rule: SensingRule,
    g: Grid,
    v: f64,
    mut pilots: Vec<Pilot>,
    disc: Option<Disc>,
    ticks: Tick,
    warmup: Tick,
) -> Flight {
    assert!(
        disc.is_none() || pilots.len() == 1,
        "the disc referee flies one UAV"
    );
    let starts: Vec<Pose> = pilots
        .iter()
        .map(|p| Pose {
            pos: g.clamp(p.start()),
            heading: 0.0,
        })
        .collect();
    let cfg = WorldConfig {
        grid: g,
        r_sensor: g.cell / 2.0,
        speed: v,
        sensing: rule,
        motion: MotionSpec::Kinematic,
        ticks,
        fleet: vec![],
        priorities: None,
        energy: None,
    };
    let mut world = World::new(cfg, &starts, AgeMap::for_grid(&g));
    let mut twin = Kinematic::new(starts[0], v);
    let mut truth = AgeMap::for_grid(&g);
    let mut disc_series = vec![];
    let mut last_seen: Vec<Tick> = vec![0; g.len()];
    let mut cell_worst: Vec<Tick> = vec![0; g.len()];
    let mut path: Vec<TimedPoint> = vec![];
    let uavs = pilots.len() as u32;
    while !world.finished() {
        let t = world.now();
        let commands: Vec<Command> = pilots
            .iter_mut()
            .zip(0..)
            .map(|(p, uav)| Command {
                t,
                uav,
                target: g.clamp(p.target(t, world.pose(uav).pos, v)),
                plan_hash: 0,
                land: false,
            })
            .collect();
        world.step(&commands);
        for u in 0..uavs {
            for &c in &world.credits(u).passed {
                last_seen[c as usize] = last_seen[c as usize].max(t);
            }
        }
        let ages = last_seen.iter().map(|&s| t + 1 - s);
        assert_eq!(ages.clone().max(), Some(world.series().max_age[t as usize]));
        if t >= warmup {
            for (w, a) in cell_worst.iter_mut().zip(ages) {
                *w = (*w).max(a);
            }
        }
        for u in 0..uavs {
            for &c in &world.credits(u).end {
                last_seen[c as usize] = last_seen[c as usize].max(t + 1);
            }
        }
        let Some(disc) = disc else { continue };
        path.clear();
        twin.advance(commands[0].target, &mut path);
        assert_eq!(
            twin.pose().pos,
            world.pose(0).pos,
            "the referees part at tick {t}"
        );
        disc_series.push(truth.max_age(t + 1));
        let pts: Vec<Point> = path.iter().map(|p| p.pos).collect();
        let end = disc.cells(&g, &pts[pts.len() - 1..]);
        for c in disc.cells(&g, &pts) {
            truth.see(c, if end.contains(&c) { t + 1 } else { t });
        }
    }
    let series = world.series().max_age.clone();
    let disc_worst = disc_series
        .get(warmup as usize..)
        .and_then(|s| s.iter().copied().max())
        .unwrap_or(0);
    Flight {
        worst: world.series().summarise(warmup).worst_age,
        cell_worst,
        disc: disc_worst,
        series,
        disc_series,
    }
}
