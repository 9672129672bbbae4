//! The links between agents as a scenario's `[comms]` table describes
//! them: when an agent gives up on a silent peer, which agent-to-agent
//! messages are lost or late, and which groups cannot hear each other
//! for a while. Only the spec lives here; how a link decides is
//! [`crate::link`].
//!
//! ```toml
//! [comms]
//! suspect_after = 10                      # ticks of silence before a peer is declared failed
//! loss = { model = "iid", rate = 0.3 }    # or "burst", "range"; default none
//! delay = 0                               # ticks a delivered message is late
//! [[comms.partitions]]
//! from = 1000
//! to = 2000
//! groups = [[0, 1], [2, 3, 4]]
//! ```

use crate::age_map::Tick;
use crate::check::{Checked, FieldError, in_range, int_in, positive};
use crate::messages::UavId;
use serde::{Deserialize, Serialize};

/// Ticks of silence after which an agent declares a peer failed: 10.
/// Long against the one-tick latency of a peer update, so that lost
/// messages rarely look like a crash (at 30 % independent loss a healthy
/// peer stays unheard for 10 ticks with probability 0.3¹⁰ ≈ 6·10⁻⁶ per
/// tick), and short against what a missed failure costs: the dead UAV's
/// cells age unwatched for these ticks, against worst ages of a hundred
/// ticks or more in the paper's settings. Heavier loss needs more: at
/// 50 % a live peer is missed for 10 ticks with probability 0.5¹⁰ ≈ 10⁻³
/// per link and tick, a false suspicion every ~135 ticks in `table1-5`
/// (SD's mean worst age there with UAV 2 crashed at 1000: 406, against
/// 189 with `suspect_after = 20`).
pub const DEFAULT_SUSPECT_AFTER: u32 = 10;

fn default_suspect_after() -> u32 {
    DEFAULT_SUSPECT_AFTER
}

/// `[comms]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommsSpec {
    /// See [`DEFAULT_SUSPECT_AFTER`].
    #[serde(default = "default_suspect_after")]
    pub suspect_after: u32,
    /// Which agent-to-agent messages are lost.
    #[serde(default)]
    pub loss: LossModel,
    /// Ticks a delivered message arrives late (0: the next tick, as a
    /// lockstep radio one tick behind).
    #[serde(default)]
    pub delay: u32,
    /// Groups that cannot hear each other for a window of ticks.
    #[serde(default)]
    pub partitions: Vec<Partition>,
}

impl Default for CommsSpec {
    fn default() -> Self {
        Self {
            suspect_after: DEFAULT_SUSPECT_AFTER,
            loss: LossModel::default(),
            delay: 0,
            partitions: vec![],
        }
    }
}

/// How agent-to-agent messages are lost. Every model decides per message
/// as a pure function of the scenario seed, the trial, the sender, the
/// receiver and the tick the message was sent ([`crate::link`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum LossModel {
    /// Nothing is lost. Written with braces so that a misspelt field is
    /// still rejected.
    None {},
    /// Each message lost independently with probability `rate`.
    Iid { rate: f64 },
    /// Gilbert–Elliott bursts, one two-state chain per directed link,
    /// stepped once per tick: from good to bad with probability
    /// `p_enter`, back with `p_exit`; a message is lost with probability
    /// `rate_bad` in the bad state and `rate_good` in the good one.
    Burst {
        p_enter: f64,
        p_exit: f64,
        #[serde(default = "one")]
        rate_bad: f64,
        #[serde(default)]
        rate_good: f64,
    },
    /// Delivered only when sender and receiver are at most `range` apart
    /// (length units), the sender's position as its update gives it and the
    /// receiver's at the tick it receives.
    Range { range: f64 },
}

impl Default for LossModel {
    fn default() -> Self {
        LossModel::None {}
    }
}

fn one() -> f64 {
    1.0
}

