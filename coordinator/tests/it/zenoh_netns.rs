//! A swarm across separate network stacks: the world and each agent in a
//! Linux network namespace of its own, joined by one veth pair per agent
//! (world side `10.77.K.1`, agent side `10.77.K.2`), talking zenoh over
//! TCP exactly as separate hosts would. The namespaces are created and
//! deleted by the test ([`Netns`]'s `Drop`, also on failure); without the
//! rights (not root, no `CAP_NET_ADMIN`) the tests say so and skip.

use crate::cli_common::*;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

const BOUND: Duration = Duration::from_secs(180);
const PORT: u16 = 7447;

/// `ip ARGS`, failing with its stderr.
fn ip(args: &[&str]) -> Result<(), String> {
    let out = Command::new("ip")
        .args(args)
        .output()
        .map_err(|e| format!("ip: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(format!(
            "ip {}: {}",
            args.join(" "),
            String::from_utf8_lossy(&out.stderr).trim()
        ))
    }
}

/// The namespaces of one test, deleted (with their veth ends) on drop.
struct Netns {
    world: String,
    agents: Vec<String>,
}

impl Netns {
    /// `None` (with the reason printed) where namespaces cannot be made.
    fn create(tag: &str, agents: usize) -> Option<Self> {
        let base = format!("sv{}{tag}", std::process::id());
        let world = format!("{base}w");
        if let Err(e) = ip(&["netns", "add", &world]) {
            eprintln!(
                "SKIPPED: cannot create network namespaces (needs root or CAP_NET_ADMIN): {e}"
            );
            return None;
        }
        let mut ns = Netns {
            world,
            agents: vec![],
        };
        for k in 0..agents {
            let a = format!("{base}a{k}");
            ip(&["netns", "add", &a]).unwrap();
            ns.agents.push(a);
        }
        ns.wire().unwrap();
        Some(ns)
    }

    fn wire(&self) -> Result<(), String> {
        let w = self.world.as_str();
        ip(&["-n", w, "link", "set", "lo", "up"])?;
        for (k, a) in self.agents.iter().enumerate() {
            let (wd, ad) = (format!("vw{k}"), Self::agent_dev(k));
            ip(&[
                "-n", w, "link", "add", &wd, "type", "veth", "peer", "name", &ad, "netns", a,
            ])?;
            ip(&[
                "-n",
                w,
                "addr",
                "add",
                &format!("10.77.{k}.1/24"),
                "dev",
                &wd,
            ])?;
            ip(&["-n", w, "link", "set", &wd, "up"])?;
            ip(&[
                "-n",
                a,
                "addr",
                "add",
                &format!("10.77.{k}.2/24"),
                "dev",
                &ad,
            ])?;
            ip(&["-n", a, "link", "set", &ad, "up"])?;
            ip(&["-n", a, "link", "set", "lo", "up"])?;
        }
        Ok(())
    }

    fn agent_dev(k: usize) -> String {
        format!("va{k}")
    }

    /// `surveil ARGS` inside namespace `ns`.
    fn surveil(ns: &str, args: &[&str]) -> Command {
        let mut c = Command::new("ip");
        c.args(["netns", "exec", ns])
            .arg(surveil_bin())
            .args(args)
            .stdin(Stdio::null());
        c
    }
}

impl Drop for Netns {
    fn drop(&mut self) {
        for n in std::iter::once(&self.world).chain(&self.agents) {
            let _ = ip(&["netns", "del", n]);
        }
    }
}

// `Procs` (cli_common): declare it after the [`Netns`], so the
// processes are killed before the namespaces they live in go.

