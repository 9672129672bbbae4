//! One trial's trace packed for the page: a JSON header (sizes, names,
//! events) and one little-endian binary blob of typed arrays, each
//! 4-byte aligned, that the page views without copying.
//!
//! The page rebuilds every age map from sightings (no map per tick is
//! stored): the truth from the sightings grouped by stamp, an agent's
//! belief from its `learned` rows grouped by tick. A trial of `T` ticks
//! and `m` UAVs costs `16·T·m` bytes of poses and targets, 4 bytes per
//! sighting and 8 per learned cell.

use serde::Serialize;
use surveil_world::Tick;
use surveil_world::trace::{EventKind, Trace};

/// One section of the blob: its name, element type and byte range.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Section {
    pub name: String,
    /// `f32`, `u32`, `i32` or `u8`.
    pub ty: &'static str,
    pub offset: usize,
    pub len: usize,
}

/// An event as the page's timeline shows it.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct PageEvent {
    pub tick: Tick,
    pub kind: &'static str,
    pub uav: Option<u32>,
    pub by: Option<u32>,
    pub detail: String,
}

/// The blob and the index of its sections.
#[derive(Default)]
pub struct Blob {
    pub bytes: Vec<u8>,
    pub sections: Vec<Section>,
}

impl Blob {
    fn push(&mut self, name: &str, ty: &'static str, data: &[u8], len: usize) {
        while !self.bytes.len().is_multiple_of(4) {
            self.bytes.push(0);
        }
        self.sections.push(Section {
            name: name.to_owned(),
            ty,
            offset: self.bytes.len(),
            len,
        });
        self.bytes.extend_from_slice(data);
    }

    fn f32s(&mut self, name: &str, v: impl IntoIterator<Item = f32>) {
        let data: Vec<u8> = v.into_iter().flat_map(f32::to_le_bytes).collect();
        let n = data.len() / 4;
        self.push(name, "f32", &data, n);
    }

    fn u32s(&mut self, name: &str, v: impl IntoIterator<Item = u32>) {
        let data: Vec<u8> = v.into_iter().flat_map(u32::to_le_bytes).collect();
        let n = data.len() / 4;
        self.push(name, "u32", &data, n);
    }

    fn i32s(&mut self, name: &str, v: impl IntoIterator<Item = i32>) {
        let data: Vec<u8> = v.into_iter().flat_map(i32::to_le_bytes).collect();
        let n = data.len() / 4;
        self.push(name, "i32", &data, n);
    }

    fn u8s(&mut self, name: &str, v: Vec<u8>) {
        let n = v.len();
        self.push(name, "u8", &v, n);
    }
}

/// A tick as the page's 32-bit arrays hold it (runs are capped at 10⁸
/// ticks and initial ages at `u32::MAX − ticks`; a value beyond `i32` is
/// clamped, which only an absurd initial age reaches).
fn t32(t: Tick) -> i32 {
    t.clamp(i32::MIN as Tick, i32::MAX as Tick) as i32
}

/// Start offsets of `keys` (sorted, in `0..=last`) grouped by key:
/// `out[k]..out[k + 1]` are the rows of key `k`.
fn offsets(keys: impl Iterator<Item = Tick>, last: Tick) -> Vec<u32> {
    let mut counts = vec![0u32; last as usize + 2];
    for k in keys {
        counts[k.clamp(0, last) as usize + 1] += 1;
    }
    for i in 1..counts.len() {
        counts[i] += counts[i - 1];
    }
    counts
}

