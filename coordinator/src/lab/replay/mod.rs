//! `surveil replay DIR`: one trial of a traced run as one self-contained
//! HTML page that opens from `file://` with no network: the age heat map
//! of the truth beside one agent's belief, the UAVs with their trails and
//! ids, the failure, suspicion and partition events on a timeline, a
//! scrub bar, play/pause, speed and keyboard shortcuts.
//!
//! The page is [`PAGE`] with its script and style inlined and the trial
//! packed by [`pack`]: a JSON header and a base64 blob of typed arrays.
//! The page rebuilds the maps from the sightings and draws them through
//! canvas image data, one pixel a cell, scaled by the canvas.

pub mod pack;

use crate::lab::trace::{Manifest, TraceError};
use base64::Engine;
use serde::Serialize;
use std::path::Path;

/// The page, its script (the data and maps, then the drawing) and its style.
pub const PAGE: &str = include_str!("page.html");
pub const SCRIPT: &str = concat!(include_str!("maps.js"), include_str!("replay.js"));
pub const STYLE: &str = include_str!("replay.css");

/// Which trial to play back.
#[derive(Clone, Debug, Default)]
pub struct ReplayOptions {
    pub trial: u64,
    /// The variant (default: the manifest's first).
    pub variant: Option<String>,
}

/// What the page's header holds beside the blob's sections.
#[derive(Serialize)]
struct Header<'a> {
    scenario: &'a str,
    variant: &'a str,
    trial: u64,
    trials: u32,
    seed: u64,
    ticks: i64,
    warmup: i64,
    uavs: u32,
    lower_bound: f64,
    grid: crate::lab::trace::layout::GridInfo,
    /// One `#rrggbb` per UAV, as the plots colour them.
    colours: Vec<String>,
    belief_maps: &'a [u32],
    beliefs: bool,
    events: Vec<pack::PageEvent>,
    sections: Vec<pack::Section>,
}

/// Writes the replay page of `opts`'s trial of the traced run in `dir`
/// to `out`.
pub fn write(dir: &Path, opts: &ReplayOptions, out: &Path) -> anyhow::Result<()> {
    let html = page(dir, opts)?;
    crate::files::write_atomic(out, html.as_bytes())
}

/// The replay page of `opts`'s trial of the traced run in `dir`.
pub fn page(dir: &Path, opts: &ReplayOptions) -> anyhow::Result<String> {
    let m = Manifest::read(dir)?;
    let variant = match &opts.variant {
        Some(v) if m.variants.contains(v) => v.clone(),
        Some(v) => {
            return Err(TraceError::File {
                path: dir.join(crate::lab::trace::TRACE_DIR),
                reason: format!("--variant {v}: the trace has {}", m.variants.join(", ")),
            }
            .into());
        }
        None => m.variants.first().cloned().unwrap_or_default(),
    };
    if opts.trial >= m.trials as u64 {
        return Err(TraceError::File {
            path: dir.join(crate::lab::trace::TRACE_DIR),
            reason: format!(
                "--trial {}: the trace has trials 0 to {}",
                opts.trial,
                m.trials.saturating_sub(1)
            ),
        }
        .into());
    }
    let t = crate::lab::trace::read_trial(dir, &m, &variant, opts.trial)?;
    let (blob, events) = pack::pack(&t.trace, &t.max_age, m.ticks, m.uavs as usize);
    let header = Header {
        scenario: &m.scenario,
        variant: &variant,
        trial: opts.trial,
        trials: m.trials,
        seed: m.seed,
        ticks: m.ticks,
        warmup: m.warmup,
        uavs: m.uavs,
        lower_bound: m.lower_bound,
        grid: m.grid,
        colours: (0..m.uavs as usize)
            .map(|k| crate::lab::plot::uav_colour_hex(k, m.uavs as usize))
            .collect(),
        belief_maps: &t.trace.beliefs.mapped,
        beliefs: t.trace.beliefs.recorded,
        events,
        sections: blob.sections,
    };
    let json = serde_json::to_string(&header)?.replace("</", "<\\/");
    let data = base64::engine::general_purpose::STANDARD.encode(&blob.bytes);
    let title = format!("{} / {}: trial {}", m.scenario, variant, opts.trial);
    Ok(PAGE
        .replace("{{TITLE}}", &html_escape(&title))
        .replace("{{STYLE}}", STYLE)
        .replace("{{HEADER}}", &json)
        .replace("{{DATA}}", &data)
        .replace("{{SCRIPT}}", SCRIPT))
}

/// Text made safe for HTML.
pub fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
