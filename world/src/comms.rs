//! The links between agents as a scenario's `[comms]` table describes
//! them: how an agent tells a dead peer from a lossy link, which
//! agent-to-agent messages are lost or late, and which groups cannot
//! hear each other for a while. Only the spec lives here; how a link
//! decides is [`crate::link`], how an agent detects and relays is the
//! agents crate's business (`membership`, `gossip`).
//!
//! ```toml
//! [comms]
//! detector = "gossip"                     # or "timeout": one agent's own silence
//! suspect_after = 10                      # ticks nobody heard a peer before it is declared failed
//! suspect_max = 300                       # ... when the agent hears nobody on a channel that can cut it off (and the cap below)
//! adapt = 2.0                             # per-peer window: this times the longest silence refuted lately
//! relay = true                            # relay and re-send sightings a peer lacks
//! window = 16                             # ticks of records kept for it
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

/// Ticks of silence after which an agent declares a peer failed: 10
/// (with the gossip detector: ticks that nobody the agent hears has heard
/// the peer). Long against the one-tick latency of a peer update, so that
/// lost messages rarely look like a crash, and short against what a
/// missed failure costs: the dead UAV's cells age unwatched for these
/// ticks, against worst ages of a hundred ticks or more in the paper's
/// settings. With the `timeout` detector (one agent's own link) at 30 %
/// independent loss a healthy peer stays unheard for 10 ticks with
/// probability 0.3¹⁰ ≈ 6·10⁻⁶ per link and tick; at 50 %, 0.5¹⁰ ≈ 10⁻³, a
/// false suspicion every ~135 ticks in `table1-5` (SD's mean worst age
/// there with UAV 2 crashed at 1000 was 406, against 189 with
/// `suspect_after = 20`). With the gossip detector every path to the peer
/// must be silent that long.
pub const DEFAULT_SUSPECT_AFTER: u32 = 10;

fn default_suspect_after() -> u32 {
    DEFAULT_SUSPECT_AFTER
}

/// How an agent decides that a peer has failed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Detector {
    /// Heartbeat gossip (van Renesse, Minsky & Hayden 1998, as in
    /// Cassandra; not SWIM: nothing is probed, there are no incarnation
    /// numbers): every peer update carries what its sender heard late, so
    /// each agent knows the freshest tick *any* path has heard each peer,
    /// and over how many hops; a peer is declared only when that news is
    /// `suspect_after` older than its path explains and the agent is in
    /// touch with the rest of the swarm, or hears nobody on a channel
    /// that could hardly have silenced them all; else after `suspect_max`
    /// (see `surveil_agents::membership`). The default: under the burst
    /// channel of `experiments/studies/detectors` it makes no false
    /// suspicion where `timeout` makes hundreds a trial, and it detects a
    /// crash as fast (see `experiments/README.md`).
    #[default]
    Gossip,
    /// One agent's own silence: a peer unheard on the agent's own link for
    /// `suspect_after` ticks is declared, whatever the others heard. Kept
    /// for comparison.
    Timeout,
}

/// [`CommsSpec::suspect_max`] when not given: 30 × `suspect_after` (300
/// ticks by default). It bounds the adaptive window and an agent's wait
/// when it hears nobody on a channel that can cut it off. Memberlist's `SuspicionMaxTimeoutMult` is 6, but
/// a UAV swarm on a range channel goes out of touch for far longer than
/// a LAN: on `experiments/links/range.toml` (range 0.3, 10 trials) SD
/// reaches 160.7 and cyclic 126.0 with a cap of 300 ticks, 904.4 and
/// 3633.6 with 60, against 153.7 and 126.0 on perfect links (1000: as
/// 300). A crash is still declared after `suspect_after` by agents in
/// touch with the rest.
pub const SUSPECT_MAX_FACTOR: u32 = 30;

/// The default of [`CommsSpec::adapt`]: 2, so that a peer whose silence
/// of `s` ticks was refuted lately is declared only after `2s`. Under
/// independent or bursty loss the gossip refutes every silence within a
/// tick or two (below the in-touch bound, so none counts) and the window
/// stays at `suspect_after`. On the range channel above SD reaches 160.7
/// with 2 (worst trial 176) and with 4 (worst trial 189, a little slower
/// to declare a real loss), and 1895.2 without adapting (0).
pub const DEFAULT_ADAPT: f64 = 2.0;

