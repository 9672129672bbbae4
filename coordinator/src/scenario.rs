//! Scenario files: what a user writes to describe a run, and how it is
//! checked and resolved into one [`TrialSetup`] per (variant, trial).
//!
//! A scenario is TOML. Every table rejects unknown fields, and every value
//! is range-checked here, so a mistake is reported as one line naming the
//! file, the field and the value rather than surfacing as a panic or a
//! silently odd result. See `experiments/*.toml` for examples.

use crate::run::TrialSetup;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use surveil_agents::{AgentConfig, PolicySpec};
use surveil_world::motion::MotionSpec;
use surveil_world::rng::{Purpose, below, stream, uniform};
use surveil_world::{AgeMap, Grid, Point, Pose, WorldConfig};

/// Why a scenario could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioLoadError {
    /// The file could not be read.
    #[error("{path}: cannot read")]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The file is not valid TOML or does not match the scenario schema
    /// (unknown field, wrong type, missing field).
    #[error("{path}:{line}:{column}: field `{field}`: {message}")]
    Parse {
        path: PathBuf,
        line: usize,
        column: usize,
        field: String,
        message: String,
    },
    /// A field has a value outside its allowed range.
    #[error("{path}: field `{field}` = {value}: {reason}")]
    Invalid {
        path: PathBuf,
        field: String,
        value: String,
        reason: String,
    },
}

/// Starting positions of the UAVs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum StartKind {
    /// Each UAV at the centre of a uniformly random cell, with a uniformly
    /// random heading: the paper's "random location", on a cell centre so
    /// that with `V` = one cell per tick a UAV flies "from one cell center
    /// to the next one" (paper footnote 14).
    #[default]
    Random,
    /// Uniformly random points of the area (not snapped to centres).
    RandomPoint,
    /// All UAVs at the centre of the lower-left cell, heading +x (Fig. 7).
    Corner,
    /// The positions listed in `uav.positions`, heading +x.
    Explicit,
}

/// Initial ages of the cells.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum AgesKind {
    /// Every cell age 0 at tick 0 (the paper's setting).
    #[default]
    Zero,
    /// Every cell a uniformly random whole age in `0..=max`.
    Random,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Area {
    /// Width of the target area (length units; the paper normalises to 1).
    #[serde(default = "one")]
    pub width: f64,
    #[serde(default = "one")]
    pub height: f64,
    /// Sensor footprint radius; the cell side is `2·r_sensor` unless `cell` is given.
    pub r_sensor: f64,
    /// Cell side; default `2·r_sensor` (a cell is one footprint).
    #[serde(default)]
    pub cell: Option<f64>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Uav {
    pub count: u32,
    /// Speed, length units per tick.
    pub speed: f64,
    #[serde(default)]
    pub start: StartKind,
    /// With `start = "explicit"`: one `[x, y]` per UAV.
    #[serde(default)]
    pub positions: Vec<[f64; 2]>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Ages {
    #[serde(default)]
    pub initial: AgesKind,
    /// Largest initial age with `initial = "random"`.
    #[serde(default)]
    pub max: i64,
}

/// One policy (and optionally motion model) compared on the same starts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Variant {
    /// Name in the results; default: the policy's name.
    #[serde(default)]
    pub name: Option<String>,
    pub policy: PolicySpec,
    #[serde(default)]
    pub motion: Option<MotionSpec>,
    /// A weights file written by `surveil tune` (path relative to the
    /// scenario file) whose weights replace the policy's own.
    #[serde(default)]
    pub weights: Option<String>,
}

/// A scenario file as written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    #[serde(default)]
    pub name: Option<String>,
    #[serde(default)]
    pub description: Option<String>,
    /// Master seed: every random draw of a run derives from it.
    #[serde(default = "one_u64")]
    pub seed: u64,
    /// Independent trials (different starts), run in parallel.
    #[serde(default = "one_u32")]
    pub trials: u32,
    /// Ticks per trial.
    pub ticks: i64,
    /// Ticks at the start excluded from the worst-age window, so the
    /// transient from the initial ages does not count as steady state.
    #[serde(default)]
    pub warmup: i64,
    pub area: Area,
    pub uav: Uav,
    #[serde(default)]
    pub ages: Ages,
    #[serde(default)]
    pub motion: MotionSpec,
    /// The policy when there are no `[[variants]]`.
    #[serde(default)]
    pub policy: Option<PolicySpec>,
    #[serde(default)]
    pub variants: Vec<Variant>,
    /// `[runtime]`: deadlines of the concurrent run modes.
    #[serde(default)]
    pub runtime: crate::run::RuntimeSpec,
    /// `[[failures]]`: planned UAV failures.
    #[serde(default)]
    pub failures: Vec<surveil_world::failure::FailureSpec>,
}