/// Waits (bounded) for process `i` to end and returns whether it succeeded.
fn wait_ok(procs: &mut Procs, i: usize, what: &str) -> bool {
    let until = Instant::now() + BOUND;
    loop {
        if let Some(status) = procs.0[i].try_wait().unwrap() {
            return status.success();
        }
        assert!(
            Instant::now() < until,
            "{what} did not end within {BOUND:?}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Starts the world (stdout piped, stderr lines collected) and every
/// agent, each in its own namespace.
fn start(
    ns: &Netns,
    scenario: &Path,
    world_extra: &[&str],
    env: &[(&str, &str)],
) -> (Procs, Arc<Mutex<Vec<String>>>) {
    let listen = format!("tcp/0.0.0.0:{PORT}");
    let mut args = vec![
        "world",
        scenario.to_str().unwrap(),
        "--listen",
        &listen,
        "--json",
    ];
    args.extend_from_slice(world_extra);
    let mut world = Netns::surveil(&ns.world, &args);
    world
        .envs(env.iter().copied())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut procs = Procs(vec![world.spawn().unwrap()]);
    let lines = Arc::new(Mutex::new(vec![]));
    let (err, sink) = (procs.0[0].stderr.take().unwrap(), lines.clone());
    std::thread::spawn(move || {
        for line in BufReader::new(err).lines().map_while(Result::ok) {
            eprintln!("[world] {line}");
            sink.lock().unwrap().push(line);
        }
    });
    for (k, a) in ns.agents.iter().enumerate() {
        let connect = format!("tcp/10.77.{k}.1:{PORT}");
        let mut c = Netns::surveil(
            a,
            &["agent", "--connect", &connect, "--uav", &k.to_string()],
        );
        c.envs(env.iter().copied());
        procs.0.push(c.spawn().unwrap());
    }
    (procs, lines)
}

fn world_stdout(procs: &mut Procs) -> Vec<u8> {
    let mut out = vec![];
    procs.0[0]
        .stdout
        .take()
        .unwrap()
        .read_to_end(&mut out)
        .unwrap();
    out
}

fn inline_json(scenario: &Path) -> Vec<u8> {
    let out = Command::new(surveil_bin())
        .arg("run")
        .arg(scenario)
        .args(["--json", "--quiet"])
        .output()
        .unwrap();
    assert!(out.status.success());
    out.stdout
}

#[test]
fn world_and_agents_in_separate_network_stacks_match_inline() {
    let Some(ns) = Netns::create("m", 3) else {
        return;
    };
    let dir = scratch("netns-match");
    let sc = scenario(&dir, 300, "");
    let (mut procs, _) = start(&ns, &sc, &[], &[]);
    assert!(wait_ok(&mut procs, 0, "the world"), "the world failed");
    let got = world_stdout(&mut procs);
    for k in 1..=3 {
        assert!(wait_ok(&mut procs, k, "an agent"), "agent {} failed", k - 1);
    }
    assert_eq!(
        String::from_utf8_lossy(&got),
        String::from_utf8_lossy(&inline_json(&sc))
    );
}

/// UAV 1's link goes down for 5 s, longer than the 2 s zenoh lease this
/// test sets: the world declares UAV 1 failed at the tick its command went
/// missing (an unplanned failure, in the summary), its token vanishes and
/// comes back when the link does, and the run and every agent finish.
#[test]
fn a_link_down_for_seconds_is_recorded_and_the_run_survives() {
    let Some(ns) = Netns::create("o", 3) else {
        return;
    };
    let dir = scratch("netns-outage");
    let ticks = 800;
    let sc = scenario(&dir, ticks, "[runtime]\ndeadline_ms = 300\n");
    let env = [("SURVEIL_ZENOH_LEASE_MS", "2000")];
    // 20 ms a tick: the run lasts ~16 s, around the outage.
    let (mut procs, lines) = start(&ns, &sc, &["--tick-ms", "20"], &env);
    let seen = |what: &str| lines.lock().unwrap().iter().any(|l| l.contains(what));
    let until = Instant::now() + BOUND;
    while !(0..3).all(|k| seen(&format!("uav {k} joined"))) {
        assert!(Instant::now() < until, "the agents never joined");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_secs(1));
    let dev = Netns::agent_dev(1);
    ip(&["-n", &ns.agents[1], "link", "set", &dev, "down"]).unwrap();
    std::thread::sleep(Duration::from_secs(5));
    ip(&["-n", &ns.agents[1], "link", "set", &dev, "up"]).unwrap();
    assert!(wait_ok(&mut procs, 0, "the world"), "the world failed");
    let summary: serde_json::Value = serde_json::from_slice(&world_stdout(&mut procs)).unwrap();
    for k in 1..=3 {
        assert!(wait_ok(&mut procs, k, "an agent"), "agent {} failed", k - 1);
    }
    assert!(seen("uav 1 is gone"), "the lost link was not noticed");
    assert!(seen("uav 1 is back"), "agent 1 did not reconnect");
    let failures = summary["variants"][0]["events"][0]["failures"]
        .as_array()
        .cloned();
    let failures = failures.unwrap_or_else(|| panic!("no failures in {summary}"));
    assert_eq!(failures.len(), 1, "{failures:?}");
    assert_eq!(failures[0]["uav"], 1);
    assert_eq!(
        failures[0]["kind"],
        serde_json::Value::Null,
        "an unplanned failure"
    );
    let detected = failures[0]["detected"].as_i64().unwrap();
    assert!((1..ticks as i64).contains(&detected), "{detected}");
}
