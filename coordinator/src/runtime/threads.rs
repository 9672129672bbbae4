//! Threads mode: the world on the calling thread and every agent on a
//! thread of its own, talking over the crossbeam-channel transport. A
//! crash ends the agent's thread (its tick channel is closed under it);
//! a silent agent's thread keeps receiving and sends nothing.

use super::lockstep::{agent_idle_bound, drive_agent, drive_world};
use super::{RunError, TrialOutcome, TrialSetup};
use crate::runtime::transport::channel;
use surveil_world::failure::FailurePlan;

/// Runs one trial in threads mode.
pub fn run_trial(setup: &TrialSetup) -> Result<TrialOutcome, RunError> {
    let plan = FailurePlan::new(&setup.failures, setup.uavs())?;
    let (mut world_link, agent_links) = channel::link(setup.uavs());
    let idle = agent_idle_bound(setup);
    std::thread::scope(|s| {
        let handles: Vec<_> = agent_links
            .into_iter()
            .enumerate()
            .map(|(uav, mut link)| {
                let plan = &plan;
                let cfg = setup.agent(uav as u32);
                std::thread::Builder::new()
                    .name(format!("agent-{uav}"))
                    .spawn_scoped(s, move || drive_agent(cfg, plan, &mut link, idle))
                    .expect("spawning an agent thread")
            })
            .collect();
        let outcome = drive_world(setup, &mut world_link, super::RunMode::Threads);
        // Closing the world's end lets agents that never saw their last
        // tick (silent, declared, or after an error) end.
        drop(world_link);
        let mut first_err = None;
        for (uav, h) in handles.into_iter().enumerate() {
            match h.join() {
                Ok(Ok(())) => {}
                Ok(Err(e)) => {
                    first_err.get_or_insert(e);
                }
                Err(payload) => {
                    first_err.get_or_insert(RunError::AgentPanic {
                        uav: uav as u32,
                        message: panic_message(payload.as_ref()),
                    });
                }
            }
        }
        let outcome = outcome?;
        match first_err {
            Some(e) => Err(e),
            None => Ok(outcome),
        }
    })
}

/// The text a panic was raised with (`panic!` gives a `&str` or a
/// `String`).
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}