fn one() -> f64 {
    1.0
}
fn one_u64() -> u64 {
    1
}
fn one_u32() -> u32 {
    1
}

/// A variant resolved: its name, policy and motion model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ResolvedVariant {
    pub name: String,
    pub policy: PolicySpec,
    pub motion: MotionSpec,
}

impl Scenario {
    /// Reads and checks a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioLoadError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioLoadError::Read {
            path: path.to_owned(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses and checks scenario text; `path` names it in errors, and
    /// weights files are read relative to its folder.
    pub fn parse(text: &str, path: &Path) -> Result<Self, ScenarioLoadError> {
        let dir = path.parent().map(Path::to_owned).unwrap_or_default();
        Self::parse_with(text, path, &|name| {
            std::fs::read_to_string(dir.join(name)).map_err(|e| e.to_string())
        })
    }

    /// As [`Scenario::parse`], reading weights files through `read`
    /// (the shipped experiments read theirs from the binary).
    pub fn parse_with(
        text: &str,
        path: &Path,
        read: &dyn Fn(&str) -> Result<String, String>,
    ) -> Result<Self, ScenarioLoadError> {
        let mut sc = Self::parse_unresolved(text, path)?;
        sc.resolve_weights(path, read)?;
        Ok(sc)
    }

    fn resolve_weights(
        &mut self,
        path: &Path,
        read: &dyn Fn(&str) -> Result<String, String>,
    ) -> Result<(), ScenarioLoadError> {
        for (i, v) in self.variants.iter_mut().enumerate() {
            let Some(file) = v.weights.clone() else {
                continue;
            };
            let bad = |reason: String| ScenarioLoadError::Invalid {
                path: path.to_owned(),
                field: format!("variants[{i}].weights"),
                value: format!("{file:?}"),
                reason,
            };
            let text = read(&file).map_err(|e| bad(format!("cannot read: {e}")))?;
            let w: crate::weights::WeightsFile = toml::from_str(&text)
                .map_err(|e| bad(e.message().split_whitespace().collect::<Vec<_>>().join(" ")))?;
            v.policy = w.apply(&v.policy).map_err(bad)?;
            if let Some(extra) = v
                .policy
                .mrp_per_uav_len()
                .filter(|&n| n != self.uav.count as usize)
            {
                return Err(bad(format!(
                    "holds {extra} per-UAV pairs for {} UAVs",
                    self.uav.count
                )));
            }
        }
        Ok(())
    }

    /// Parses and checks scenario text but leaves `weights` references
    /// unread (each variant keeps its own weights).
    pub fn parse_without_weights(text: &str, path: &Path) -> Result<Self, ScenarioLoadError> {
        Self::parse_unresolved(text, path)
    }

    fn parse_unresolved(text: &str, path: &Path) -> Result<Self, ScenarioLoadError> {
        let sc: Scenario = toml::from_str(text).map_err(|e| {
            let offset = e.span().map_or(0, |s| s.start);
            let (line, column) = line_col(text, offset);
            let message = e.message().split_whitespace().collect::<Vec<_>>().join(" ");
            let field = field_at(text, offset);
            ScenarioLoadError::Parse {
                path: path.to_owned(),
                line,
                column,
                field,
                message,
            }
        })?;
        sc.validate(path)?;
        Ok(sc)
    }

    fn validate(&self, path: &Path) -> Result<(), ScenarioLoadError> {
        let bad = |field: &str, value: String, reason: &str| {
            Err(ScenarioLoadError::Invalid {
                path: path.to_owned(),
                field: field.into(),
                value,
                reason: reason.into(),
            })
        };
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !positive(self.area.width) {
            return bad(
                "area.width",
                self.area.width.to_string(),
                "must be a positive number",
            );
        }
        if !positive(self.area.height) {
            return bad(
                "area.height",
                self.area.height.to_string(),
                "must be a positive number",
            );
        }
        if !positive(self.area.r_sensor) {
            return bad(
                "area.r_sensor",
                self.area.r_sensor.to_string(),
                "must be a positive number",
            );
        }
        if let Some(c) = self.area.cell
            && !positive(c)
        {
            return bad("area.cell", c.to_string(), "must be a positive number");
        }
        let (nx, ny) = self.grid_dims();
        if nx == 0 || ny == 0 {
            return bad(
                "area.cell",
                self.cell_side().to_string(),
                &format!(
                    "gives zero cells across an area of {} × {}",
                    self.area.width, self.area.height
                ),
            );
        }
        if nx as u64 * ny as u64 > 50_000_000 {
            return bad(
                "area.cell",
                self.cell_side().to_string(),
                "gives more than 50 million cells",
            );
        }
        if !positive(self.uav.speed) {
            return bad(
                "uav.speed",
                self.uav.speed.to_string(),
                "must be a positive number",
            );
        }
        if self.uav.count == 0 {
            return bad("uav.count", "0".into(), "needs at least one UAV");
        }
        if self.uav.count as u64 > nx as u64 * ny as u64 {
            return bad(
                "uav.count",
                self.uav.count.to_string(),
                &format!("more UAVs than the {} cells", nx as u64 * ny as u64),
            );
        }
        if self.uav.start == StartKind::Explicit {
            if self.uav.positions.len() != self.uav.count as usize {
                return bad(
                    "uav.positions",
                    format!("{} positions", self.uav.positions.len()),
                    &format!(
                        "start = \"explicit\" needs one [x, y] per UAV ({})",
                        self.uav.count
                    ),
                );
            }
            for (i, p) in self.uav.positions.iter().enumerate() {
                let inside = (0.0..=self.area.width).contains(&p[0])
                    && (0.0..=self.area.height).contains(&p[1]);
                if !inside {
                    return bad(
                        &format!("uav.positions[{i}]"),
                        format!("{p:?}"),
                        "lies outside the area",
                    );
                }
            }
        } else if !self.uav.positions.is_empty() {
            return bad(
                "uav.positions",
                format!("{} positions", self.uav.positions.len()),
                "needs start = \"explicit\"",
            );
        }
        if self.ticks <= 0 {
            return bad("ticks", self.ticks.to_string(), "must be at least 1");
        }
        if self.warmup < 0 || self.warmup >= self.ticks {
            return bad(
                "warmup",
                self.warmup.to_string(),
                &format!("must be in 0..{} (ticks)", self.ticks),
            );
        }
        if self.trials == 0 {
            return bad("trials", "0".into(), "must be at least 1");
        }
        if self.ages.max < 0 {
            return bad(
                "ages.max",
                self.ages.max.to_string(),
                "must not be negative",
            );
        }
        match (&self.policy, self.variants.is_empty()) {
            (None, true) => {
                return bad(
                    "policy",
                    "missing".into(),
                    "give [policy] or at least one [[variants]]",
                );
            }
            (Some(_), false) => {
                return bad(
                    "policy",
                    "given".into(),
                    "give either [policy] or [[variants]], not both",
                );
            }
            _ => {}
        }
        check_motion("motion", &self.motion).or_else(|(f, v, r)| bad(&f, v, &r))?;
        for (i, v) in self.variants.iter().enumerate() {
            if let Some(m) = &v.motion {
                check_motion(&format!("variants[{i}].motion"), m)
                    .or_else(|(f, v, r)| bad(&f, v, &r))?;
            }
        }
        if let Err(e) =
            surveil_world::failure::FailurePlan::new(&self.failures, self.uav.count as usize)
        {
            return bad(
                "failures",
                format!("{} entries", self.failures.len()),
                &e.to_string(),
            );
        }
        if let Some(f) = self.failures.iter().find(|f| f.tick >= self.ticks) {
            return bad(
                "failures.tick",
                f.tick.to_string(),
                &format!("is not before the end of the run ({} ticks)", self.ticks),
            );
        }
        let names: Vec<String> = self.variants().into_iter().map(|v| v.name).collect();
        for (i, n) in names.iter().enumerate() {
            if names[..i].contains(n) {
                return bad(
                    &format!("variants[{i}].name"),
                    format!("{n:?}"),
                    "is used by an earlier variant",
                );
            }
        }
        Ok(())
    }

    /// Cell side: `area.cell`, or `2·r_sensor`.
    pub fn cell_side(&self) -> f64 {
        self.area.cell.unwrap_or(2.0 * self.area.r_sensor)
    }

    /// Cells across and up. An area that is not a whole number of cells is
    /// rounded to the nearest whole number (within 1e-6 of a cell), so
    /// 134.25 m at 5.38 m per cell gives 25 cells, as the paper intends.
    pub fn grid_dims(&self) -> (u32, u32) {
        let c = self.cell_side();
        let n = |len: f64| {
            let k = len / c;
            if k > u32::MAX as f64 {
                u32::MAX
            } else {
                (k + 0.5 - 1e-6).floor().max(0.0) as u32
            }
        };
        (n(self.area.width), n(self.area.height))
    }

    pub fn grid(&self) -> Grid {
        let (nx, ny) = self.grid_dims();
        Grid::new(nx, ny, self.cell_side())
    }

    /// The paper's lower bound on the worst age: cells / UAVs.
    pub fn lower_bound(&self) -> f64 {
        self.grid().len() as f64 / self.uav.count as f64
    }

    /// The variants in file order (the single `[policy]` as one variant).
    pub fn variants(&self) -> Vec<ResolvedVariant> {
        let resolve = |name: Option<String>, policy: &PolicySpec, motion: &MotionSpec| {
            let radius = motion.turn_radius(self.uav.speed);
            ResolvedVariant {
                name: name.unwrap_or_else(|| policy.name()),
                policy: policy.clone().with_turn_radius(radius),
                motion: motion.clone(),
            }
        };
        if let Some(p) = &self.policy {
            return vec![resolve(None, p, &self.motion)];
        }
        self.variants
            .iter()
            .map(|v| {
                resolve(
                    v.name.clone(),
                    &v.policy,
                    v.motion.as_ref().unwrap_or(&self.motion),
                )
            })
            .collect()
    }

    /// Start poses of trial `trial` (the same for every variant).
    pub fn starts(&self, seed: u64, trial: u64) -> Vec<Pose> {
        let grid = self.grid();
        let mut rng = stream(seed, trial, 0, Purpose::Starts);
        (0..self.uav.count as usize)
            .map(|i| match self.uav.start {
                StartKind::Random => {
                    let cell = below(&mut rng, grid.len() as u64) as u32;
                    let heading = uniform(&mut rng, -std::f64::consts::PI, std::f64::consts::PI);
                    Pose {
                        pos: grid.centre(cell),
                        heading,
                    }
                }
                StartKind::RandomPoint => {
                    let pos = Point::new(
                        uniform(&mut rng, 0.0, grid.width()),
                        uniform(&mut rng, 0.0, grid.height()),
                    );
                    let heading = uniform(&mut rng, -std::f64::consts::PI, std::f64::consts::PI);
                    Pose { pos, heading }
                }
                StartKind::Corner => Pose {
                    pos: grid.centre(0),
                    heading: 0.0,
                },
                StartKind::Explicit => {
                    let [x, y] = self.uav.positions[i];
                    Pose {
                        pos: grid.clamp(Point::new(x, y)),
                        heading: 0.0,
                    }
                }
            })
            .collect()
    }

    /// Initial map of trial `trial`.
    pub fn initial_map(&self, seed: u64, trial: u64) -> AgeMap {
        let grid = self.grid();
        match self.ages.initial {
            AgesKind::Zero => AgeMap::for_grid(&grid),
            AgesKind::Random => {
                let mut rng = stream(seed, trial, 0, Purpose::InitialAges);
                let n = self.ages.max as u64 + 1;
                AgeMap::from_last_seen(
                    (0..grid.len())
                        .map(|_| -(below(&mut rng, n) as i64))
                        .collect(),
                )
            }
        }
    }

    /// Everything trial `trial` of `variant` needs, for seed `seed`.
    pub fn trial_setup(&self, variant: &ResolvedVariant, seed: u64, trial: u64) -> TrialSetup {
        let grid = self.grid();
        let initial = self.initial_map(seed, trial);
        let world = WorldConfig {
            grid,
            r_sensor: self.area.r_sensor,
            speed: self.uav.speed,
            motion: variant.motion.clone(),
            ticks: self.ticks,
        };
        let agents = (0..self.uav.count)
            .map(|uav| AgentConfig {
                uav,
                grid,
                r_sensor: self.area.r_sensor,
                speed: self.uav.speed,
                policy: variant.policy.clone(),
                initial: initial.clone(),
                seed,
                trial,
            })
            .collect();
        TrialSetup {
            trial,
            world,
            starts: self.starts(seed, trial),
            initial,
            agents,
            warmup: self.warmup,
            record_paths: false,
            failures: self.failures.clone(),
            deadline_ms: self.runtime.deadline_ms,
        }
    }
}

/// Range checks of a motion model's parameters: `(field, value, reason)`
/// of the first bad one.
fn check_motion(table: &str, m: &MotionSpec) -> Result<(), (String, String, String)> {
    let positive = |name: &str, x: f64| {
        if x.is_finite() && x > 0.0 {
            Ok(())
        } else {
            Err((
                format!("{table}.{name}"),
                x.to_string(),
                "must be a positive number".to_owned(),
            ))
        }
    };
    let substeps = |n: u32| {
        if n >= 1 {
            Ok(())
        } else {
            Err((
                format!("{table}.substeps"),
                n.to_string(),
                "must be at least 1".to_owned(),
            ))
        }
    };
    match *m {
        MotionSpec::Kinematic => Ok(()),
        MotionSpec::SideForce {
            mass,
            f_ymax,
            tick_seconds,
            substeps: n,
            ..
        } => {
            positive("mass", mass)?;
            positive("f_ymax", f_ymax)?;
            positive("tick_seconds", tick_seconds)?;
            substeps(n)
        }
        MotionSpec::PointMass {
            mass,
            s_ref,
            cl_max,
            ct_max,
            altitude,
            tick_seconds,
            substeps: n,
            capture_radius,
            ..
        } => {
            positive("mass", mass)?;
            positive("s_ref", s_ref)?;
            positive("cl_max", cl_max)?;
            positive("ct_max", ct_max)?;
            positive("tick_seconds", tick_seconds)?;
            if !(0.0..=11_000.0).contains(&altitude) {
                return Err((
                    format!("{table}.altitude"),
                    altitude.to_string(),
                    "must be in 0..=11000 m (the ISA troposphere)".into(),
                ));
            }
            if !(capture_radius.is_finite() && capture_radius >= 0.0) {
                return Err((
                    format!("{table}.capture_radius"),
                    capture_radius.to_string(),
                    "must not be negative".into(),
                ));
            }
            substeps(n)
        }
    }
}

/// The dotted name of the field whose key or value starts the line holding
/// `offset`, from the nearest `[table]` header above it (`uav.speed`,
/// `variants.policy`); the table itself when the line is a header or the
/// error is about a whole table (a missing field).
fn field_at(text: &str, offset: usize) -> String {
    let before = &text[..offset.min(text.len())];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[line_start..]
        .find('\n')
        .map_or(text.len(), |i| line_start + i);
    let line = text[line_start..line_end].trim();
    let header = |l: &str| {
        let l = l.trim();
        (l.starts_with('[')).then(|| l.trim_matches(|c| c == '[' || c == ']').trim().to_owned())
    };
    let table = text[..line_start]
        .lines()
        .rev()
        .find_map(header)
        .unwrap_or_default();
    if let Some(h) = header(line) {
        return h;
    }
    let key = line
        .split('=')
        .next()
        .unwrap_or("")
        .trim()
        .trim_matches('"');
    match (table.is_empty(), key.is_empty()) {
        (_, true) => {
            if table.is_empty() {
                "(top level)".into()
            } else {
                table
            }
        }
        (true, false) => key.to_owned(),
        (false, false) => format!("{table}.{key}"),
    }
}

/// 1-based line and column of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}
