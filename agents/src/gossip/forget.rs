//! When a crashed member leaves the digests.

use surveil_world::Tick;
use surveil_world::comms::CommsSpec;
use surveil_world::link::Silence;

/// When a long-silent member leaves the digests (crashed peers would
/// otherwise be listed for ever, their bytes growing with the failures
/// seen, as van Renesse et al.'s member lists drop a failed member after
/// `T_cleanup`). A digest vouches by omission, so a receiver must not read
/// a forgotten member's absence as news of it: receivers stop trusting
/// absences at `trust` (`suspect_max`: the member is declared by then,
/// in touch or not), senders leave it out only at `leave`, `trust` plus
/// the longest chain's latency `(roster − 1)(1 + delay)` later. A
/// receiver that still trusts an absence then has news of the member
/// fresher than the sender's by more than that, news the sender would
/// have had from it unless every path from it was silent that long: never
/// on perfect links, with the chance [`Silence::chance`] of hundreds of
/// ticks under independent or bursty loss. That needs the agents to keep
/// hearing each other's news, which a
/// channel that can cut the swarm apart for any time (a range, a
/// partition) does not promise: after a long cut a sender that forgot a
/// member could meet a receiver that still heard of it lately, and its
/// omission would read as a vouch. There nobody is forgotten.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Forget {
    pub(super) trust: Tick,
    pub(super) leave: Tick,
}

impl Forget {
    pub(super) fn of(comms: &CommsSpec, roster: usize) -> Option<Self> {
        if Silence::of(comms) == Silence::Unbounded {
            return None;
        }
        let trust = comms.suspect_max() as Tick;
        let chain = roster.saturating_sub(1) as Tick * (1 + comms.delay as Tick);
        Some(Self {
            trust,
            leave: 2 * trust + chain,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `leave` is `trust` plus `trust` plus the longest chain's latency,
    /// `(roster − 1)(1 + delay)`: with a delay, the chain term is the
    /// product (with none, `× (1 + 0)` hides a wrong operator).
    #[test]
    fn a_member_is_left_out_a_chain_latency_after_absences_stop_counting() {
        let comms = CommsSpec {
            suspect_after: 10,
            suspect_max: Some(40),
            delay: 3,
            ..CommsSpec::default()
        };
        let f = Forget::of(&comms, 5).expect("perfect links bound silence");
        assert_eq!(f.trust, 40);
        assert_eq!(f.leave, 2 * 40 + 4 * (1 + 3));
        let alone = Forget::of(&comms, 1).unwrap();
        assert_eq!(alone.leave, 80, "no chain in a swarm of one");
    }
}
