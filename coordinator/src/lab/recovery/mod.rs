//! How the swarm recovers after an event: for each planned failure
//! (`[[failures]]`, at its tick) and each partition heal (a
//! `[[comms.partitions]]` entry's `to` tick), the peak of the max age after
//! the event and the ticks until it is back near its new steady level.
//!
//! Definitions, per trial, on the per-tick max-age series:
//!
//! - **Span** of an event at tick `T`: ticks `T` up to (not including) the
//!   next event at a later tick (a failure, a partition start or a heal),
//!   or the end of the run. What happens after the next event belongs to
//!   that event, so two close events do not blur each other's figures.
//! - **New steady level** `L`: the median of the max age over the last
//!   quarter of the span (the *tail*). Not the level before the event: a
//!   swarm that lost a UAV settles *higher* than it was, and the question
//!   is how long it takes to get there, not whether it gets back to where
//!   it was. The median, not the mean or the max, because the max age of a
//!   reactive swarm swings by ±15 % in steady state (MRP on Table 1's
//!   grid), and one swing should not move the level.
//! - **Peak**: the largest max age in the span (its first tick if tied).
//! - **Recovered after** `R` ticks: `R = t_r - T` where `t_r` is the first
//!   tick after the peak whose max age is at most `(1 + BAND) · L`; `R =
//!   0` when the peak itself is within that band (the event never pushed
//!   the max age out of it). Only the upper side counts: a max age *below*
//!   the level is not unrecovered.
//! - **Never recovers** (`R = null`): the max age does not come back
//!   within the band after the peak before the span ends, or the tail is
//!   still rising — the median of the tail's second half is more than
//!   `1 + BAND` times that of its first half. The second rule catches
//!   what the first misses: a max age that grows without bound (a region
//!   nobody flies over any more) with dips on the way up, where a dip
//!   could otherwise pass for a return to a "level" that is itself
//!   climbing.
//!
//! The summary averages over trials: mean peak and mean level over every
//! trial, mean recovery ticks over the trials that recovered, and how many
//! did (`recovered` of `trials`).

use crate::lab::scenario::Scenario;
use serde::Serialize;
use surveil_world::Tick;
use surveil_world::failure::FailureKind;
use surveil_world::messages::UavId;

/// How far above the new steady level the max age may be and count as
/// recovered: 10 %. The max age of a swarm in steady state on the paper's
/// grids swings by a few ticks around its median, so 10 % is above the
/// noise of a space decomposition and well below the doubling a lost UAV
/// causes.
pub const BAND: f64 = 0.10;

/// The tail of a span, where the new steady level is measured, is the
/// last `1 / TAIL_PARTS` of it: the last quarter, long enough to hold
/// several sweeps of a settled swarm when the span is the second half of a
/// paper-sized run, late enough to be past the transient.
pub const TAIL_PARTS: usize = 4;

/// What happened at an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EventKind {
    /// A planned failure of UAV `uav` (the scenario's id).
    Failure { uav: UavId, kind: FailureKind },
    /// A partition begins. `partition` is its index, `None` when the
    /// scenario has only one (the labels then need no number).
    PartitionStart { partition: Option<usize> },
    /// A partition ends: the links heal.
    PartitionHeal { partition: Option<usize> },
}

/// An event of a scenario's plan, at the tick it takes effect.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Event {
    pub tick: Tick,
    pub kind: EventKind,
}

impl Event {
    /// The label drawn beside the event's marker and written in the
    /// summary: "UAV 2 crash", "UAV 0 goes silent", "partition heals",
    /// "partition 1 starts". UAVs are named by their ids in the scenario.
    pub fn label(&self) -> String {
        let numbered = |p: Option<usize>| p.map(|p| format!("partition {p}"));
        match self.kind {
            EventKind::Failure { uav, kind } => {
                let what = match kind {
                    FailureKind::Crash => "crash",
                    FailureKind::Silent => "goes silent",
                    FailureKind::EnergyOut => "runs out of energy",
                    FailureKind::Worn => "fails worn",
                };
                format!("{} {what}", crate::lab::plot::uav_label(uav))
            }
            EventKind::PartitionStart { partition } => format!(
                "{} starts",
                numbered(partition).unwrap_or_else(|| "partition".into())
            ),
            EventKind::PartitionHeal { partition } => format!(
                "{} heals",
                numbered(partition).unwrap_or_else(|| "partition".into())
            ),
        }
    }

    /// Whether recovery is measured after it: after failures and heals.
    /// A partition's start is where the damage begins, and its heal is
    /// where recovery is measured from.
    pub fn measured(&self) -> bool {
        !matches!(self.kind, EventKind::PartitionStart { .. })
    }
}

/// The events a scenario plans, by tick (failures first within a tick,
/// then partitions in file order).
pub fn events(sc: &Scenario) -> Vec<Event> {
    let mut out: Vec<Event> = sc
        .failures
        .iter()
        .map(|f| Event {
            tick: f.tick,
            kind: EventKind::Failure {
                uav: f.uav,
                kind: f.kind,
            },
        })
        .collect();
    let parts = &sc.comms.partitions;
    let number = |i: usize| (parts.len() > 1).then_some(i);
    for (i, p) in parts.iter().enumerate() {
        let partition = number(i);
        out.push(Event {
            tick: p.from,
            kind: EventKind::PartitionStart { partition },
        });
        out.push(Event {
            tick: p.to,
            kind: EventKind::PartitionHeal { partition },
        });
    }
    out.sort_by_key(|e| e.tick);
    out
}

