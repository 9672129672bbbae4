//! The world's fuzz targets (`world/fuzz`, run for a budget by
//! `world/fuzz/run`) replayed on every test run: their corpus and every
//! input that ever crashed one (`world/fuzz/regressions/<target>/`, each
//! named after what broke), through the targets' own checks.

#[path = "../../fuzz/src/lib.rs"]
mod checks;

use std::path::{Path, PathBuf};

/// The files of `world/fuzz/<kind>/<target>/`, sorted by name.
fn inputs(kind: &str, target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz")
        .join(kind)
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && p.file_name().is_some_and(|n| n != ".keep"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let bytes = std::fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect()
}

/// Runs `check` on every corpus and regression input of `target`,
/// naming each one that panics.
fn replay(target: &str, check: fn(&[u8])) -> usize {
    let mut all = inputs("corpus", target);
    all.extend(inputs("regressions", target));
    let failed: Vec<String> = all
        .iter()
        .filter(|(_, bytes)| std::panic::catch_unwind(|| check(bytes)).is_err())
        .map(|(p, _)| p.display().to_string())
        .collect();
    assert!(failed.is_empty(), "{target}: {failed:#?}");
    all.len()
}

#[test]
fn decode_corpus_and_every_crash_found_pass_the_decoder_checks() {
    let n = replay("decode", checks::decode_any);
    assert!(n >= checks::KINDS.len(), "{n} inputs");
}

#[test]
fn referee_corpus_and_every_crash_found_pass_the_referee_checks() {
    assert!(replay("referee", checks::referee_answers) >= 1);
}

/// The seed files are what the checks' seed functions make (so they can
/// be made again after a message changes): one valid encoding of every
/// message type, and one full run of answers.
#[test]
fn seed_files_are_the_seeds_the_checks_make() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus");
    let mut seeds: Vec<(PathBuf, Vec<u8>)> = checks::decode_seeds()
        .into_iter()
        .map(|(name, b)| (dir.join(format!("decode/seed-{name}")), b))
        .collect();
    seeds.push((
        dir.join("referee/seed-every-uav-answers"),
        checks::referee_seed(),
    ));
    let write = std::env::var_os("SURVEIL_FUZZ_WRITE_SEEDS").is_some();
    for (path, bytes) in seeds {
        if write {
            std::fs::write(&path, &bytes).unwrap();
        }
        let on_disk = std::fs::read(&path).unwrap_or_default();
        assert!(
            on_disk == bytes,
            "{} differs from its seed (SURVEIL_FUZZ_WRITE_SEEDS=1 writes it)",
            path.display()
        );
    }
}
