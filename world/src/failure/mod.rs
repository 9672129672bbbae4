//! Failure plans and the referee that records what happened to them.
//!
//! A scenario may plan failures ([`FailureSpec`]): a UAV *crashes* (the
//! aircraft and its computer are gone) or goes *silent* (it keeps flying
//! toward its last commanded target, but its radio sends nothing). The
//! plan is pure data; every run mode applies it through the same sans-IO
//! [`Referee`], so that the ticks recorded are identical in all modes:
//!
//! - a crash planned for tick `T` is injected by the world at the *start*
//!   of tick `T`, before `Tick(T)` is published: the vehicle stops flying
//!   and seeing, and the runtime stops its agent (kills the process, ends
//!   the thread). Its `PeerUpdate(T-1)` was already delivered;
//! - a UAV silent from tick `T` answers nothing from `Tick(T)` on: no
//!   `PeerUpdate(T)`, no `Command(T)`;
//! - the world never peeks at the plan to *detect* a failure: any UAV it
//!   still expects whose `Command(t)` is missing when the deadline of
//!   tick `t` passes is declared failed at `t`, and is not waited for
//!   again. Both planned kinds are therefore detected at their planned
//!   tick, in every mode; a healthy agent that is merely late is declared
//!   too and recorded as an *unplanned* failure (a missed deadline is an
//!   event, never silently absorbed).
//!
//! A declared UAV that still flies (silent, or unplanned) keeps its last
//! target: the world holds it, as it does for any missing command.
//!
//! This ground truth is what the results report as failures. The agents
//! detect failures themselves, from silence, and report what they
//! believe in their [`crate::messages::Report`]s; the referee records
//! those beliefs beside the truth ([`crate::reports`]).

use crate::age_map::Tick;
use crate::messages::{Answer, Command, UavId};
use crate::reports::{Declaration, MessageCounts, Recovery, RecoveryKind, Suspicions, Tally};
use crate::trace::{EventKind, Recorder, Trace};
use crate::world::World;
use serde::{Deserialize, Serialize};

mod plan;
pub use plan::{FailureKind, FailurePlan, FailurePlanError, FailureSpec};

/// One failure the world declared.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct FailureRecord {
    pub uav: UavId,
    /// The planned kind; `None` for an agent that missed its deadline
    /// without a plan.
    pub kind: Option<FailureKind>,
    /// The planned tick, if planned.
    pub planned: Option<Tick>,
    /// The tick whose `Command` was missing at the deadline.
    pub detected: Tick,
    /// Each agent that declared it, once, with the tick it did (in order
    /// of declaration, then agent).
    pub declared_by: Vec<Declaration>,
}

/// Whether replicated planners agreed, over the whole run.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PlanAgreement {
    /// Ticks at which the accepted commands carried more than one
    /// distinct `plan_hash`.
    pub disagreeing_ticks: u64,
    pub first_disagreement: Option<Tick>,
    /// Per failure and partition end, in order: when the agents agreed
    /// on a new plan after it.
    pub recoveries: Vec<Recovery>,
}

/// What the referee recorded: deterministic, mode-independent events.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunEvents {
    /// Declared failures, in order of detection (then id).
    pub failures: Vec<FailureRecord>,
    /// `(tick, uav)` pairs whose awaited `Command` was missing at the
    /// deadline with no planned failure to explain it: one per unplanned
    /// failure, since a declared UAV is not awaited again. A planned crash
    /// or silence is no miss (inline mode has no deadline at all).
    pub deadline_misses: u64,
    pub plan_agreement: PlanAgreement,
    /// Wrong beliefs of the agents about live peers.
    pub suspicions: Suspicions,
    /// Peer-update copies sent, delivered, lost, addressed to the
    /// failed and in flight at the end, and the updates' bytes.
    pub messages: MessageCounts,
}

impl RunEvents {
    /// Whether nothing happened worth listing per trial: no failure, no
    /// disagreement, no suspicion, no lost message (the counts of sent
    /// and delivered messages alone are no event).
    pub fn is_quiet(&self) -> bool {
        self.failures.is_empty()
            && self.deadline_misses == 0
            && self.plan_agreement == PlanAgreement::default()
            && self.suspicions == Suspicions::default()
            && self.messages.lost == 0
    }
}

/// The world side of the failure protocol, as a sans-IO state machine.
/// Per tick: [`Referee::begin_tick`] (inject crashes), publish the ticks,
/// collect commands until every [`Referee::awaited`] UAV answered or the
/// deadline passed, then [`Referee::end_tick`].
#[derive(Clone, Debug)]
pub struct Referee {
    plan: FailurePlan,
    /// Tick at which each UAV was declared failed.
    declared: Vec<Option<Tick>>,
    /// Ticks at which a partition ends, sorted.
    partition_ends: Vec<Tick>,
    /// Ticks a delivered peer update is late (`[comms] delay`).
    delay: Tick,
    /// Whether a radio path joined two UAVs, when the links are known
    /// ([`Referee::with_links`]); without, every wrong declaration is
    /// counted false.
    reach: Option<crate::reach::Reach>,
    /// Senders of the updates not yet due, with the tick they are due
    /// (oldest first): their copies to a UAV that does not answer then are
    /// counted as addressed to the failed.
    pending: std::collections::VecDeque<(Tick, Vec<UavId>)>,
    tally: Tally,
    events: RunEvents,
    /// What happened each tick, when asked ([`Referee::record_trace`]).
    recorder: Option<Box<Recorder>>,
    /// `(uav, tick, kind)` of the losses in the air the world reported
    /// (energy-outs, worn failures), as crashes.
    energy_outs: Vec<(UavId, Tick, FailureKind)>,
}