/// One trial's recovery after one event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrialRecovery {
    /// The largest max age in the span.
    pub peak: Tick,
    /// Ticks from the event to the peak.
    pub peak_after: Tick,
    /// The new steady level `L` (median of the span's tail).
    pub level: f64,
    /// Ticks from the event until the max age is back within the band;
    /// `None`: it never is (see the module notes).
    pub recovered_after: Option<Tick>,
}

/// The recovery of the span of ticks `from..until` of `max_age` (index
/// `i` = tick `i + 1`); `None` when the span holds no tick of the series.
pub fn measure_span(max_age: &[Tick], from: Tick, until: Tick) -> Option<TrialRecovery> {
    let lo = usize::try_from(from - 1).ok()?;
    let hi = usize::try_from(until - 1).ok()?.min(max_age.len());
    let s = max_age.get(lo..hi).filter(|s| !s.is_empty())?;
    let tail = &s[s.len() * (TAIL_PARTS - 1) / TAIL_PARTS..];
    let level = median(tail);
    let band = (1.0 + BAND) * level;
    let (half1, half2) = tail.split_at(tail.len() / 2);
    let rising = !half1.is_empty() && median(half2) > (1.0 + BAND) * median(half1);
    let peak = *s.iter().max().expect("span is not empty");
    let p = s.iter().position(|&a| a == peak).expect("the max is in it");
    let recovered_after = if rising {
        None
    } else if peak as f64 <= band {
        Some(0)
    } else {
        s.iter()
            .enumerate()
            .skip(p + 1)
            .find(|&(_, &a)| a as f64 <= band)
            .map(|(j, _)| j as Tick)
    };
    Some(TrialRecovery {
        peak,
        peak_after: p as Tick,
        level,
        recovered_after,
    })
}

/// The end (exclusive) of the span of each event: the next event at a
/// later tick, or `end`, the tick after the run's last.
fn span_end(events: &[Event], tick: Tick, end: Tick) -> Tick {
    events
        .iter()
        .map(|e| e.tick)
        .filter(|&t| t > tick)
        .min()
        .unwrap_or(end)
        .min(end)
}

fn median(values: &[Tick]) -> f64 {
    let mut v = values.to_vec();
    v.sort_unstable();
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2] as f64
    } else {
        (v[n / 2 - 1] as f64 + v[n / 2] as f64) / 2.0
    }
}

/// Recovery after one event, over the trials of one variant: what
/// `summary.json` holds per variant under `recovery`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EventRecovery {
    /// What happened ([`Event::label`]).
    pub event: String,
    /// The tick of the event.
    pub tick: Tick,
    /// The tick its span ends (exclusive): the next event, or the end.
    pub until: Tick,
    /// Trials measured: all of them (an event whose span holds no tick
    /// of the run is left out).
    pub trials: u32,
    /// Of which recovered within the span.
    pub recovered: u32,
    /// Mean over trials of the peak max age in the span.
    pub peak_mean: f64,
    /// Mean over trials of the new steady level.
    pub level_mean: f64,
    /// Mean over the trials that recovered of the ticks from the event
    /// until the max age was back within [`BAND`] of the level; `null`
    /// when no trial recovered.
    pub recovery_ticks_mean: Option<f64>,
    /// Per trial, in trial order: ticks until recovered, `null` for a
    /// trial that never recovered.
    pub recovery_ticks: Vec<Option<Tick>>,
}

/// The recovery after every measured event of `events`, over trials whose
/// per-tick max-age series are `series` (all of the same run length).
/// Empty when no event is measured.
pub fn summarise(events: &[Event], series: &[&[Tick]]) -> Vec<EventRecovery> {
    let end = series.iter().map(|s| s.len()).max().unwrap_or(0) as Tick + 1;
    let mut out = vec![];
    for e in events.iter().filter(|e| e.measured()) {
        let until = span_end(events, e.tick, end);
        let per: Vec<TrialRecovery> = series
            .iter()
            .filter_map(|s| measure_span(s, e.tick, until))
            .collect();
        if per.is_empty() {
            continue;
        }
        let n = per.len() as f64;
        let done: Vec<Tick> = per.iter().filter_map(|r| r.recovered_after).collect();
        out.push(EventRecovery {
            event: e.label(),
            tick: e.tick,
            until,
            trials: per.len() as u32,
            recovered: done.len() as u32,
            peak_mean: per.iter().map(|r| r.peak as f64).sum::<f64>() / n,
            level_mean: per.iter().map(|r| r.level).sum::<f64>() / n,
            recovery_ticks_mean: (!done.is_empty())
                .then(|| done.iter().sum::<Tick>() as f64 / done.len() as f64),
            recovery_ticks: per.iter().map(|r| r.recovered_after).collect(),
        });
    }
    out
}

#[cfg(test)]
mod tests;
