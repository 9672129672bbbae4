//! A minimal lockstep driver for the agents' own tests: a world and one
//! agent per UAV, every update handed to every other agent (their radios
//! decide what is heard), and crashes as the runtime does them (the
//! vehicle stops, the agent is no longer called). The coordinator's
//! inline mode is the real one; this keeps the policy tests free of it.

use crate::agent::{Agent, AgentConfig};
use crate::policy::spec::PolicySpec;
use surveil_world::comms::CommsSpec;
use surveil_world::messages::{Answer, PeerUpdate, UavId};
use surveil_world::{AgeMap, Grid, Pose, Tick, World, WorldConfig};

/// A world and its agents.
pub struct Swarm {
    pub world: World,
    pub agents: Vec<Agent>,
    /// `(uav, tick)`: crashed at the start of `tick`.
    pub crashes: Vec<(UavId, Tick)>,
    /// The updates of the last tick, by UAV (heard at the next).
    pub inbox: Vec<PeerUpdate>,
}

/// One tick as the live agents answered it, by UAV.
pub type Answers = Vec<Answer>;

impl Swarm {
    /// UAVs at `starts` on `grid`, one cell per tick, flying `policy`.
    pub fn new(
        grid: Grid,
        starts: &[Pose],
        policy: &PolicySpec,
        comms: &CommsSpec,
        ticks: Tick,
    ) -> Self {
        let speed = grid.cell;
        let cfg = WorldConfig {
            grid,
            r_sensor: speed / 2.0,
            speed,
            sensing: Default::default(),
            motion: Default::default(),
            ticks,
            fleet: vec![],
            priorities: None,
            energy: None,
        };
        let world = World::new(cfg, starts, AgeMap::for_grid(&grid));
        let agents = (0..starts.len() as UavId)
            .map(|uav| {
                Agent::new(AgentConfig {
                    uav,
                    roster: starts.len(),
                    grid,
                    r_sensor: speed / 2.0,
                    sensing: Default::default(),
                    speed,
                    policy: policy.clone(),
                    initial: AgeMap::for_grid(&grid),
                    seed: 42,
                    trial: 3,
                    comms: comms.clone(),
                    fleet: None,
                    priorities: None,
                    endurance: None,
                })
            })
            .collect();
        Self {
            world,
            agents,
            crashes: vec![],
            inbox: vec![],
        }
    }

    /// One tick; returns the live agents' answers in id order.
    pub fn step(&mut self) -> Answers {
        let now = self.world.now();
        for &(u, t) in &self.crashes {
            if t == now {
                self.world.fail(u);
            }
        }
        let mut out = vec![];
        let mut answers = vec![];
        for tick in self.world.tick_messages() {
            let a = &mut self.agents[tick.uav as usize];
            for u in &self.inbox {
                a.receive(u.clone());
            }
            let (u, c) = a.on_tick(&tick);
            out.extend(u);
            answers.push(c);
        }
        let commands: Vec<_> = answers.iter().map(|a| a.command.clone()).collect();
        self.world.step(&commands);
        self.inbox = out;
        answers
    }

    /// Runs to the end; every tick's answers.
    pub fn run(&mut self) -> Vec<Answers> {
        let mut all = vec![];
        while !self.world.finished() {
            all.push(self.step());
        }
        all
    }
}
