//! Inline mode: the world and every agent are driven by one plain loop in
//! the calling thread, following the lockstep protocol message by message
//! (the fast path for batch trials, and the reference the other modes must
//! match byte for byte). Failures follow the same [`Referee`]: a crashed
//! agent is no longer called, a silent one is called for nothing, and the
//! referee declares both from their missing commands.

use super::{Timing, TrialOutcome, TrialSetup};
use std::sync::Arc;
use std::time::Instant;
use surveil_agents::Agent;
use surveil_world::World;
use surveil_world::failure::{FailurePlan, FailurePlanError, Referee};
use surveil_world::messages::{Answer, PeerUpdate};
use surveil_world::trace::Beliefs;

/// Runs one trial.
///
/// # Panics
/// If the setup's failure plan is invalid: whoever builds a
/// [`TrialSetup`] validates it with [`FailurePlan::new`] (or calls
/// [`try_run_trial`]).
pub fn run_trial(setup: &TrialSetup) -> TrialOutcome {
    try_run_trial(setup).unwrap_or_else(|e| panic!("invalid failure plan: {e}"))
}

/// Runs one trial; fails only on an invalid failure plan.
pub fn try_run_trial(setup: &TrialSetup) -> Result<TrialOutcome, FailurePlanError> {
    let start = Instant::now();
    let mut run = Lockstep::new(setup)?;
    while !run.finished() {
        run.step();
    }
    let timing = Timing {
        mode: super::RunMode::Inline,
        run_ms: start.elapsed().as_secs_f64() * 1e3,
        ..Timing::default()
    };
    let mut outcome = TrialOutcome::of(&run.world, run.referee, setup.warmup, timing);
    if let (Some(trace), Some(beliefs)) = (&mut outcome.trace, run.beliefs) {
        trace.beliefs = beliefs;
    }
    Ok(outcome)
}

/// A trial in progress, one lockstep tick per [`Lockstep::step`] (the
/// benchmarks time exactly this).
pub struct Lockstep {
    world: World,
    referee: Referee,
    plan: FailurePlan,
    agents: Vec<Agent>,
    inbox: Vec<Arc<PeerUpdate>>,
    outbox: Vec<Arc<PeerUpdate>>,
    answers: Vec<Answer>,
    /// What the agents believe, when the trial is traced.
    beliefs: Option<Beliefs>,
    learned: Vec<(surveil_world::CellId, surveil_world::Tick)>,
}

impl Lockstep {
    /// The trial at tick 0; fails only on an invalid failure plan.
    pub fn new(setup: &TrialSetup) -> Result<Self, FailurePlanError> {
        let n = setup.uavs();
        let (plan, referee) = setup.referee()?;
        let mut agents: Vec<Agent> = (0..n as u32).map(|u| Agent::new(setup.agent(u))).collect();
        let beliefs = setup.trace.as_ref().map(|t| {
            let mut mapped = t.belief_maps.clone();
            mapped.retain(|&u| (u as usize) < n);
            mapped.sort_unstable();
            mapped.dedup();
            for &u in &mapped {
                agents[u as usize].keep_learned();
            }
            Beliefs {
                recorded: true,
                mapped,
                ..Beliefs::default()
            }
        });
        Ok(Self {
            world: setup.new_world(),
            referee,
            plan,
            agents,
            inbox: vec![],
            outbox: Vec::with_capacity(n),
            answers: Vec::with_capacity(n),
            beliefs,
            learned: vec![],
        })
    }

    pub fn finished(&self) -> bool {
        self.world.finished()
    }

    /// One tick: every live, non-silent agent receives its peers' updates
    /// of the last tick (its radio decides which it hears, and when) and
    /// answers its `Tick`; the world integrates.
    pub fn step(&mut self) {
        self.answers.clear();
        self.outbox.clear();
        self.referee.begin_tick(&mut self.world);
        for tick in self.world.tick_messages() {
            if self.plan.silent(tick.uav, tick.t) {
                continue;
            }
            let agent = &mut self.agents[tick.uav as usize];
            for u in &self.inbox {
                agent.receive(Arc::clone(u));
            }
            let (update, answer) = agent.on_tick(&tick);
            if let Some(b) = &mut self.beliefs {
                agent.take_learned(&mut self.learned);
                b.agent(tick.t, tick.uav, agent.map(), &self.learned);
                self.learned.clear();
            }
            self.outbox.extend(update.map(Arc::new));
            self.answers.push(answer);
        }
        self.referee.end_tick(&mut self.world, &self.answers);
        std::mem::swap(&mut self.inbox, &mut self.outbox);
    }
}
