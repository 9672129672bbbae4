//! The world's side of a zenoh run: one listening session, a `join`
//! queryable that admits agents, and the trials served one at a time, each
//! under its own keys (`surveil/<run id>/<trial>/...`).

use super::HostOptions;
use super::join::{Join, Offer, OfferMsg, PROTOCOL};
use crate::runtime::lockstep::drive_world;
use crate::runtime::transport::{TransportError, WorldLink};
use crate::runtime::zenoh::transport::{self as net, ZenohRun, ZenohWorld, list_uavs};
use crate::runtime::{RunError, RunMode, TrialOutcome, TrialSetup};
use std::sync::atomic::AtomicU8;
use std::sync::{Arc, Mutex};
use std::time::Duration;
use surveil_world::messages::UavId;
use zenoh::Wait;
use zenoh::query::{Query, Queryable};

/// The trial agents may join now.
struct Open {
    run: ZenohRun,
    /// The serialised [`OfferMsg`] every agent of the trial gets.
    offer: Vec<u8>,
    presence: Arc<Vec<AtomicU8>>,
    pids: Vec<Option<u32>>,
}

#[derive(Default)]
struct Admission {
    opened: u64,
    open: Option<Open>,
    done: bool,
}

/// A listening world serving a fixed number of trials.
pub struct Host {
    session: zenoh::Session,
    run_id: String,
    hash: String,
    uavs: usize,
    total: u64,
    opts: HostOptions,
    admission: Arc<Mutex<Admission>>,
    /// Held for a whole trial: trials run one after another.
    serial: Mutex<()>,
    _join: Queryable<()>,
}

impl Host {
    /// Listens on `opts.listen` and starts admitting agents of a scenario
    /// with `uavs` UAVs and hash `hash`, for `total` trials.
    pub fn open(
        opts: HostOptions,
        hash: String,
        uavs: usize,
        total: u64,
    ) -> Result<Self, RunError> {
        let session = net::open(&opts.listen, &[], Duration::ZERO)?;
        let run_id = net::run_id();
        let admission = Arc::new(Mutex::new(Admission::default()));
        let (adm, h) = (admission.clone(), hash.clone());
        let key = format!("surveil/{run_id}/join");
        let join = session
            .declare_queryable(key.clone())
            .callback(move |q: Query| {
                let answer = admit(&adm, &h, uavs, q.payload().map(|p| p.to_bytes()));
                let _ = match answer {
                    Ok(bytes) => q.reply(q.key_expr().clone(), bytes).wait(),
                    Err(reason) => q.reply_err(reason).wait(),
                };
            })
            .wait()
            .map_err(net::zerr(format!("queryable {key}")))?;
        Ok(Self {
            session,
            run_id,
            hash,
            uavs,
            total,
            opts,
            admission,
            serial: Mutex::new(()),
            _join: join,
        })
    }

    pub fn hash(&self) -> &str {
        &self.hash
    }

    /// Runs one trial with whichever agents join it; the last of `total`
    /// tells its agents to leave afterwards.
    pub fn run_trial(&self, setup: &TrialSetup) -> Result<TrialOutcome, RunError> {
        let _one = self.serial.lock().unwrap_or_else(|p| p.into_inner());
        let seq = {
            let mut a = self.admission.lock().unwrap();
            a.opened += 1;
            a.opened
        };
        let run = ZenohRun {
            run_id: self.run_id.clone(),
            trial: seq,
            agents: self.uavs,
        };
        let mut link = ZenohWorld::open(&self.session, &run, self.hook(seq))?;
        link.set_pace(self.opts.pace);
        let offer = OfferMsg {
            protocol: PROTOCOL,
            offer: Offer::Trial {
                scenario_hash: self.hash.clone(),
                run: run.clone(),
                last: seq >= self.total,
                wait_agents_ms: self.opts.wait_agents.as_millis() as u64,
                setup: Box::new(setup.clone()),
            },
        };
        self.admission.lock().unwrap().open = Some(Open {
            run,
            offer: serde_json::to_vec(&offer).expect("an offer serialises"),
            presence: link.presence(),
            pids: vec![None; self.uavs],
        });
        let result = self.drive(setup, &mut link);
        {
            let mut a = self.admission.lock().unwrap();
            a.open = None;
            a.done = seq >= self.total;
        }
        drop(link); // says bye, waits for the agents to leave
        result
    }

