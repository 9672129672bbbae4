//! `surveil report DIR`.

use std::path::Path;

/// Writes the report page of the run or sweep in `dir` to `out`.
pub fn write(_dir: &Path, _out: &Path) -> anyhow::Result<()> {
    anyhow::bail!("not yet")
}
