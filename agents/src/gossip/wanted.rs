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
    pub(super) fn asks(&self) -> Vec<(UavId, Tick)> {
        let base = self.base.unwrap_or(0);
        let mut out: Vec<(UavId, Tick)> = vec![];
        for (o, &m) in self.masks.iter().enumerate() {
            let mut bits = m;
            while bits != 0 {
                let k = bits.trailing_zeros();
                bits &= bits - 1;
                out.push((o as UavId, base + k as Tick));
            }
        }
        if !self.other.is_empty() {
            out.extend_from_slice(&self.other);
            out.sort_unstable();
            out.dedup();
        }
        out
    }

    pub(super) fn clear(&mut self) {
        self.base = None;
        self.masks.iter_mut().for_each(|m| *m = 0);
        self.other.clear();
    }
}