    fn drive(&self, setup: &TrialSetup, link: &mut ZenohWorld) -> Result<TrialOutcome, RunError> {
        match link.wait_ready(self.opts.wait_agents) {
            Err(TransportError::NotReady(_, which)) => {
                return Err(RunError::Timeout {
                    what: format!("all agents to join ({which})"),
                    ms: self.opts.wait_agents.as_millis() as u64,
                });
            }
            r => r?,
        }
        if let Some(path) = &self.opts.ready_file {
            std::fs::write(path, b"").map_err(|source| RunError::Io {
                path: path.clone(),
                source,
            })?;
        }
        if self.opts.local_agents {
            let pids = match &self.admission.lock().unwrap().open {
                Some(o) => o.pids.clone(),
                None => vec![],
            };
            for (k, pid) in pids.into_iter().enumerate() {
                if let Some(pid) = pid.filter(|&p| is_sibling(p)) {
                    link.set_pid(k as UavId, pid as i32);
                }
            }
        }
        drive_world(setup, link, RunMode::Zenoh)
    }

    /// Reports tokens appearing and disappearing, when verbose.
    fn hook(&self, seq: u64) -> Option<net::PresenceHook> {
        if !self.opts.verbose {
            return None;
        }
        let seen = Mutex::new(vec![false; self.uavs]);
        Some(Arc::new(move |k: UavId, up: bool| {
            let mut seen = seen.lock().unwrap();
            let what = match (up, seen[k as usize]) {
                (true, false) => "joined",
                (true, true) => "is back",
                (false, _) => "is gone (its token disappeared)",
            };
            seen[k as usize] = true;
            eprintln!("surveil world: trial {seq}: uav {k} {what}");
        }))
    }
}

/// The world's answer to one join query: an offer, or a refusal.
fn admit(
    admission: &Mutex<Admission>,
    hash: &str,
    uavs: usize,
    payload: Option<std::borrow::Cow<'_, [u8]>>,
) -> Result<Vec<u8>, String> {
    let bytes = payload.ok_or("a join carries a request")?;
    let v: serde_json::Value =
        serde_json::from_slice(&bytes).map_err(|e| format!("unreadable join: {e}"))?;
    let theirs = v.get("protocol").and_then(serde_json::Value::as_u64);
    if theirs != Some(PROTOCOL as u64) {
        let theirs = theirs.map_or("none".to_string(), |t| t.to_string());
        return Err(format!(
            "refused: the agent speaks protocol version {theirs}, this world {PROTOCOL}"
        ));
    }
    let join: Join = serde_json::from_value(v).map_err(|e| format!("unreadable join: {e}"))?;
    if let Some(want) = &join.expect
        && want != hash
    {
        return Err(format!(
            "refused: the world runs scenario hash {hash}, the agent expects {want}"
        ));
    }
    if join.uav as usize >= uavs {
        return Err(format!(
            "refused: no uav {} in a scenario of {uavs} UAVs",
            join.uav
        ));
    }
    let answer = |offer| {
        serde_json::to_vec(&OfferMsg {
            protocol: PROTOCOL,
            offer,
        })
        .expect("serialises")
    };
    let mut a = admission.lock().unwrap();
    if a.done {
        return Ok(answer(Offer::Done));
    }
    let Some(open) = a.open.as_mut() else {
        return Ok(answer(Offer::Wait));
    };
    if join.after.is_some_and(|t| t >= open.run.trial) {
        return Ok(answer(Offer::Wait));
    }
    if ZenohWorld::is_alive(&open.presence, join.uav) {
        return Err(format!(
            "refused: {} already joined trial {}",
            list_uavs(&[join.uav]),
            open.run.trial
        ));
    }
    open.pids[join.uav as usize] = Some(join.pid);
    Ok(open.offer.clone())
}

/// Whether `pid` is a child of this process or of its parent: an agent
/// the same coordinator (or this world's process) started, which the world
/// may kill. A pid from a join is otherwise only a claim.
fn is_sibling(pid: u32) -> bool {
    let Ok(stat) = std::fs::read_to_string(format!("/proc/{pid}/stat")) else {
        return false;
    };
    // Fields after the command name, which is in parentheses: state, ppid.
    let ppid = stat
        .rsplit(')')
        .next()
        .and_then(|rest| rest.split_whitespace().nth(1))
        .and_then(|p| p.parse::<i32>().ok());
    ppid.is_some_and(|p| p == nix::unistd::getppid().as_raw() || p == std::process::id() as i32)
}

#[cfg(test)]
mod tests;