/// The default of [`CommsSpec::window`]: 16 ticks of records kept to
/// re-send or relay. A sighting lost on every link for longer than that
/// is lost for good; Gilbert–Elliott bad spells of `p_exit = 0.2` last 5
/// ticks on average, and a spell of 16 has probability 0.8¹⁶ ≈ 3 %.
pub const DEFAULT_WINDOW: u32 = 16;

/// The longest [`CommsSpec::window`]: one bit a tick of a 64-bit mask
/// says which records an agent lacks.
pub const MAX_WINDOW: u32 = 64;

fn default_adapt() -> f64 {
    DEFAULT_ADAPT
}

fn default_window() -> u32 {
    DEFAULT_WINDOW
}

fn yes() -> bool {
    true
}

/// `[comms]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommsSpec {
    /// How a peer is declared failed ([`Detector`]).
    #[serde(default)]
    pub detector: Detector,
    /// See [`DEFAULT_SUSPECT_AFTER`].
    #[serde(default = "default_suspect_after")]
    pub suspect_after: u32,
    /// With the gossip detector: the window when the agent is in touch
    /// with no peer and its channel could have cut it off (a range limit,
    /// partitions: an agent that hears nobody there suspects itself
    /// first, Lifeguard's local health), and the widest adaptive window.
    /// `None`: [`SUSPECT_MAX_FACTOR`] × `suspect_after`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub suspect_max: Option<u32>,
    /// With the gossip detector: each peer's window is `adapt` times the
    /// longest silence of it that was refuted among its last few, between
    /// `suspect_after` and `suspect_max` (phi-accrual's threshold from
    /// observed inter-arrival times, in its simplest form); 0: always
    /// `suspect_after`. See [`DEFAULT_ADAPT`].
    #[serde(default = "default_adapt")]
    pub adapt: f64,
    /// Re-send and relay the records (sightings and poses) a peer says it
    /// lacks, so that a sighting reaches every agent a path of working
    /// links connects ([`DEFAULT_WINDOW`] bounds how long). Off: a lost
    /// update's sightings are lost.
    #[serde(default = "yes")]
    pub relay: bool,
    /// Ticks of records each agent keeps to re-send or relay: see
    /// [`DEFAULT_WINDOW`].
    #[serde(default = "default_window")]
    pub window: u32,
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
            detector: Detector::default(),
            suspect_after: DEFAULT_SUSPECT_AFTER,
            suspect_max: None,
            adapt: DEFAULT_ADAPT,
            relay: true,
            window: DEFAULT_WINDOW,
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
        if let Some(max) = self.suspect_max {
            int_in("suspect_max", max, self.suspect_after, 1_000_000)?;
        }
        in_range("adapt", self.adapt, 0.0, 100.0, "")?;
        int_in("window", self.window, 1, MAX_WINDOW)?;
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

    /// The gossip detector's window for an agent in touch with nobody.
    pub fn suspect_max(&self) -> u32 {
        self.suspect_max
            .unwrap_or(self.suspect_after.saturating_mul(SUSPECT_MAX_FACTOR))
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
        assert_eq!(d.detector, Detector::Gossip);
        assert_eq!(d.suspect_max(), 300);
        let t = parse(r#"{"detector": "timeout", "suspect_max": 25, "relay": false}"#);
        assert!(t.check(3, 100).is_ok() && t.suspect_max() == 25 && !t.relay);
        let short = parse(r#"{"suspect_max": 5}"#);
        assert_eq!(short.check(3, 100).unwrap_err().field, "suspect_max");
        let wide = parse(r#"{"window": 65}"#);
        assert_eq!(wide.check(3, 100).unwrap_err().field, "window");
        let neg = parse(r#"{"adapt": -1}"#);
        assert_eq!(neg.check(3, 100).unwrap_err().field, "adapt");
        assert!(serde_json::from_str::<CommsSpec>(r#"{"detector": "phi"}"#).is_err());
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
