//! The scenario loader's fuzz target (`coordinator/fuzz`, run for a
//! budget by `coordinator/fuzz/run`) replayed on every test run: its
//! corpus and every input that ever crashed it
//! (`coordinator/fuzz/regressions/scenario/`, each named after what
//! broke), through the target's own check.

#[path = "../../fuzz/src/lib.rs"]
mod check;

use std::path::{Path, PathBuf};

fn inputs(kind: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz")
        .join(kind)
        .join("scenario");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && p.file_name().is_some_and(|n| n != ".keep"))
        .collect();
    files.sort();
    files
}

#[test]
fn scenario_corpus_and_every_crash_found_pass_the_loader_check() {
    let mut all = inputs("corpus");
    let seeds = all.len();
    all.extend(inputs("regressions"));
    let failed: Vec<String> = all
        .iter()
        .filter(|p| {
            let bytes = std::fs::read(p).unwrap();
            std::panic::catch_unwind(|| check::load_scenario(&bytes)).is_err()
        })
        .map(|p| p.display().to_string())
        .collect();
    assert!(failed.is_empty(), "{failed:#?}");
    assert!(seeds >= 10, "{seeds} seeds");
}

/// The seeds are accepted scenarios (a refused seed would only test the
/// error path), their weights files found from where the check says the
/// text is.
#[test]
fn every_scenario_seed_is_accepted() {
    for p in inputs("corpus") {
        let text = std::fs::read_to_string(&p).unwrap();
        let parsed =
            surveil_coordinator::lab::scenario::Scenario::parse(&text, &check::scenario_path());
        assert!(parsed.is_ok(), "{}: {}", p.display(), parsed.unwrap_err());
    }
}
