//! Progress bars for long work (trials, tuning generations, sweep points).
//! They draw on stderr and hide themselves when it is not a terminal, so
//! piped and `--json` output stays clean.

use indicatif::{ProgressBar, ProgressStyle};

/// A bar of `len` steps named `prefix`, counting `unit`; hidden when
/// `show` is false.
pub fn bar(show: bool, len: u64, prefix: &str, unit: &str) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template(&format!(
            "{{prefix}} [{{bar:30}}] {{pos}}/{{len}} {unit} ({{eta}} left) {{msg}}"
        ))
        .expect("static template")
        .progress_chars("=> "),
    );
    bar.set_prefix(prefix.to_owned());
    bar
}
