//! The records a tick's digests asked for.

use surveil_world::Tick;
use surveil_world::messages::UavId;

/// The records asked for at one tick, without duplicates, handed out in
/// `(origin, tick)` order: a 128-tick bit mask per origin, and a list for
/// the rare ask outside it.
#[derive(Clone, Debug)]
pub(super) struct Wanted {
    base: Option<Tick>,
    masks: Vec<u128>,
    other: Vec<(UavId, Tick)>,
}

impl Wanted {
    pub(super) fn new(roster: usize) -> Self {
        Self {
            base: None,
            masks: vec![0; roster],
            other: vec![],
        }
    }

    /// `origin`'s records of `due − i` for every bit `i` of `gaps`, and of
    /// every tick of `from..=to`.
    pub(super) fn ask(&mut self, origin: UavId, due: Tick, gaps: u64, from: Tick, to: Tick) {
        let base = *self.base.get_or_insert(due - 64);
        let Some(mask) = self.masks.get_mut(origin as usize) else {
            return;
        };
        let fits = |t: Tick| (0..128).contains(&(t - base));
        if base == due - 64 {
            // Bit `i` of the gaps is tick `due − i`, bit `64 − i` here.
            *mask |= (gaps.reverse_bits() as u128) << 1;
        } else {
            for i in (0..64).filter(|&i| gaps >> i & 1 == 1) {
                match due - i {
                    t if fits(t) => *mask |= 1 << (t - base),
                    t => self.other.push((origin, t)),
                }
            }
        }
        if from > to {
            return;
        }
        if fits(from) && fits(to) {
            let width = (to - from + 1) as u32;
            let run = if width >= 128 {
                u128::MAX
            } else {
                (1u128 << width) - 1
            };
            *mask |= run << (from - base);
            return;
        }
        for t in from..=to {
            if fits(t) {
                *mask |= 1 << (t - base);
            } else {
                self.other.push((origin, t));
            }
        }
    }

    /// Every ask, once, by origin then tick.
    #[cfg(test)]
    pub(super) fn asks(&self) -> Vec<(UavId, Tick)> {
        let mut out = vec![];
        self.asks_within(|_| (Tick::MIN, Tick::MAX), &mut out);
        out
    }

    /// Into `out` (emptied first), every ask of a tick in `within(origin)`
    /// (both ends included), once, by origin then tick: the records an
    /// agent can hold are those of its window and no fresher than its news
    /// of the origin, so the rest need not even be listed.
    pub(super) fn asks_within(
        &self,
        within: impl Fn(UavId) -> (Tick, Tick),
        out: &mut Vec<(UavId, Tick)>,
    ) {
        out.clear();
        let base = self.base.unwrap_or(0);
        for (o, &m) in self.masks.iter().enumerate() {
            if m == 0 {
                continue;
            }
            let (lo, hi) = within(o as UavId);
            if hi < lo || hi < base || lo > base + 127 {
                continue;
            }
            // Bits `k` of ticks `base + k` in `lo..=hi`.
            let k0 = lo.saturating_sub(base).max(0) as u32;
            let k1 = hi.saturating_sub(base).min(127) as u32;
            let upto = if k1 == 127 {
                u128::MAX
            } else {
                (1u128 << (k1 + 1)) - 1
            };
            let mut bits = m & upto & !((1u128 << k0) - 1);
            while bits != 0 {
                let k = bits.trailing_zeros();
                bits &= bits - 1;
                out.push((o as UavId, base + k as Tick));
            }
        }
        if !self.other.is_empty() {
            out.extend(self.other.iter().copied().filter(|&(o, t)| {
                let (lo, hi) = within(o);
                (lo..=hi).contains(&t)
            }));
            out.sort_unstable();
            out.dedup();
        }
    }

    pub(super) fn clear(&mut self) {
        self.base = None;
        self.masks.iter_mut().for_each(|m| *m = 0);
        self.other.clear();
    }
}
