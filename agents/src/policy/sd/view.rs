//! How replicated SD planners come to fly one plan without a leader.
//!
//! A plan is a pure function of its [`View`]: the sorted members it is
//! made for and the pose each is planned from (plus the one shared
//! planning stream). Agreeing on the view is therefore agreeing on the
//! plan, and the poses are agreed by handing the view around instead of
//! each agent using the poses *it* last heard, which differ under loss.
//!
//! **Proposing.** An agent proposes a view only when its own belief
//! changed at this tick (a peer declared failed, heard for the first
//! time, or heard again), when it has no view yet, or when the view it
//! holds leaves it out (it knows it is alive) — and only if the members
//! it believes in differ from the view's. The proposal holds those
//! members, the peers' poses as it last heard them and its own pose as
//! the peers heard it, under epoch `1 +` the highest epoch it has seen.
//! With perfect links every live agent sees the same change at the same
//! tick and holds the same poses, so all propose the same view at once
//! and agree without a message more.
//!
//! **Adopting.** Every `PeerUpdate` carries the sender's [`ViewId`]
//! (epoch, hash). A view *beats* another when its epoch is higher, or
//! equal with a lower hash: a total order on views that every agent
//! evaluates alike. An agent adopts any view it hears in full that beats
//! its own. It sends its whole view only when it heard a peer whose view
//! its own beats, so a view crosses each link once per change, not every
//! tick, and a swarm in agreement sends 16 bytes of it per update.
//!
//! **Why it converges.** Proposals happen only on belief changes; once
//! links recover, beliefs settle (live peers are heard, the dead stay
//! declared) and proposals stop. From then on the best view in a
//! connected group can only spread: a neighbour on a worse view shows
//! its id, the holder answers with the whole view, the neighbour adopts
//! it, and nothing ever replaces the best view, because only a proposal
//! can beat it. Adopting never triggers a proposal by itself (except for
//! an agent left out), which is what keeps two agents with different
//! beliefs from outbidding each other forever.

use surveil_world::Pose;
use surveil_world::messages::{PeerUpdate, UavId, View, ViewId};

/// Whether view `a` beats view `b`: higher epoch, then lower hash.
pub fn beats(a: ViewId, b: ViewId) -> bool {
    a.epoch > b.epoch || (a.epoch == b.epoch && a.hash < b.hash)
}

/// One agent's side of the agreement rule.
#[derive(Clone, Debug)]
pub struct Agreement {
    /// Adopt views heard that beat the own: the rule. Off, each agent
    /// keeps to its own proposals.
    adopt: bool,
    current: Option<View>,
    current_id: ViewId,
    /// Highest epoch in any view seen, own or heard.
    max_epoch: u64,
    /// The best whole view heard at this tick that beats the own.
    offered: Option<(ViewId, View)>,
    /// The view ids heard at this tick.
    heard: Vec<ViewId>,
}

impl Agreement {
    pub fn new(adopt: bool) -> Self {
        Self {
            adopt,
            current: None,
            current_id: ViewId::NONE,
            max_epoch: 0,
            offered: None,
            heard: vec![],
        }
    }

    pub fn current(&self) -> Option<&View> {
        self.current.as_ref()
    }

    pub fn current_id(&self) -> ViewId {
        self.current_id
    }

    /// A peer's update: its view id, and its whole view if it sent one.
    pub fn hear(&mut self, u: &PeerUpdate) {
        if u.view == ViewId::NONE {
            return;
        }
        self.heard.push(u.view);
        self.max_epoch = self.max_epoch.max(u.view.epoch);
        let Some(v) = u.full_view.as_ref().filter(|_| self.adopt) else {
            return;
        };
        let id = v.id();
        let better_than_offered = self.offered.as_ref().is_none_or(|(o, _)| beats(id, *o));
        if beats(id, self.current_id) && better_than_offered {
            self.offered = Some((id, v.clone()));
        }
    }

    /// Adopts the best view offered at this tick, if any beats the own;
    /// returns whether it did.
    pub fn adopt_offered(&mut self) -> bool {
        match self.offered.take() {
            Some((id, v)) if beats(id, self.current_id) => {
                self.install(v);
                true
            }
            _ => false,
        }
    }

    /// Proposes a view of `members` (sorted) planned from `poses`.
    pub fn propose(&mut self, members: Vec<UavId>, poses: Vec<Pose>) {
        let epoch = self.max_epoch + 1;
        self.install(View {
            epoch,
            members,
            poses,
        });
    }

    fn install(&mut self, v: View) {
        self.current_id = v.id();
        self.max_epoch = self.max_epoch.max(v.epoch);
        self.current = Some(v);
    }

    /// What to tell the peers after this tick: the own view id, and the
    /// whole view if a peer heard at this tick is on a view it beats.
    pub fn gossip(&mut self) -> (ViewId, Option<View>) {
        let behind = self.heard.iter().any(|&h| beats(self.current_id, h));
        self.heard.clear();
        self.offered = None;
        let full = if behind { self.current.clone() } else { None };
        (self.current_id, full)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view(epoch: u64, members: &[UavId]) -> View {
        View {
            epoch,
            members: members.to_vec(),
            poses: vec![Pose::default(); members.len()],
        }
    }

    fn update(from: UavId, v: &View, full: bool) -> PeerUpdate {
        PeerUpdate {
            t: 0,
            from,
            pose: Pose::default(),
            seen: vec![],
            passed: vec![],
            plan_hash: 0,
            view: v.id(),
            full_view: full.then(|| v.clone()),
        }
    }

    #[test]
    fn higher_epoch_wins_then_lower_hash() {
        let (a, b) = (view(2, &[0, 1]), view(2, &[0, 1, 2]));
        let (lo, hi) = if a.id().hash < b.id().hash {
            (a, b)
        } else {
            (b, a)
        };
        assert!(beats(lo.id(), hi.id()) && !beats(hi.id(), lo.id()));
        assert!(beats(view(3, &[5]).id(), lo.id()));
        assert!(beats(view(1, &[0]).id(), ViewId::NONE));
        assert!(!beats(lo.id(), lo.id()));
    }

    #[test]
    fn a_better_view_is_adopted_only_in_full_and_a_worse_one_answered() {
        let mut g = Agreement::new(true);
        g.propose(vec![0, 1], vec![Pose::default(); 2]);
        let mine = g.current_id();
        assert_eq!(mine.epoch, 1);
        let better = view(4, &[0]);
        g.hear(&update(1, &better, false));
        assert!(!g.adopt_offered(), "an id alone cannot be adopted");
        let (id, full) = g.gossip();
        assert_eq!((id, full), (mine, None), "the peer is ahead, not behind");
        g.hear(&update(1, &better, true));
        assert!(g.adopt_offered());
        assert_eq!(g.current_id(), better.id());
        // A peer behind gets the whole view; the next proposal outbids all.
        g.hear(&update(2, &view(1, &[0, 1]), false));
        assert_eq!(g.gossip().1, Some(better.clone()));
        g.propose(vec![0, 1], vec![Pose::default(); 2]);
        assert_eq!(g.current_id().epoch, 5);
        // Switched off, nothing heard is adopted.
        let mut off = Agreement::new(false);
        off.hear(&update(1, &better, true));
        assert!(!off.adopt_offered() && off.current().is_none());
    }
}
