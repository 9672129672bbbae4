//! What dead runs left behind, and removing it.
//!
//! Every file of a run carries the run's own prefix, `<prefix><run id>_`
//! (in the POSIX shared-memory folder and anywhere under iceoryx2's root
//! folder), and the run id names the run's owner, its coordinator, by pid
//! and start time ([`RunId`]). A run whose owner is gone and none of whose
//! nodes is alive can never be used again, so every file with its prefix
//! goes, whatever state iceoryx2 left it in.
//!
//! Why not iceoryx2's own dead-node cleanup alone: a process killed while
//! iceoryx2 creates a node, a service or a port (the first ~50 ms of a
//! run) leaves files in their "being created" state (mode 0600), which
//! that cleanup skips by design; it then cannot remove the node's
//! directory, and the node stays half removed for good (seen here: a
//! service tag, a port tag, a `.service` file or a node's details left
//! per such kill, and retried in vain by every later run).
//!
//! Why pid *and* start time: a pid alone is reused, the pair names one
//! process for the life of the machine. A run whose owner lives is never
//! touched (two runs at once do not interfere), and neither is a run with
//! a node still alive (a child not dead yet): the next run removes it.
//! Only runs whose files belong to this user are looked at: with `/proc`
//! mounted `hidepid`, another user's live coordinator would look dead.

use super::{Svc, TransportError, config_for, iox, retry_interrupted};
use iceoryx2::node::NodeListFailure;
use iceoryx2::prelude::*;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// Where POSIX shared memory (`shm_open`) lives on Linux.
const SHM_DIR: &str = "/dev/shm";

/// The identity of a run: its coordinator's pid and start time (clock
/// ticks since boot, `/proc/<pid>/stat` field 22) and a counter within
/// that process. Written `p<pid>s<start>n<n>`: letters and digits only, so
/// it is a valid part of every iceoryx2 and file name, and tells itself
/// apart from the older `<pid>-<n>-<hex>` run ids.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct RunId {
    pub pid: u32,
    pub start: u64,
    pub n: u64,
}

impl RunId {
    /// The `n`-th run of this process.
    pub fn mine(n: u64) -> Self {
        let pid = std::process::id();
        Self {
            pid,
            start: start_time(pid).unwrap_or(0),
            n,
        }
    }

    /// Reads `p<pid>s<start>n<n>`; `None` for anything else.
    pub fn parse(s: &str) -> Option<Self> {
        let rest = s.strip_prefix('p')?;
        let (pid, rest) = rest.split_once('s')?;
        let (start, n) = rest.split_once('n')?;
        let digits = |x: &str| !x.is_empty() && x.bytes().all(|b| b.is_ascii_digit());
        if !(digits(pid) && digits(start) && digits(n)) {
            return None;
        }
        Some(Self {
            pid: pid.parse().ok()?,
            start: start.parse().ok()?,
            n: n.parse().ok()?,
        })
    }

    /// Whether the process that owns the run is certainly gone: no live
    /// process has its pid and start time. Never `true` where processes
    /// cannot be inspected (no `/proc`): then every run counts as live.
    pub fn owner_dead(&self) -> bool {
        start_time(std::process::id()).is_some() && start_time(self.pid) != Some(self.start)
    }
}

impl std::fmt::Display for RunId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "p{}s{}n{}", self.pid, self.start, self.n)
    }
}

/// The start time of a live process (not a zombie, which holds no file
/// lock and no longer runs), in clock ticks since boot.
pub fn start_time(pid: u32) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The command name may hold spaces and parentheses: fields are counted
    // after its closing parenthesis, the state (field 3) first.
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    if matches!(fields.first(), Some(&"Z") | Some(&"X")) {
        return None;
    }
    fields.get(22 - 3)?.parse().ok()
}

/// The iceoryx2 file prefix of run `run_id` under `prefix`.
pub fn file_prefix(prefix: &str, run_id: &str) -> String {
    format!("{prefix}{run_id}_")
}

