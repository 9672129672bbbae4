//! `surveil sweep … --slurm N`: the scripts that run a sweep as a SLURM
//! job array, one shard ([`super::shard`]) a task, and merge it in a job
//! that starts only when every task has succeeded:
//!
//! ```text
//! OUT/slurm/shards.sbatch   #SBATCH --array=0-(N-1): task K runs --shard K/N
//!                           into OUT/shards/K (resuming when requeued)
//! OUT/slurm/merge.sbatch    `surveil sweep merge OUT OUT/shards/0 …`
//! OUT/slurm/submit.sh       sbatch the array, then the merge with
//!                           --dependency=afterok:<the array's id>
//! OUT/slurm/*.out           each job's output
//! ```
//!
//! OUT ends up as the folder the unsharded sweep would have written. Every
//! path in the scripts is absolute (the binary's, the scenario's, OUT), so
//! they must be on a file system the cluster's nodes share.

use std::path::{Path, PathBuf};

/// What the scripts need to know.
pub struct SlurmJob {
    /// The study or scenario's name, for the jobs' names.
    pub name: String,
    /// The binary each task runs.
    pub binary: PathBuf,
    /// The `surveil sweep` arguments that make the sweep (scenario or
    /// study file, `--set`, `--trials`, `--mode`), with absolute paths.
    pub sweep_args: Vec<String>,
    pub out: PathBuf,
    pub shards: usize,
    pub partition: Option<String>,
    /// `--time` of each task (and of the merge), as sbatch takes it.
    pub time: Option<String>,
    pub cpus_per_task: u32,
}

/// `s` quoted for the shell: in single quotes, each `'` as `'\''`.
pub fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

impl SlurmJob {
    fn header(&self, job: &str, output: &str) -> String {
        let mut h = format!(
            "#!/bin/bash\n#SBATCH --job-name={job}\n#SBATCH --output={}\n",
            self.slurm_dir().join(output).display()
        );
        if let Some(p) = &self.partition {
            h.push_str(&format!("#SBATCH --partition={p}\n"));
        }
        if let Some(t) = &self.time {
            h.push_str(&format!("#SBATCH --time={t}\n"));
        }
        h
    }

    fn slurm_dir(&self) -> PathBuf {
        self.out.join("slurm")
    }

    /// The job array: task K runs shard K/N, resuming its folder when a
    /// requeue finds it started.
    pub fn shards_script(&self) -> String {
        let n = self.shards;
        let mut s = self.header(&format!("{}-shards", self.name), "shard-%a.out");
        s.push_str(&format!(
            "#SBATCH --array=0-{}\n#SBATCH --cpus-per-task={}\n",
            n - 1,
            self.cpus_per_task
        ));
        s.push_str("# Written by `surveil sweep --slurm`: one shard of the sweep a task.\n");
        s.push_str("set -euo pipefail\n");
        s.push_str("k=$SLURM_ARRAY_TASK_ID\n");
        s.push_str(&format!(
            "out={}/shards/$k\n",
            quote(&self.out.display().to_string())
        ));
        s.push_str("resume=()\nif [ -f \"$out/shard.json\" ]; then resume=(--resume); fi\n");
        s.push_str(&format!(
            "echo \"shard $k/{n} as SLURM task ${{SLURM_ARRAY_JOB_ID}}_$k (job $SLURM_JOB_ID) on $(hostname)\"\n"
        ));
        let args: Vec<String> = self.sweep_args.iter().map(|a| quote(a)).collect();
        s.push_str(&format!(
            "exec {} sweep {} --shard \"$k/{n}\" --threads {} --quiet --out \"$out\" \"${{resume[@]}}\"\n",
            quote(&self.binary.display().to_string()),
            args.join(" "),
            self.cpus_per_task
        ));
        s
    }

    /// The merge job.
    pub fn merge_script(&self) -> String {
        let out = quote(&self.out.display().to_string());
        let mut s = self.header(&format!("{}-merge", self.name), "merge.out");
        s.push_str("#SBATCH --cpus-per-task=1\n");
        s.push_str(
            "# Written by `surveil sweep --slurm`: the shards merged into the sweep's folder.\n",
        );
        s.push_str("set -euo pipefail\n");
        s.push_str(&format!(
            "shards=()\nfor k in $(seq 0 {}); do shards+=({out}/shards/$k); done\n",
            self.shards - 1
        ));
        s.push_str("echo \"merge as SLURM job $SLURM_JOB_ID on $(hostname)\"\n");
        s.push_str(&format!(
            "exec {} sweep merge {out} \"${{shards[@]}}\"\n",
            quote(&self.binary.display().to_string())
        ));
        s
    }

    /// Submits the array, then the merge after it.
    pub fn submit_script(&self) -> String {
        let dir = quote(&self.slurm_dir().display().to_string());
        format!(
            "#!/bin/sh
# Written by `surveil sweep --slurm`: submits the shards as a job array and
# the merge as a job that waits for all of them to succeed (and is
# cancelled if one fails).
set -eu
array=$(sbatch --parsable {dir}/shards.sbatch)
array=${{array%%;*}}
merge=$(sbatch --parsable --dependency=afterok:\"$array\" --kill-on-invalid-dep=yes {dir}/merge.sbatch)
merge=${{merge%%;*}}
echo \"submitted: shards job array $array, merge job $merge; results in {}\"
",
            quote(&self.out.display().to_string())
        )
    }

    /// Writes the three scripts under `OUT/slurm/`; returns the path of
    /// `submit.sh`.
    pub fn write(&self) -> anyhow::Result<PathBuf> {
        let dir = self.slurm_dir();
        std::fs::create_dir_all(&dir)
            .map_err(|e| anyhow::anyhow!("cannot create {}: {e}", dir.display()))?;
        let files = [
            ("shards.sbatch", self.shards_script()),
            ("merge.sbatch", self.merge_script()),
            ("submit.sh", self.submit_script()),
        ];
        for (name, text) in files {
            let path = dir.join(name);
            crate::files::write_atomic(&path, text.as_bytes())?;
            executable(&path)?;
        }
        Ok(dir.join("submit.sh"))
    }
}

fn executable(path: &Path) -> anyhow::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
        .map_err(|e| anyhow::anyhow!("cannot make {} executable: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_keeps_quotes_and_spaces() {
        assert_eq!(quote("a b"), "'a b'");
        assert_eq!(quote("it's"), r"'it'\''s'");
    }

    #[test]
    fn scripts_carry_the_array_the_options_and_the_dependency() {
        let job = SlurmJob {
            name: "detectors".into(),
            binary: "/shared/bin/surveil".into(),
            sweep_args: vec!["/shared/d.sweep.toml".into(), "--trials".into(), "3".into()],
            out: "/shared/out".into(),
            shards: 4,
            partition: Some("short".into()),
            time: Some("00:30:00".into()),
            cpus_per_task: 2,
        };
        let a = job.shards_script();
        for line in [
            "#SBATCH --array=0-3\n",
            "#SBATCH --partition=short\n",
            "#SBATCH --time=00:30:00\n",
            "#SBATCH --cpus-per-task=2\n",
            "exec '/shared/bin/surveil' sweep '/shared/d.sweep.toml' '--trials' '3' --shard \"$k/4\" --threads 2",
        ] {
            assert!(a.contains(line), "{line} not in\n{a}");
        }
        let m = job.merge_script();
        assert!(m.contains("$(seq 0 3)"), "{m}");
        assert!(m.contains("sweep merge '/shared/out'"), "{m}");
        let s = job.submit_script();
        assert!(s.contains("--dependency=afterok:\"$array\""), "{s}");
    }
}
