//! Writing files so that an interrupted run never leaves a half-written
//! one behind: every result, manifest, trace manifest and report page
//! goes through [`write_atomic`] (a plot's PNG, which its encoder writes
//! to a file, is renamed into place the same way). A bottom module: it
//! knows nothing of what it writes.

use anyhow::Context;
use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` atomically: to `<file name>.partial` beside
/// it, on disk, then renamed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".partial");
    let tmp = path.with_file_name(name);
    let mut f =
        std::fs::File::create(&tmp).with_context(|| format!("cannot create {}", tmp.display()))?;
    f.write_all(bytes)
        .with_context(|| format!("cannot write {}", tmp.display()))?;
    f.sync_all().ok();
    std::fs::rename(&tmp, path).with_context(|| format!("cannot rename into {}", path.display()))
}

#[cfg(test)]
mod tests {
    /// Only the file itself is left, with or without an extension.
    #[test]
    fn a_file_is_written_whole_and_nothing_else_is_left() {
        let dir = std::env::temp_dir().join(format!("surveil-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for name in ["error-agent-1", "summary.json"] {
            super::write_atomic(&dir.join(name), name.as_bytes()).unwrap();
            assert_eq!(std::fs::read(dir.join(name)).unwrap(), name.as_bytes());
        }
        let mut left: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        left.sort();
        assert_eq!(left, ["error-agent-1", "summary.json"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