/// The run a file of `prefix` belongs to, from its name.
fn run_of(name: &str, prefix: &str) -> Option<RunId> {
    let (id, _) = name.strip_prefix(prefix)?.split_once('_')?;
    RunId::parse(id)
}

/// Whether this process's user owns `path` (`/proc/self` belongs to it).
pub fn owned_by_me(path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    let uid = |p: &Path| std::fs::symlink_metadata(p).map(|m| m.uid());
    matches!((uid(path), uid(Path::new("/proc/self"))), (Ok(a), Ok(b)) if a == b)
}

/// iceoryx2's root folder (every run uses the default root).
fn iox_root() -> PathBuf {
    PathBuf::from(Config::default().global.root_path().to_string())
}

/// Removes every file of every dead run under `prefix` (see the module
/// docs); returns how many files went. Never fails: what it cannot judge
/// or remove stays for a later run, and must not keep this one from
/// starting.
pub fn sweep_dead_runs(prefix: &str) -> usize {
    let mut runs = BTreeSet::new();
    let mut note = |path: &Path| {
        let name = path.file_name().unwrap_or_default().to_string_lossy();
        if let Some(r) = run_of(&name, prefix)
            && owned_by_me(path)
        {
            runs.insert(r);
        }
    };
    visit(Path::new(SHM_DIR), false, &mut note);
    visit(&iox_root(), true, &mut note);
    let mut removed = 0;
    for run in runs {
        if run.owner_dead() && !any_node_alive(prefix, &run) {
            removed += remove_run_files(prefix, &run.to_string());
        }
    }
    let _ = cleanup_legacy(prefix);
    removed
}

/// Runs from before per-run prefixes put their files under `prefix`
/// itself, named by no owner: iceoryx2's dead-node cleanup removes what
/// it can of them, as those runs did. Without waiting: a node another
/// cleaner died on would otherwise hold up every later run.
fn cleanup_legacy(prefix: &str) -> Result<(), TransportError> {
    let cfg = config_for(prefix)?;
    let list = || {
        Node::<Svc>::list(&cfg, |state| {
            if let NodeState::Dead(view) = state {
                let _ = view.try_remove_stale_resources();
            }
            CallbackProgression::Continue
        })
    };
    retry_interrupted(|e| *e == NodeListFailure::Interrupt, list).map_err(iox("list nodes"))
}

/// Whether iceoryx2 sees a node of `run` alive (it holds its lock), or
/// cannot tell: then the run is kept.
fn any_node_alive(prefix: &str, run: &RunId) -> bool {
    let Ok(cfg) = config_for(&file_prefix(prefix, &run.to_string())) else {
        return true;
    };
    let mut alive = false;
    let list = || {
        Node::<Svc>::list(&cfg, |state| {
            alive |= matches!(state, NodeState::Alive(_));
            CallbackProgression::Continue
        })
    };
    retry_interrupted(|e| *e == NodeListFailure::Interrupt, list).is_err() || alive
}

/// Removes every file of run `run_id` under `prefix`, and the node
/// folders this empties. Only for a run no process uses any more: a dead
/// one, or one whose children are all reaped and whose services are
/// dropped. Returns how many files went.
pub fn remove_run_files(prefix: &str, run_id: &str) -> usize {
    let mine = file_prefix(prefix, run_id);
    let mut removed = 0;
    remove_in(Path::new(SHM_DIR), &mine, 0, &mut removed);
    remove_in(&iox_root(), &mine, 0, &mut removed);
    removed
}

/// Calls `f` with every entry of `dir` (and, with `deep`, of its
/// subfolders).
fn visit(dir: &Path, deep: bool, f: &mut impl FnMut(&Path)) {
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        f(&e.path());
        if deep && e.file_type().is_ok_and(|t| t.is_dir()) {
            visit(&e.path(), deep, f);
        }
    }
}

