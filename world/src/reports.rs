//! What the referee makes of the agents' [`Report`]s and plan hashes:
//! message counts, which agent declared which failure when, false
//! suspicions and rejoins, and how long replicated plans took to agree
//! again after each event. Kept apart from the ground truth of
//! [`crate::failure`]: this is what the agents *believed*, recorded
//! beside what happened.

use crate::age_map::Tick;
use crate::messages::{Answer, Report, UavId};
use serde::{Deserialize, Serialize};

/// One agent's declaration of a failed peer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Declaration {
    pub by: UavId,
    /// The tick the agent declared it; before the failure itself when a
    /// false suspicion was still standing then (counted as false too).
    pub tick: Tick,
}

/// Peer-update copies of a run. Every copy an agent sends (one per other
/// UAV of the roster) ends in exactly one of four counts, so that
/// `sent = delivered + lost + to_failed + in_flight`: its receiver's
/// report says it was delivered or lost, or the referee counts it as
/// addressed to a UAV that was no longer answering at the tick it was due
/// (crashed, silent or declared failed), or as due after the run's last
/// tick.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct MessageCounts {
    pub sent: u64,
    pub delivered: u64,
    pub lost: u64,
    pub to_failed: u64,
    pub in_flight: u64,
    /// Peer updates sent (one per accepted answer) and their encoded
    /// bytes, in total and the largest.
    pub updates: u64,
    pub bytes: u64,
    pub max_bytes: u64,
}

impl MessageCounts {
    pub fn add(&mut self, o: &MessageCounts) {
        self.sent += o.sent;
        self.delivered += o.delivered;
        self.lost += o.lost;
        self.to_failed += o.to_failed;
        self.in_flight += o.in_flight;
        self.updates += o.updates;
        self.bytes += o.bytes;
        self.max_bytes = self.max_bytes.max(o.max_bytes);
    }

    fn count(&mut self, r: &Report) {
        self.sent += r.sent as u64;
        self.delivered += r.delivered as u64;
        self.lost += r.lost as u64;
        self.updates += 1;
        self.bytes += r.bytes as u64;
        self.max_bytes = self.max_bytes.max(r.bytes as u64);
    }

    /// Whether every copy sent is accounted for.
    pub fn add_up(&self) -> bool {
        self.sent == self.delivered + self.lost + self.to_failed + self.in_flight
    }
}

/// Beliefs about live peers that were wrong, and their correction.
/// A declaration of a peer the world had not declared failed is *false*
/// when a radio path joined the two at that tick, *unreachable* when none
/// did ([`crate::reach`]): the detector's error and the topology's.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Suspicions {
    /// Declarations of a live peer a path still joined to the agent.
    pub false_suspicions: u64,
    /// Declarations of a live peer no path joined to the agent (left out
    /// of the summary when there are none, as on any channel that cannot
    /// cut a path).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub unreachable: u64,
    /// Declared peers heard again.
    pub rejoins: u64,
}

fn is_zero(n: &u64) -> bool {
    *n == 0
}

/// What disturbed the agreement of replicated plans.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RecoveryKind {
    /// The world declared a UAV failed.
    Failure,
    /// A scheduled partition ended (its `to`, the first tick whose
    /// messages cross again).
    PartitionEnd,
}

/// One event and when the live agents agreed on a new plan after it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Recovery {
    pub kind: RecoveryKind,
    /// The failed UAV, for a failure.
    pub uav: Option<UavId>,
    pub tick: Tick,
    /// The first tick from `tick` on at which every accepted command
    /// carried one non-zero plan hash, and either a new one (not the plan
    /// they last agreed on before `tick`, made for the old membership) or
    /// after commands disagreed at `tick − 1` or since: a partition may
    /// heal back to the plan it split. `None`: never in the run, or a
    /// planless policy.
    pub agreed_at: Option<Tick>,
}

/// The referee's record of beliefs, filled tick by tick.
#[derive(Clone, Debug)]
pub(crate) struct Tally {
    /// `suspected[by][of]`: since when `by` holds `of` failed.
    suspected: Vec<Vec<Option<Tick>>>,
    /// The plan hash all accepted commands last agreed on.
    last_agreed: Option<u64>,
    /// Recoveries still open: index, the hash agreed before them, and
    /// whether commands disagreed since (or just before).
    open: Vec<(usize, Option<u64>, bool)>,
    /// Whether the commands of the last tick disagreed.
    disagreed: bool,
}

impl Tally {
    pub fn new(uavs: usize) -> Self {
        Self {
            suspected: vec![vec![None; uavs]; uavs],
            last_agreed: None,
            open: vec![],
            disagreed: false,
        }
    }

    /// Agents that hold `of` failed now, with the tick they declared it.
    pub fn holding(&self, of: UavId) -> Vec<Declaration> {
        (0..self.suspected.len())
            .filter_map(|by| {
                self.suspected[by][of as usize].map(|tick| Declaration {
                    by: by as UavId,
                    tick,
                })
            })
            .collect()
    }

    /// Opens a recovery at `now`.
    pub fn open(
        &mut self,
        out: &mut Vec<Recovery>,
        kind: RecoveryKind,
        uav: Option<UavId>,
        now: Tick,
    ) {
        self.open
            .push((out.len(), self.last_agreed, self.disagreed));
        out.push(Recovery {
            kind,
            uav,
            tick: now,
            agreed_at: None,
        });
    }

    /// Counts the reports of the accepted answers (sorted by UAV);
    /// `failed(of)` tells whether the world has declared `of`, `path(of,
    /// by)` whether a radio path joined them. Calls `detected(of,
    /// declaration)` for each declaration of a failed UAV.
    #[allow(clippy::too_many_arguments)]
    pub fn reports(
        &mut self,
        accepted: &[&Answer],
        now: Tick,
        failed: impl Fn(UavId) -> bool,
        mut path: impl FnMut(UavId, UavId) -> bool,
        messages: &mut MessageCounts,
        suspicions: &mut Suspicions,
        mut detected: impl FnMut(UavId, Declaration),
    ) {
        let n = self.suspected.len();
        for a in accepted {
            let by = a.command.uav;
            let r = &a.report;
            messages.count(r);
            for &of in r.declared.iter().filter(|&&o| (o as usize) < n && o != by) {
                self.suspected[by as usize][of as usize] = Some(now);
                if failed(of) {
                    detected(of, Declaration { by, tick: now });
                } else if path(of, by) {
                    suspicions.false_suspicions += 1;
                } else {
                    suspicions.unreachable += 1;
                }
            }
            for &of in r.rejoined.iter().filter(|&&o| (o as usize) < n) {
                self.suspected[by as usize][of as usize] = None;
                suspicions.rejoins += 1;
            }
        }
    }

    /// Closes the open recoveries if the accepted commands (their plan
    /// hashes) agree on a new plan at `now`.
    pub fn agreement(&mut self, out: &mut [Recovery], hashes: &[u64], now: Tick) {
        let Some(&h) = hashes.first() else { return };
        self.disagreed = hashes.iter().any(|&x| x != h);
        if self.disagreed {
            self.open.iter_mut().for_each(|o| o.2 = true);
            return;
        }
        if h == 0 {
            return;
        }
        self.open.retain(|&(i, before, disturbed)| {
            let done = disturbed || before != Some(h);
            if done {
                out[i].agreed_at = Some(now);
            }
            !done
        });
        self.last_agreed = Some(h);
    }
}
