//! Inline mode: the world and every agent are driven by one plain loop in
//! the calling thread, following the lockstep protocol message by message
//! (the fast path for batch trials, and the reference the other modes must
//! match byte for byte). Failures follow the same [`Referee`]: a crashed
//! agent is no longer called, a silent one is called for nothing, and the
//! referee declares both from their missing commands.

use super::{Timing, TrialOutcome, TrialSetup};
use std::time::Instant;
use surveil_agents::Agent;
use surveil_world::World;
use surveil_world::failure::{FailurePlan, FailurePlanError, Referee};
use surveil_world::messages::PeerUpdate;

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
    let plan = FailurePlan::new(&setup.failures, setup.agents.len())?;
    let mut world = World::new(setup.world.clone(), &setup.starts, setup.initial.clone());
    if setup.record_paths {
        world.record_paths();
    }
    let mut referee = Referee::new(plan.clone(), setup.agents.len());
    let mut agents: Vec<Agent> = setup.agents.iter().cloned().map(Agent::new).collect();
    let mut inbox: Vec<PeerUpdate> = vec![];
    let mut outbox: Vec<PeerUpdate> = Vec::with_capacity(agents.len());
    let mut commands = Vec::with_capacity(agents.len());
    while !world.finished() {
        commands.clear();
        outbox.clear();
        referee.begin_tick(&mut world);
        for tick in world.tick_messages() {
            if plan.silent(tick.uav, tick.t) {
                continue;
            }
            let agent = &mut agents[tick.uav as usize];
            for u in &inbox {
                agent.hear(u);
            }
            let (update, command) = agent.on_tick(&tick);
            outbox.push(update);
            commands.push(command);
        }
        referee.end_tick(&mut world, &commands);
        std::mem::swap(&mut inbox, &mut outbox);
    }
    Ok(TrialOutcome {
        metrics: world.series().summarise(setup.warmup),
        series: world.series().clone(),
        paths: world.paths().map(|p| p.to_vec()),
        events: referee.into_events(),
        timing: Timing {
            mode: "inline".into(),
            run_ms: start.elapsed().as_secs_f64() * 1e3,
            ..Timing::default()
        },
    })
}