impl Referee {
    pub fn new(plan: FailurePlan, uav_count: usize) -> Self {
        Self {
            plan,
            declared: vec![None; uav_count],
            partition_ends: vec![],
            delay: 0,
            reach: None,
            pending: Default::default(),
            tally: Tally::new(uav_count),
            events: RunEvents::default(),
            recorder: None,
            energy_outs: vec![],
        }
    }

    /// Also records a [`Trace`] of the run: every UAV every tick, every
    /// sighting, failure and link event, and the starts and ends of
    /// `partitions`. It changes nothing the referee decides.
    pub fn record_trace(mut self, partitions: &[crate::comms::Partition]) -> Self {
        self.recorder = Some(Box::new(Recorder::new(partitions)));
        self
    }

    /// Also records when plans agree again after each of these ticks (the
    /// ends of the scenario's partitions).
    pub fn with_partition_ends(mut self, ends: impl IntoIterator<Item = Tick>) -> Self {
        self.partition_ends.extend(ends);
        self.partition_ends.sort_unstable();
        self.partition_ends.dedup();
        self
    }

    /// Peer updates are heard `delay` ticks late (`[comms] delay`), which
    /// says when each copy is due.
    pub fn with_delay(mut self, delay: u32) -> Self {
        self.delay = delay as Tick;
        self
    }

    /// The links of `[comms]` in trial `trial` of scenario seed `seed`:
    /// their delay, and whether a radio path joined a declared live peer
    /// to the agent that declared it (false or unreachable).
    pub fn with_links(self, spec: &crate::comms::CommsSpec, seed: u64, trial: u64) -> Self {
        let mut r = self.with_delay(spec.delay);
        r.reach = Some(crate::reach::Reach::new(spec, seed, trial));
        r
    }

    pub fn plan(&self) -> &FailurePlan {
        &self.plan
    }

    /// Injects the crashes planned for the world's current tick into the
    /// world and returns them, so the runtime stops those agents before
    /// publishing the tick; the energy-outs of the last step are crashes
    /// too (the world has already taken them out), returned with them.
    pub fn begin_tick(&mut self, world: &mut World) -> Vec<UavId> {
        let now = world.now();
        let mut crashes: Vec<UavId> = self.plan.crashes_at(now).collect();
        for &u in &crashes {
            world.fail(u);
        }
        for (u, kind) in world.take_losses() {
            self.energy_outs.push((u, now, kind));
            if !crashes.contains(&u) {
                crashes.push(u);
            }
        }
        crashes.sort_unstable();
        if let Some(r) = &mut self.recorder {
            for s in self.plan.specs().iter().filter(|s| s.tick == now) {
                let kind = match s.kind {
                    FailureKind::Crash | FailureKind::EnergyOut | FailureKind::Worn => {
                        EventKind::Crash
                    }
                    FailureKind::Silent => EventKind::Silent,
                };
                r.event(now, kind, Some(s.uav), None);
            }
        }
        crashes
    }

    /// UAVs whose `Command` the world waits for: every UAV not yet
    /// declared failed, sorted. A crashed UAV stays here until its
    /// missing command declares it.
    pub fn awaited(&self) -> Vec<UavId> {
        (0..self.declared.len() as UavId)
            .filter(|&u| self.declared[u as usize].is_none())
            .collect()
    }

    pub fn is_declared(&self, uav: UavId) -> bool {
        self.declared[uav as usize].is_some()
    }

