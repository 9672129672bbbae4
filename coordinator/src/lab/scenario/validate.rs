//! What a scenario's values may be. Each spec checks itself where it is
//! defined (`MotionSpec::check`, `PolicySpec::check`, ...); this file calls
//! those checks with the path of the table they sit in, adds the rules that
//! span tables, and caps every size that would overflow or allocate
//! absurdly before a run starts. The memory a run needs is checked against
//! the machine when it starts ([`crate::lab::limits`]), since it depends on the
//! run mode and the thread count.

use super::{AgesKind, Scenario, StartKind};
use surveil_world::check::{Checked, FieldError, in_range, int_in, num, positive};
use surveil_world::failure::FailurePlan;

/// Longest run: 100 million ticks. The per-tick series of one trial then
/// takes 1.6 GB; longer runs are a mistake more often than a study.
pub const MAX_TICKS: i64 = 100_000_000;
/// Most trials of one scenario.
pub const MAX_TRIALS: u32 = 1_000_000;
/// Largest grid: 100 million cells (cell ids are 32-bit; memory is checked
/// separately).
pub const MAX_CELLS: u64 = 100_000_000;
/// Largest swarm. Beyond this the per-tick peer fan-out, not the map,
/// becomes the limit.
pub const MAX_UAVS: u32 = 100_000;
/// Largest size of the area, in its length unit.
pub const MAX_LENGTH: f64 = 1e9;
/// Speed, in cells per tick: from a thousandth of a cell (a run would need
/// a thousand ticks to cross one) to a thousand cells per tick.
pub const SPEED_CELLS: (f64, f64) = (1e-3, 1e3);
/// How far an area may be from a whole number of cells, as a fraction of
/// one cell, before it is an error rather than rounding.
pub const WHOLE_CELLS_TOL: f64 = 1e-6;
/// Longest a variant name may be (it is part of file names).
pub const MAX_NAME: usize = 64;

impl Scenario {
    /// Checks every value of the scenario; the first bad one is returned
    /// with its full dotted path.
    pub fn check(&self) -> Checked {
        self.check_sizes()?;
        self.check_area()?;
        self.check_uavs()?;
        self.check_fleet()?;
        self.check_policies()?;
        self.sensing.check().map_err(|e| e.within("sensing"))?;
        if let Some(p) = &self.priorities {
            p.check(&self.grid()).map_err(|e| e.within("priorities"))?;
        }
        self.runtime.check().map_err(|e| e.within("runtime"))?;
        if let Some(t) = &self.trace {
            t.check(self.uav.count).map_err(|e| e.within("trace"))?;
        }
        self.comms
            .check(self.uav.count as usize, self.ticks)
            .map_err(|e| e.within("comms"))?;
        self.check_failures()?;
        self.check_energy()
    }

    fn check_sizes(&self) -> Checked {
        int_in("ticks", self.ticks, 1, MAX_TICKS)?;
        if self.warmup < 0 || self.warmup >= self.ticks {
            return Err(FieldError::new(
                "warmup",
                self.warmup,
                format!(
                    "must be a whole number from 0 to {} (less than ticks)",
                    self.ticks - 1
                ),
            ));
        }
        int_in("trials", self.trials, 1, MAX_TRIALS)?;
        match (self.ages.initial, self.ages.max) {
            // An age map stores last-seen ticks as `u32` counted from
            // `-ages.max` (`surveil_world::age_map`): the oldest initial age
            // plus the run must fit.
            (AgesKind::Random, Some(max)) => {
                int_in("ages.max", max, 0, u32::MAX as i64 - self.ticks)
            }
            (AgesKind::Random, None) => Err(FieldError::new(
                "ages.max",
                "missing",
                "initial = \"random\" needs max, the largest initial age",
            )),
            (AgesKind::Zero, Some(max)) => Err(FieldError::new(
                "ages.max",
                max,
                "applies only with initial = \"random\"",
            )),
            (AgesKind::Zero, None) => Ok(()),
        }
    }

