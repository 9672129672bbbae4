//! One origin's records kept by an agent, to re-send or relay.

use surveil_world::grid::CellId;
use surveil_world::{Pose, Tick};

/// One update's own part, kept to re-send or relay.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Held {
    pub(super) t: Tick,
    pub(super) pose: Pose,
    pub(super) seen: Vec<CellId>,
    pub(super) passed: Vec<CellId>,
    /// When this agent last sent it (`Tick::MIN`: never).
    pub(super) sent: Tick,
}

/// One origin's records kept, slot `t mod len` for tick `t`. Slots are
/// allocated as ticks reach them, so memory follows the ticks a run has
/// had (its traffic), not the span a long `delay` asks for: a 100-tick run
/// with `delay = 999999` holds 100 slots an origin, not two million.
///
/// `top` is the latest tick kept and bit `i` of `have` says whether the
/// slot of `top − i` holds that tick (`i < min(len, 64)`: those ticks
/// have distinct slots), so that a digest's gaps are a few bit operations,
/// not a look at every slot of the window for every member every tick.
#[derive(Clone, Debug)]
pub(super) struct Ring {
    len: usize,
    pub(super) slots: Vec<Option<Held>>,
    pub(super) top: Tick,
    have: u64,
}

impl Ring {
    pub(super) fn new(len: usize) -> Self {
        Self {
            len,
            slots: vec![],
            top: Tick::MIN,
            have: 0,
        }
    }

    /// Bits of `have` that mean something: `min(len, 64)`.
    fn width_mask(&self) -> u64 {
        match self.len {
            0..64 => (1u64 << self.len) - 1,
            _ => u64::MAX,
        }
    }

    /// Tick `t` was just written into its slot.
    pub(super) fn mark(&mut self, t: Tick) {
        if self.top == Tick::MIN || t > self.top {
            let shift = if self.top == Tick::MIN {
                64
            } else {
                t - self.top
            };
            self.have = if shift >= 64 { 0 } else { self.have << shift };
            self.top = t;
            self.have |= 1;
        } else if self.top - t < 64 {
            self.have |= 1 << (self.top - t);
        }
        self.have &= self.width_mask();
    }

    pub(super) fn index(&self, t: Tick) -> usize {
        t.rem_euclid(self.len as Tick) as usize
    }

    #[cfg(test)]
    pub(super) fn get(&self, t: Tick) -> Option<&Held> {
        let slot = self.slots.get(self.index(t))?;
        slot.as_ref().filter(|h| h.t == t)
    }

    pub(super) fn get_mut(&mut self, t: Tick) -> Option<&mut Held> {
        let i = self.index(t);
        let slot = self.slots.get_mut(i)?;
        slot.as_mut().filter(|h| h.t == t)
    }

    /// The slot of tick `t`, allocated (empty) if no tick reached it yet.
    pub(super) fn slot(&mut self, t: Tick) -> &mut Option<Held> {
        let i = self.index(t);
        if i >= self.slots.len() {
            self.slots.resize(i + 1, None);
        }
        &mut self.slots[i]
    }

    /// Bits `first..last` (`last ≤ 64`): bit `i` set where the record of
    /// `due − i` is not kept.
    pub(super) fn missing(&self, due: Tick, first: Tick, last: Tick) -> u64 {
        let span = match last {
            64 => u64::MAX,
            _ => (1u64 << last) - 1,
        } & !((1u64 << first) - 1);
        if self.top == Tick::MIN {
            return span;
        }
        // Tick `due − i` is `top − (i − d)`: kept where that bit of `have`
        // is set (`i − d < last ≤ min(len, 64)`, the window being shorter
        // than the ring: inside `have`'s width), missing where it is not
        // or where it is later than `top`.
        let d = due - self.top;
        if d >= 0 {
            let have = if d >= 64 { 0 } else { self.have << d };
            return !have & span;
        }
        self.missing_by_slots(due, first, last)
    }

    /// [`Ring::missing`] by a look at every slot: records kept later than
    /// `due` (which `have` does not place), and the reference in tests.
    pub(super) fn missing_by_slots(&self, due: Tick, first: Tick, last: Tick) -> u64 {
        let mut gaps = 0;
        // Slot of `due − i`, stepped down instead of divided for each tick.
        let mut slot = self.index(due - first);
        for i in first..last {
            let t = due - i;
            let held = self.slots.get(slot).and_then(Option::as_ref);
            if held.is_none_or(|h| h.t != t) {
                gaps |= 1 << i;
            }
            slot = slot.checked_sub(1).unwrap_or(self.len - 1);
        }
        gaps
    }
}