    /// Closes the world's current tick with the answers that arrived
    /// before the deadline (any order, duplicates and strays allowed):
    /// declares the awaited UAVs that did not answer, records the
    /// accepted reports and plan agreement, and steps the world with the
    /// accepted commands. Returns the UAVs declared now.
    pub fn end_tick(&mut self, world: &mut World, arrived: &[Answer]) -> Vec<UavId> {
        let now = world.now();
        let mut accepted: Vec<&Answer> = vec![];
        for a in arrived {
            let c = &a.command;
            let known = (c.uav as usize) < self.declared.len();
            if c.t == now
                && known
                && !self.is_declared(c.uav)
                && !accepted.iter().any(|x| x.command.uav == c.uav)
            {
                accepted.push(a);
            }
        }
        accepted.sort_by_key(|a| a.command.uav);
        let energy = world.power().is_some();
        self.count_copies(&accepted, now, world.config().ticks, energy);
        let missing: Vec<UavId> = self
            .awaited()
            .into_iter()
            .filter(|&u| !accepted.iter().any(|a| a.command.uav == u))
            .collect();
        let ev = &mut self.events;
        for &u in &missing {
            self.declared[u as usize] = Some(now);
            let out = self.energy_outs.iter().find(|o| o.0 == u);
            let planned = self
                .plan
                .of(u)
                .filter(|s| s.tick <= now)
                .or(out.map(|&(uav, tick, kind)| FailureSpec { uav, tick, kind }));
            ev.failures.push(FailureRecord {
                uav: u,
                kind: planned.map(|s| s.kind),
                planned: planned.map(|s| s.tick),
                detected: now,
                declared_by: self.tally.holding(u),
            });
            if planned.is_none() {
                ev.deadline_misses += 1;
            }
            if let Some(r) = &mut self.recorder {
                r.event(now, EventKind::Failed, Some(u), None);
            }
            let out = &mut ev.plan_agreement.recoveries;
            self.tally.open(out, RecoveryKind::Failure, Some(u), now);
        }
        if self.partition_ends.binary_search(&now).is_ok() {
            let out = &mut ev.plan_agreement.recoveries;
            self.tally.open(out, RecoveryKind::PartitionEnd, None, now);
        }
        if let Some(r) = &mut self.reach {
            let poses = (0..self.declared.len() as UavId)
                .map(|u| world.pose(u).pos)
                .collect();
            let senders: Vec<UavId> = accepted.iter().map(|a| a.command.uav).collect();
            r.record(now, poses, &senders);
        }
        let declared = &self.declared;
        let failures = &mut ev.failures;
        let reach = &mut self.reach;
        self.tally.reports(
            &accepted,
            now,
            |of| declared[of as usize].is_some(),
            |of, by| reach.as_mut().is_none_or(|r| r.path(of, by, now)),
            &mut ev.messages,
            &mut ev.suspicions,
            |of, d| {
                let rec = failures.iter_mut().find(|f| f.uav == of);
                if let Some(rec) = rec
                    && !rec.declared_by.iter().any(|x| x.by == d.by)
                {
                    rec.declared_by.push(d);
                }
            },
        );
        // With an energy model only the UAVs flying their policy hold the
        // swarm's plan: one on the ground, on its way there or on its
        // silent way to relieve a peer sends nothing (`crate::energy`),
        // and its hash is of a view it is not in.
        let hashes: Vec<u64> = accepted
            .iter()
            .filter(|a| !energy || a.report.bytes > 0)
            .map(|a| a.command.plan_hash)
            .collect();
        if hashes.windows(2).any(|w| w[0] != w[1]) {
            let pa = &mut ev.plan_agreement;
            pa.disagreeing_ticks += 1;
            pa.first_disagreement.get_or_insert(now);
        }
        let out = &mut ev.plan_agreement.recoveries;
        self.tally.agreement(out, &hashes, now);
        let commands: Vec<Command> = accepted.iter().map(|a| a.command.clone()).collect();
        if let Some(r) = &mut self.recorder {
            r.before_step(world, &accepted);
        }
        world.step(&commands);
        if let Some(r) = &mut self.recorder {
            r.after_step(world);
        }
        missing
    }

    /// The copies the receivers' reports cannot count: those due at `now`
    /// for a UAV whose answer was not accepted (it crashed, is silent or
    /// was declared), and those of updates sent at `now` that are due
    /// after the last tick of a run of `ticks` ticks.
    fn count_copies(&mut self, accepted: &[&Answer], now: Tick, ticks: Tick, energy: bool) {
        let n = self.declared.len() as UavId;
        let counts = &mut self.events.messages;
        while self.pending.front().is_some_and(|(due, _)| *due <= now) {
            let (_, senders) = self.pending.pop_front().expect("checked above");
            for r in (0..n).filter(|&r| !accepted.iter().any(|a| a.command.uav == r)) {
                counts.to_failed += senders.iter().filter(|&&s| s != r).count() as u64;
            }
        }
        let due = now + 1 + self.delay;
        if due >= ticks {
            counts.in_flight += accepted.iter().map(|a| a.report.sent as u64).sum::<u64>();
        } else {
            // (A UAV asking to land, on the ground or on its way, sends
            // nothing, nor one on its silent way to relieve a peer, whose
            // report says it sent no bytes: `crate::energy`.)
            let senders = accepted
                .iter()
                .filter(|a| !a.command.land && (!energy || a.report.bytes > 0))
                .map(|a| a.command.uav)
                .collect();
            self.pending.push_back((due, senders));
        }
    }

    pub fn events(&self) -> &RunEvents {
        &self.events
    }

    pub fn into_events(self) -> RunEvents {
        self.events
    }

    /// The events and, when recorded, the trace.
    pub fn into_parts(self) -> (RunEvents, Option<Trace>) {
        (self.events, self.recorder.map(|r| r.into_trace()))
    }
}

#[cfg(test)]
mod tests;