/// Removes the entries of `dir` named `mine…`, and looks into its other
/// subfolders (but not into those of the shared-memory folder, which are
/// not iceoryx2's); a folder at `depth` 2 or more (a node's, `nodes/<id>`)
/// that this empties goes too. The root's own folders (`nodes`,
/// `services`) stay: every run shares them.
fn remove_in(dir: &Path, mine: &str, depth: usize, removed: &mut usize) {
    let before = *removed;
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let is_dir = e.file_type().is_ok_and(|t| t.is_dir());
        if e.file_name().to_string_lossy().starts_with(mine) {
            let gone = if is_dir {
                std::fs::remove_dir_all(e.path())
            } else {
                std::fs::remove_file(e.path())
            };
            *removed += usize::from(gone.is_ok());
        } else if is_dir && dir != Path::new(SHM_DIR) {
            remove_in(&e.path(), mine, depth + 1, removed);
        }
    }
    if depth >= 2 && *removed > before {
        // Fails, harmlessly, if anything of another run is in it.
        let _ = std::fs::remove_dir(dir);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_run_id_reads_back_and_names_its_owner() {
        let me = RunId::mine(7);
        assert_eq!(RunId::parse(&me.to_string()), Some(me));
        assert!(!me.owner_dead(), "this process is alive");
        let gone = RunId {
            start: me.start + 1,
            ..me
        };
        assert!(gone.owner_dead(), "same pid, other start: another process");
        for bad in ["", "p1s2n", "1234-0-19af", "p1s2n3x", "px s2n3"] {
            assert_eq!(RunId::parse(bad), None, "{bad:?}");
        }
    }

    /// The sweep removes every file of a run whose owner is gone, in the
    /// states a kill leaves (a tag in a node folder, a being-created
    /// file), and nothing of a live run or of no run.
    #[test]
    fn the_sweep_removes_a_dead_runs_files_and_nothing_else() {
        let prefix = "svu_sweep_";
        let live = RunId::mine(99);
        let dead = RunId {
            start: live.start + 1,
            ..live
        };
        let root = iox_root();
        let node_dir = root.join("nodes").join("4242000000000000000000424242");
        std::fs::create_dir_all(&node_dir).unwrap();
        std::fs::create_dir_all(root.join("services")).unwrap();
        let file = |dir: &Path, run: &RunId, rest: &str| {
            let p = dir.join(format!("{}{rest}", file_prefix(prefix, &run.to_string())));
            std::fs::write(&p, b"").unwrap();
            p
        };
        let shm = Path::new(SHM_DIR);
        let dead_files = [
            file(shm, &dead, "abc_node.0_10_0.global_mgmt"),
            file(&root.join("services"), &dead, "abc.service"),
            file(&node_dir, &dead, "abc.service_tag"),
        ];
        let live_files = [
            file(shm, &live, "abc.dynamic"),
            file(&root.join("services"), &live, "abc.service"),
        ];
        let foreign = shm.join(format!("{prefix}9204dd_node.0_10_0.global_mgmt"));
        std::fs::write(&foreign, b"").unwrap();
        assert!(sweep_dead_runs(prefix) >= dead_files.len());
        for p in &dead_files {
            assert!(!p.exists(), "{} remains", p.display());
        }
        assert!(!node_dir.exists(), "the emptied node folder remains");
        for p in live_files.iter().chain([&foreign]) {
            assert!(p.exists(), "{} was removed", p.display());
        }
        assert_eq!(
            remove_run_files(prefix, &live.to_string()),
            live_files.len()
        );
        let _ = std::fs::remove_file(foreign);
    }

    #[test]
    fn a_file_names_its_run() {
        let id = RunId {
            pid: 12,
            start: 34,
            n: 5,
        };
        let name = format!("{}abc.service", file_prefix("svt_x_", &id.to_string()));
        assert_eq!(run_of(&name, "svt_x_"), Some(id));
        assert_eq!(run_of(&name, "svt_y_"), None);
        assert_eq!(
            run_of("svt_x_9204dd_node.0_10_0.global_mgmt", "svt_x_"),
            None
        );
    }
}
