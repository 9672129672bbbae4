//! Helpers for the figure tests: a private scratch folder and checks of
//! the two files a figure writes.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};

/// A fresh folder under the system temp directory, removed on drop.
pub struct Scratch(pub PathBuf);

impl Scratch {
    pub fn new(test: &str) -> Self {
        static NEXT: AtomicU32 = AtomicU32::new(0);
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("surveil-plot-{test}-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("create scratch folder");
        Self(dir)
    }

    pub fn stem(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Width and height from a PNG's IHDR chunk, after checking the signature.
pub fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert!(bytes.len() > 24, "PNG too short: {} bytes", bytes.len());
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR", "first chunk is not IHDR");
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

/// Checks that `<stem>.png` has `size` and `<stem>.svg` holds every text
/// of `texts` (the title proves the font loaded: layout needs it).
pub fn check_outputs(stem: &Path, size: (u32, u32), texts: &[&str]) {
    let png = std::fs::read(super::with_ext(stem, "png")).expect("read PNG");
    assert_eq!(png_size(&png), size);
    let svg = std::fs::read_to_string(super::with_ext(stem, "svg")).expect("read SVG");
    assert!(svg.starts_with("<svg"), "SVG does not start with <svg");
    for t in texts {
        assert!(svg.contains(t), "SVG lacks the text {t:?}");
    }
}

/// Where to write a copy of figure `name` for looking at it by eye: the
/// folder named by `SURVEIL_PLOT_CHECK`, when that variable is set.
pub fn keep_for_eyes(name: &str) -> Option<PathBuf> {
    std::env::var_os("SURVEIL_PLOT_CHECK").map(|dir| PathBuf::from(dir).join(name))
}
