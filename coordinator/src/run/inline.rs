//! Inline mode: the world and every agent are driven by one plain loop in
//! the calling thread, following the lockstep protocol message by message
//! (the fast path for batch trials, and the reference the other modes must
//! match byte for byte).

use super::{TrialOutcome, TrialSetup};
use surveil_agents::Agent;
use surveil_world::World;
use surveil_world::messages::PeerUpdate;

pub fn run_trial(setup: &TrialSetup) -> TrialOutcome {
    let mut world = World::new(setup.world.clone(), &setup.starts, setup.initial.clone());
    if setup.record_paths {
        world.record_paths();
    }
    let mut agents: Vec<Agent> = setup.agents.iter().cloned().map(Agent::new).collect();
    let mut inbox: Vec<PeerUpdate> = vec![];
    let mut outbox: Vec<PeerUpdate> = Vec::with_capacity(agents.len());
    let mut commands = Vec::with_capacity(agents.len());
    while !world.finished() {
        commands.clear();
        outbox.clear();
        for tick in world.tick_messages() {
            let agent = &mut agents[tick.uav as usize];
            for u in &inbox {
                agent.hear(u);
            }
            let (update, command) = agent.on_tick(&tick);
            outbox.push(update);
            commands.push(command);
        }
        world.step(&commands);
        std::mem::swap(&mut inbox, &mut outbox);
    }
    TrialOutcome {
        metrics: world.series().summarise(setup.warmup),
        series: world.series().clone(),
        paths: world.paths().map(|p| p.to_vec()),
    }
}