/// Packs a trial of `ticks` ticks and `uavs` UAVs: poses, targets and
/// alive flags per (tick, uav); sightings by stamp; the initial map; the
/// true and believed max-age series; each followed agent's learned cells
/// by tick; lost updates and plan disagreement per tick.
pub fn pack(trace: &Trace, max_age: &[Tick], ticks: Tick, uavs: usize) -> (Blob, Vec<PageEvent>) {
    let mut blob = Blob::default();
    let u = &trace.uavs;
    let rows = ticks as usize * uavs;
    // Rows come in (tick, uav) order, one per UAV a tick.
    let at = |i: usize, v: &[f64]| v.get(i).copied().unwrap_or(f64::NAN) as f32;
    blob.f32s("pos", (0..rows).flat_map(|i| [at(i, &u.x), at(i, &u.y)]));
    blob.f32s(
        "target",
        (0..rows).flat_map(|i| [at(i, &u.target_x), at(i, &u.target_y)]),
    );
    blob.u8s(
        "alive",
        (0..rows)
            .map(|i| u.alive.get(i).copied().unwrap_or(false) as u8)
            .collect(),
    );
    // Sightings by stamp (0..=ticks); the world credits in stamp order
    // within a tick but `end` credits run one ahead, so sort.
    let s = &trace.sightings;
    let mut order: Vec<usize> = (0..s.len()).collect();
    order.sort_by_key(|&i| s.tick[i]);
    blob.u32s("sight_start", offsets(s.tick.iter().copied(), ticks));
    blob.u32s("sight_cell", order.iter().map(|&i| s.cell[i]));
    blob.u32s("initial_cell", trace.initial.iter().map(|&(c, _)| c));
    blob.i32s("initial_seen", trace.initial.iter().map(|&(_, t)| t32(t)));
    blob.i32s("max_age", max_age.iter().map(|&a| t32(a)));
    let b = &trace.beliefs;
    if b.recorded {
        let mut belief = vec![0i32; uavs * ticks as usize];
        for i in 0..b.max_age.tick.len() {
            let (t, k) = (b.max_age.tick[i], b.max_age.uav[i] as usize);
            if (0..ticks).contains(&t) && k < uavs {
                belief[k * ticks as usize + t as usize] = t32(b.max_age.max_age[i]);
            }
        }
        blob.i32s("belief_max_age", belief);
    }
    for &agent in &b.mapped {
        let l = &b.learned;
        let rows: Vec<usize> = (0..l.tick.len()).filter(|&i| l.uav[i] == agent).collect();
        let name = format!("learned_{agent}");
        blob.u32s(
            &format!("{name}_start"),
            offsets(rows.iter().map(|&i| l.tick[i]), ticks),
        );
        blob.u32s(&format!("{name}_cell"), rows.iter().map(|&i| l.cell[i]));
        blob.i32s(
            &format!("{name}_seen"),
            rows.iter().map(|&i| t32(l.seen[i])),
        );
    }
    let mut lost = vec![0u32; ticks as usize];
    let mut events = vec![];
    for e in &trace.events {
        match e.kind {
            EventKind::Lost => {
                if let Some(x) = lost.get_mut(e.tick as usize) {
                    *x += e.count;
                }
            }
            kind => events.push(PageEvent {
                tick: e.tick,
                kind: kind.name(),
                uav: e.uav,
                by: e.by,
                detail: e.detail.clone(),
            }),
        }
    }
    blob.u32s("lost", lost);
    // Plans disagree at a tick when the answered commands carry more than
    // one plan hash.
    let mut disagree = vec![0u8; ticks as usize];
    for (t, d) in disagree.iter_mut().enumerate() {
        let hashes = (t * uavs..(t + 1) * uavs)
            .filter(|&i| u.answered.get(i).copied().unwrap_or(false))
            .map(|i| u.plan_hash[i]);
        let mut first = None;
        for h in hashes {
            match first {
                None => first = Some(h),
                Some(f) if f != h => *d = 1,
                _ => {}
            }
        }
    }
    blob.u8s("disagree", disagree);
    (blob, events)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_group_sorted_keys() {
        assert_eq!(offsets([0, 0, 2, 3].into_iter(), 3), vec![0, 2, 2, 3, 4]);
        assert_eq!(offsets(std::iter::empty(), 1), vec![0, 0, 0]);
    }
}