    fn check_area(&self) -> Checked {
        let a = &self.area;
        positive("area.width", a.width, MAX_LENGTH, "")?;
        positive("area.height", a.height, MAX_LENGTH, "")?;
        positive("area.r_sensor", a.r_sensor, MAX_LENGTH, "")?;
        if let Some(c) = a.cell {
            positive("area.cell", c, MAX_LENGTH, "")?;
            if (c - 2.0 * a.r_sensor).abs() > 1e-9 * c {
                return Err(FieldError::new(
                    "area.cell",
                    num(c),
                    format!(
                        "must equal 2·r_sensor = {} (a cell is one sensor footprint); give one of them",
                        num(2.0 * a.r_sensor)
                    ),
                ));
            }
        }
        let c = self.cell_side();
        let field = if a.cell.is_some() {
            "area.cell"
        } else {
            "area.r_sensor"
        };
        let mut cells = 1u64;
        for (axis, len) in [("width", a.width), ("height", a.height)] {
            let k = len / c;
            let whole = k.round();
            if whole < 1.0 {
                return Err(FieldError::new(
                    field,
                    num(if a.cell.is_some() { c } else { a.r_sensor }),
                    format!(
                        "gives cells of {}, wider than the area's {axis} {}",
                        num(c),
                        num(len)
                    ),
                ));
            }
            if (k - whole).abs() > WHOLE_CELLS_TOL {
                return Err(FieldError::new(
                    format!("area.{axis}"),
                    num(len),
                    format!(
                        "is not a whole number of cells of {} ({k:.4} cells; the cell side is 2·r_sensor)",
                        num(c)
                    ),
                ));
            }
            cells = cells.saturating_mul(whole.min(u64::MAX as f64) as u64);
        }
        if cells > MAX_CELLS {
            return Err(FieldError::new(
                field,
                num(if a.cell.is_some() { c } else { a.r_sensor }),
                format!("gives {cells} cells, more than the limit of {MAX_CELLS}"),
            ));
        }
        Ok(())
    }

    fn check_uavs(&self) -> Checked {
        let u = &self.uav;
        let cells = self.grid().len() as u64;
        int_in("uav.count", u.count, 1, MAX_UAVS)?;
        if u.count as u64 > cells {
            return Err(FieldError::new(
                "uav.count",
                u.count,
                format!("must not exceed the {cells} cells"),
            ));
        }
        self.check_speed("uav.speed", u.speed)?;
        match (u.start, u.positions.is_empty()) {
            (StartKind::Explicit, _) => {
                if u.positions.len() != u.count as usize {
                    return Err(FieldError::new(
                        "uav.positions",
                        format!("{} positions", u.positions.len()),
                        format!(
                            "start = \"explicit\" needs one [x, y] per UAV ({})",
                            u.count
                        ),
                    ));
                }
                for (i, p) in u.positions.iter().enumerate() {
                    let field = format!("uav.positions[{i}]");
                    if p.len() != 2 {
                        return Err(FieldError::new(
                            field,
                            format!("{p:?}"),
                            "must be one [x, y] pair",
                        ));
                    }
                    in_range(&field, p[0], 0.0, self.area.width, "(x inside the area)")?;
                    in_range(&field, p[1], 0.0, self.area.height, "(y inside the area)")?;
                }
                Ok(())
            }
            (_, false) => Err(FieldError::new(
                "uav.positions",
                format!("{} positions", u.positions.len()),
                "needs start = \"explicit\"",
            )),
            (_, true) => Ok(()),
        }
    }

    fn check_speed(&self, field: &str, speed: f64) -> Checked {
        let c = self.cell_side();
        let (lo, hi) = SPEED_CELLS;
        if !(speed.is_finite() && speed >= lo * c && speed <= hi * c) {
            return Err(FieldError::new(
                field,
                num(speed),
                format!(
                    "must be from {lo} to {hi} cells per tick ({} to {} here)",
                    num(lo * c),
                    num(hi * c)
                ),
            ));
        }
        Ok(())
    }

    /// `[[uav.fleet]]`: counts of at least 1 adding up to `uav.count`,
    /// speeds as `uav.speed`, the one sensor size of the grid, motion
    /// models valid at the group's speed (and the variants' models too).
    fn check_fleet(&self) -> Checked {
        let u = &self.uav;
        if u.fleet.is_empty() {
            return Ok(());
        }
        for (i, g) in u.fleet.iter().enumerate() {
            let at = format!("uav.fleet[{i}]");
            int_in(&format!("{at}.count"), g.count, 1, MAX_UAVS)?;
            let speed = g.speed.unwrap_or(u.speed);
            if let Some(v) = g.speed {
                self.check_speed(&format!("{at}.speed"), v)?;
            }
            if let Some(r) = g.r_sensor
                && (r.is_nan() || (r - self.area.r_sensor).abs() > 1e-9 * self.area.r_sensor)
            {
                return Err(FieldError::new(
                    format!("{at}.r_sensor"),
                    num(r),
                    format!(
                        "must equal area.r_sensor = {}: the grid has one cell size, one sensor footprint per cell (per-UAV footprints are not supported)",
                        num(self.area.r_sensor)
                    ),
                ));
            }
            match &g.motion {
                Some(m) => m
                    .check(speed)
                    .map_err(|e| e.within(&format!("{at}.motion")))?,
                None => {
                    self.motion.check(speed).map_err(|e| e.within("motion"))?;
                    for (k, v) in self.variants.iter().enumerate() {
                        if let Some(m) = &v.motion {
                            m.check(speed)
                                .map_err(|e| e.within(&format!("variants[{k}].motion")))?;
                        }
                    }
                }
            }
        }
        let sum: u64 = u.fleet.iter().map(|g| u64::from(g.count)).sum();
        if sum != u64::from(u.count) {
            let counts: Vec<String> = u.fleet.iter().map(|g| g.count.to_string()).collect();
            return Err(FieldError::new(
                "uav.fleet",
                format!("counts {} = {sum}", counts.join(" + ")),
                format!(
                    "must add up to uav.count = {} (UAV ids go to the groups in order)",
                    u.count
                ),
            ));
        }
        Ok(())
    }

