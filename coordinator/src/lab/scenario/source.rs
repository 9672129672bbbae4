//! Where a scenario's text comes from: a file on disk (its weights files
//! beside it) or an experiment shipped inside the binary (its weights
//! files too). Every command that takes "a scenario file or a shipped
//! experiment's name" resolves it here, once, and every input file the
//! program reads (scenarios, weights files, study files) is read by
//! [`read_input`], which refuses what is not a regular file or is too
//! large to be one, instead of blocking on a FIFO or filling memory from
//! `/dev/zero`.

use super::{Scenario, ScenarioLoadError};
use std::io::Read;
use std::path::{Path, PathBuf};

/// The largest input file read, in bytes: 16 MiB. The largest shipped
/// scenario is a few kB; a file past this is a mistake (a log, an image,
/// a device), not a scenario.
pub const MAX_INPUT_BYTES: u64 = 16 << 20;

/// Why an input file could not be read (the caller names the file).
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// A directory, FIFO, socket or device.
    #[error("not a regular file ({0})")]
    NotAFile(&'static str),
    #[error("larger than the {} MiB an input file may be", MAX_INPUT_BYTES >> 20)]
    TooLarge,
    #[error("not UTF-8 text")]
    NotText,
}

/// The text of the input file at `path`: a regular file of at most
/// [`MAX_INPUT_BYTES`], in UTF-8. Opened without blocking (a FIFO would
/// block `open` until a writer came) and checked on the open handle, so
/// the file read is the file checked.
pub fn read_input(path: &Path) -> Result<String, ReadError> {
    use std::os::unix::fs::{FileTypeExt, OpenOptionsExt};
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)?;
    let kind = file.metadata()?.file_type();
    if !kind.is_file() {
        return Err(ReadError::NotAFile(if kind.is_dir() {
            "a directory"
        } else if kind.is_fifo() {
            "a FIFO"
        } else if kind.is_socket() {
            "a socket"
        } else if kind.is_char_device() || kind.is_block_device() {
            "a device"
        } else {
            "a special file"
        }));
    }
    // Bounded even if the file grows while it is read.
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(ReadError::TooLarge);
    }
    String::from_utf8(bytes).map_err(|_| ReadError::NotText)
}

/// Reads a weights file a scenario names: the path it is reported under
/// and its text, or why not.
pub type WeightsReader = dyn Fn(&str) -> Result<(PathBuf, String), String> + Send + Sync;

/// A scenario's text, where it came from and how its weights files are
/// found.
pub struct Source {
    /// The name the results carry: the `name` field, else the file's stem
    /// (or the shipped experiment's name).
    pub name: String,
    /// The file that errors name.
    pub path: PathBuf,
    pub text: String,
    /// Resolves the scenario's weights files.
    pub weights: Box<WeightsReader>,
}

impl Source {
    /// A scenario file; weights files are read relative to its folder.
    pub fn file(path: &Path) -> Result<Self, ScenarioLoadError> {
        let text = read_input(path).map_err(|source| ScenarioLoadError::Read {
            path: path.to_owned(),
            source,
        })?;
        let dir = path.parent().map(Path::to_owned).unwrap_or_default();
        let stem = path
            .file_stem()
            .and_then(|s| s.to_str())
            .unwrap_or("scenario");
        let name = named(&text).unwrap_or_else(|| stem.to_owned());
        Ok(Source {
            name,
            path: path.to_owned(),
            text,
            weights: Box::new(move |w| {
                let p = dir.join(w);
                read_input(&p)
                    .map(|t| (p.clone(), t))
                    .map_err(|e| e.to_string())
            }),
        })
    }

    /// A shipped experiment (`table1-5`), with its weights from the binary.
    pub fn shipped(name: &str) -> Option<Self> {
        Some(Source {
            name: name.to_owned(),
            path: PathBuf::from(format!("experiments/{name}.toml")),
            text: crate::lab::catalog::find(name)?.to_owned(),
            weights: Box::new(crate::lab::catalog::weights),
        })
    }

    /// A file, or a shipped experiment by name when no such file exists:
    /// the one place this choice is made.
    pub fn file_or_shipped(arg: &str) -> Result<Self, ScenarioLoadError> {
        match Source::shipped(arg) {
            Some(s) if !Path::new(arg).exists() => Ok(s),
            _ => Source::file(Path::new(arg)),
        }
    }

    /// The scenario, parsed, completed with its weights files and checked.
    pub fn load(&self) -> Result<Scenario, ScenarioLoadError> {
        Scenario::parse_with(&self.text, &self.path, &*self.weights)
    }
}

/// The `name` field of scenario text, if it has one.
fn named(text: &str) -> Option<String> {
    let doc: toml::Table = text.parse().ok()?;
    doc.get("name")?.as_str().map(str::to_owned)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(path: &Path) -> String {
        match read_input(path) {
            Ok(t) => panic!("{} read: {} bytes", path.display(), t.len()),
            Err(e) => e.to_string(),
        }
    }

    /// A FIFO is refused at once (no writer ever comes), `/dev/zero` and a
    /// directory are refused without reading, and a file past the limit
    /// is refused after reading one byte more than the limit.
    #[test]
    fn special_and_oversized_files_are_refused_without_blocking() {
        let dir = std::env::temp_dir().join(format!("surveil-read-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("f.toml");
        let _ = std::fs::remove_file(&fifo);
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        assert!(made.unwrap().success(), "mkfifo");
        assert_eq!(refused(&fifo), "not a regular file (a FIFO)");
        assert_eq!(
            refused(Path::new("/dev/zero")),
            "not a regular file (a device)"
        );
        assert_eq!(refused(&dir), "not a regular file (a directory)");
        let big = dir.join("big.toml");
        let f = std::fs::File::create(&big).unwrap();
        f.set_len(MAX_INPUT_BYTES + 1).unwrap();
        assert!(refused(&big).starts_with("larger than the 16 MiB"));
        f.set_len(MAX_INPUT_BYTES).unwrap();
        assert_eq!(read_input(&big).unwrap().len() as u64, MAX_INPUT_BYTES);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
