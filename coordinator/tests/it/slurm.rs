//! A sharded sweep on a real SLURM: a one-node cluster started on this
//! machine by tests/slurm/cluster.sh (munged, slurmctld, slurmd), the job
//! array and its merge job that `surveil sweep --slurm` writes submitted
//! by its submit.sh, and the merged folder checked byte for byte against
//! the unsharded sweep. Skipped, saying why, where the cluster cannot
//! start (no slurm-wlm and munge, not root).

use crate::cli_common::*;
use crate::sweep_shards::{ok, same_tree, surveil};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// The cluster, stopped when the test ends, passed or not.
struct Cluster {
    dir: PathBuf,
    script: PathBuf,
}

impl Cluster {
    /// Starts it in `dir`; `Err(reason)` when it cannot start here.
    fn start(dir: &Path) -> Result<Self, String> {
        let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/slurm/cluster.sh");
        let o = Command::new("bash")
            .arg(&script)
            .args(["start", dir.to_str().unwrap()])
            .output()
            .expect("bash runs");
        let err = String::from_utf8_lossy(&o.stderr).trim().to_owned();
        match o.status.code() {
            Some(0) => Ok(Cluster {
                dir: dir.to_owned(),
                script,
            }),
            Some(3) => Err(err),
            _ => {
                // Tried and failed: stop whatever started, then fail.
                let _ = Command::new("bash")
                    .arg(&script)
                    .args(["stop", dir.to_str().unwrap()])
                    .status();
                panic!("the one-node SLURM cluster did not start: {err}");
            }
        }
    }

    fn conf(&self) -> PathBuf {
        self.dir.join("slurm.conf")
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = Command::new("bash")
            .arg(&self.script)
            .args(["stop", self.dir.to_str().unwrap()])
            .status();
    }
}

/// The records jobcomp/filetxt wrote for finished jobs, one a line.
fn finished(cluster: &Cluster) -> Vec<String> {
    let log = std::fs::read_to_string(cluster.dir.join("jobcomp.log")).unwrap_or_default();
    log.lines().map(str::to_owned).collect()
}

#[test]
fn a_sweep_runs_as_a_slurm_job_array_and_merges_to_the_unsharded_bytes() {
    let dir = scratch("slurm");
    let cluster = match Cluster::start(&dir.join("cluster")) {
        Ok(c) => c,
        Err(reason) => {
            eprintln!("skipped: no one-node SLURM cluster here: {reason}");
            return;
        }
    };
    let file = scenario(&dir, 200, "");
    let file = file.to_str().unwrap();
    let sweep = [
        "sweep",
        file,
        "--set",
        "ticks=100,150,200",
        "--trials",
        "2",
        "--quiet",
    ];
    let full = dir.join("full");
    let mut a = sweep.to_vec();
    a.extend(["--threads", "1", "--out", full.to_str().unwrap()]);
    ok(&surveil(&a));

    let out = dir.join("out");
    let mut a = sweep.to_vec();
    a.extend([
        "--out",
        out.to_str().unwrap(),
        "--slurm",
        "3",
        "--time",
        "00:10:00",
    ]);
    let o = surveil(&a);
    ok(&o);
    let plan = String::from_utf8_lossy(&o.stdout);
    assert_eq!(plan.matches("estimated cost").count(), 3, "{plan}");
    let script = std::fs::read_to_string(out.join("slurm/shards.sbatch")).unwrap();
    assert!(script.contains("#SBATCH --array=0-2\n"), "{script}");

    let o = Command::new("sh")
        .arg(out.join("slurm/submit.sh"))
        .env("SLURM_CONF", cluster.conf())
        .output()
        .unwrap();
    ok(&o);
    // "submitted: shards job array A, merge job M; ..."
    let said = String::from_utf8_lossy(&o.stdout).into_owned();
    let id = |after: &str| -> String {
        let at = said.find(after).unwrap_or_else(|| panic!("{said}")) + after.len();
        said[at..]
            .chars()
            .take_while(char::is_ascii_digit)
            .collect()
    };
    let (array, merge) = (id("job array "), id("merge job "));
    // The merge job's record appears when it ends; 5 minutes is the bound
    // (the whole thing takes seconds).
    let until = Instant::now() + Duration::from_secs(300);
    let merge_done = loop {
        let jobs = finished(&cluster);
        if let Some(l) = jobs
            .iter()
            .find(|l| l.starts_with(&format!("JobId={merge} ")))
        {
            break l.clone();
        }
        if Instant::now() > until {
            panic!("the merge job {merge} did not end within 5 minutes; finished: {jobs:#?}");
        }
        std::thread::sleep(Duration::from_millis(200));
    };
    assert!(merge_done.contains("JobState=COMPLETED"), "{merge_done}");
    // Each shard ran as a task of the array, and said so in its output.
    let jobs = finished(&cluster);
    for k in 0..3 {
        let task = format!("ArrayJobId={array} ArrayTaskId={k} ");
        let rec = jobs.iter().find(|l| l.contains(&task));
        let rec = rec.unwrap_or_else(|| panic!("no record of task {k}: {jobs:#?}"));
        assert!(rec.contains("JobState=COMPLETED"), "{rec}");
        let said = std::fs::read_to_string(out.join(format!("slurm/shard-{k}.out"))).unwrap();
        assert!(
            said.contains(&format!("as SLURM task {array}_{k}")),
            "{said}"
        );
    }
    same_tree(&full, &out, &["slurm", "shards"]);
    drop(cluster);
    std::fs::remove_dir_all(&dir).ok();
}