    fn check_policies(&self) -> Checked {
        match (&self.policy, self.variants.is_empty()) {
            (None, true) => {
                return Err(FieldError::new(
                    "policy",
                    "missing",
                    "give [policy] or at least one [[variants]]",
                ));
            }
            (Some(_), false) => {
                return Err(FieldError::new(
                    "policy",
                    "given",
                    "give either [policy] or [[variants]], not both",
                ));
            }
            _ => {}
        }
        let uavs = self.uav.count as usize;
        let speed = self.uav.speed;
        self.motion.check(speed).map_err(|e| e.within("motion"))?;
        let radius = |m: &surveil_world::motion::MotionSpec| m.turn_radius(speed);
        if let Some(p) = &self.policy {
            p.check()
                .and_then(|_| p.check_for(uavs))
                .map_err(|e| e.within("policy"))?;
            p.check_motion(radius(&self.motion))
                .map_err(|e| e.within("motion"))?;
            self.check_group_motions(p)?;
        }
        let mut names: Vec<String> = vec![];
        for (i, v) in self.variants.iter().enumerate() {
            let at = format!("variants[{i}]");
            v.policy
                .check()
                .and_then(|_| v.policy.check_for(uavs))
                .map_err(|e| e.within(&format!("{at}.policy")))?;
            if let Some(m) = &v.motion {
                m.check(speed)
                    .map_err(|e| e.within(&format!("{at}.motion")))?;
            }
            let (motion, table) = match &v.motion {
                Some(m) => (m, format!("{at}.motion")),
                None => (&self.motion, "motion".to_owned()),
            };
            v.policy
                .check_motion(radius(motion))
                .map_err(|e| e.within(&table))?;
            self.check_group_motions(&v.policy)?;
            let name = v.name.clone().unwrap_or_else(|| v.policy.label());
            check_name(&name).map_err(|e| e.within(&format!("{at}.name")))?;
            if names.contains(&name) {
                return Err(FieldError::new(
                    format!("{at}.name"),
                    format!("{name:?}"),
                    "is used by an earlier variant",
                ));
            }
            names.push(name);
        }
        Ok(())
    }

    /// A policy that needs a vehicle turning on the spot (`cyclic`) must
    /// get one from every fleet group with its own motion model.
    fn check_group_motions(&self, p: &surveil_agents::PolicySpec) -> Checked {
        for (i, g) in self.uav.fleet.iter().enumerate() {
            if let Some(m) = &g.motion {
                let speed = g.speed.unwrap_or(self.uav.speed);
                p.check_motion(m.turn_radius(speed))
                    .map_err(|e| e.within(&format!("uav.fleet[{i}].motion")))?;
            }
        }
        Ok(())
    }

    fn check_failures(&self) -> Checked {
        for (i, f) in self.failures.iter().enumerate() {
            let at = format!("failures[{i}]");
            int_in(&format!("{at}.uav"), f.uav, 0, self.uav.count - 1)?;
            int_in(&format!("{at}.tick"), f.tick, 1, self.ticks - 1)?;
        }
        FailurePlan::new(&self.failures, self.uav.count as usize).map_err(|e| {
            FieldError::new(
                "failures",
                format!("{} entries", self.failures.len()),
                e.to_string(),
            )
        })?;
        Ok(())
    }
}

/// A variant name is a file-name component under `--out` and a CSV column
/// prefix: letters, digits, `-`, `_` and `.`, not starting with `.`, at
/// most [`MAX_NAME`] characters.
pub fn check_name(name: &str) -> Checked {
    let ok = !name.is_empty()
        && name.len() <= MAX_NAME
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
    if ok {
        return Ok(());
    }
    Err(FieldError::new(
        "",
        format!("{name:?}"),
        format!("must be 1 to {MAX_NAME} letters, digits, '-', '_' or '.', not starting with '.'"),
    ))
}