/// One scheduled partition: during ticks `from..to` (of sending), UAVs in
/// different groups cannot hear each other. A UAV in no group hears and
/// is heard by nobody in that window.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Partition {
    pub from: Tick,
    pub to: Tick,
    pub groups: Vec<Vec<UavId>>,
}

impl CommsSpec {
    /// Checks every value for a swarm of `uavs` UAVs over `ticks` ticks;
    /// field paths are relative to `[comms]`.
    pub fn check(&self, uavs: usize, ticks: Tick) -> Checked {
        int_in("suspect_after", self.suspect_after, 1, 1_000_000)?;
        int_in("delay", self.delay, 0, 1_000_000)?;
        if self.delay >= self.suspect_after {
            return Err(FieldError::new(
                "delay",
                self.delay,
                format!(
                    "must be less than suspect_after ({}): every peer would look failed",
                    self.suspect_after
                ),
            ));
        }
        match self.loss {
            LossModel::None {} => {}
            LossModel::Iid { rate } => in_range("loss.rate", rate, 0.0, 1.0, "")?,
            LossModel::Burst {
                p_enter,
                p_exit,
                rate_bad,
                rate_good,
            } => {
                in_range("loss.p_enter", p_enter, 0.0, 1.0, "")?;
                in_range("loss.p_exit", p_exit, 0.0, 1.0, "")?;
                in_range("loss.rate_bad", rate_bad, 0.0, 1.0, "")?;
                in_range("loss.rate_good", rate_good, 0.0, 1.0, "")?;
            }
            LossModel::Range { range } => positive("loss.range", range, 1e12, "")?,
        }
        for (i, p) in self.partitions.iter().enumerate() {
            let at = format!("partitions[{i}]");
            int_in(&format!("{at}.from"), p.from, 0, ticks - 1)?;
            int_in(&format!("{at}.to"), p.to, p.from + 1, ticks)?;
            let mut seen = vec![false; uavs];
            for (g, group) in p.groups.iter().enumerate() {
                for (k, &u) in group.iter().enumerate() {
                    let field = format!("{at}.groups[{g}][{k}]");
                    if u as usize >= uavs {
                        return Err(FieldError::new(
                            field,
                            u,
                            format!("names no UAV of the scenario (0 to {})", uavs - 1),
                        ));
                    }
                    if std::mem::replace(&mut seen[u as usize], true) {
                        return Err(FieldError::new(field, u, "is in more than one group"));
                    }
                }
            }
        }
        Ok(())
    }

    /// Whether the links are perfect: nothing lost, late or cut.
    pub fn is_lossless(&self) -> bool {
        matches!(self.loss, LossModel::None {}) && self.delay == 0 && self.partitions.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> CommsSpec {
        serde_json::from_str(s).unwrap()
    }

    #[test]
    fn defaults_and_checks() {
        let d = parse("{}");
        assert_eq!(d, CommsSpec::default());
        assert!(d.is_lossless() && d.check(3, 100).is_ok());
        let iid = parse(r#"{"loss": {"model": "iid", "rate": 1.5}}"#);
        assert_eq!(iid.check(3, 100).unwrap_err().field, "loss.rate");
        let late = parse(r#"{"delay": 10}"#);
        assert_eq!(late.check(3, 100).unwrap_err().field, "delay");
        let p = parse(r#"{"partitions": [{"from": 5, "to": 50, "groups": [[0, 1], [1, 2]]}]}"#);
        assert_eq!(
            p.check(3, 100).unwrap_err().field,
            "partitions[0].groups[1][0]"
        );
        let p = parse(r#"{"partitions": [{"from": 5, "to": 5, "groups": [[0]]}]}"#);
        assert_eq!(p.check(3, 100).unwrap_err().field, "partitions[0].to");
        assert!(
            serde_json::from_str::<CommsSpec>(r#"{"loss": {"model": "none", "rate": 1}}"#).is_err()
        );
    }
}
