//! How replicated planners (SD's partition, the cyclic spacing) come to
//! fly one plan without a leader.
//!
//! A plan is a pure function of its [`View`]: the members it is made for
//! (sorted, but for a hand-over's: see below), the pose each is planned
//! from and the tick the plan counts from (plus, for SD, the one shared
//! planning stream). Agreeing on the view is therefore agreeing on the
//! plan, and the poses are agreed by handing the view around instead of
//! each agent using the poses *it* last heard, which differ under loss.
//!
//! **The first view** is every member the agent believes alive (with the
//! gossip detector: the whole roster) planned from its start pose, the
//! update of tick 0, at epoch 1. The planner waits until it holds every
//! one (relayed if its own link lost them), so every agent makes the same
//! view whenever it gets there; after `patience` ticks it plans with the
//! poses it has.
//!
//! **Changes.** An agent proposes a view only when its belief changed at
//! this tick (a peer declared failed, heard for the first time, or heard
//! again), or when the view it holds leaves it out (it knows it is
//! alive), and the members it believes in differ from the view's. With the
//! gossip detector a change needs the connected swarm's evidence (a peer
//! is declared when nobody the agent hears has heard it), and every
//! connected agent sees it at the same tick: the freshest news of a peer
//! is the same in all of them once the digests have crossed. So the
//! proposal is made from inputs they all hold: epoch `1 +` the highest
//! seen, and
//! - for a member set some view was made for before: that view's poses
//!   and tick (a false suspicion taken back, or a partition healed, gives
//!   back the plan flown before it, and costs no new plan);
//! - after a member left: every member's pose at the *settled* tick, a
//!   few ticks back, whose updates every connected agent has heard,
//!   relays included ([`SETTLE`]);
//! - after a member joined: the latest poses (those just heard; the
//!   joining member's older ones were not heard by the others).
//!
//! **Hand-overs** (with an energy model only, [`Heard::hand_over`]): when
//! a change takes as many members out as it brings in (a UAV leaving for
//! its base at the tick the spare that relieves it is first heard), the
//! proposal is the current view with each leaver's entry taken by a
//! joiner ([`substitution`]): same poses, same tick, the joiner at the
//! leaver's index. A plan is a function of the view's entries in order
//! (SD's GA and assignment, the cyclic slots), so every agent makes the
//! old plan again with the joiner in the leaver's place: the relief flies
//! the leaver's rectangle or slot and nobody else moves. Such a view's
//! members are therefore not always sorted; views are compared and kept
//! by their member *set* ([`same_members`]).
//!
//! **Adopting.** Every `PeerUpdate` carries the sender's [`ViewId`]
//! (epoch, hash). A view *beats* another when its epoch is higher, or
//! equal with a lower hash: a total order on views that every agent
//! evaluates alike. An agent adopts any view it hears in full that beats
//! its own. It sends its whole view only when it heard a peer whose view
//! its own beats, so a view crosses each link once per change, not every
//! tick, and a swarm in agreement sends 17 bytes of it per update. Where
//! agents proposed different views (they heard different things), this
//! brings every connected agent to the best one.
//!
//! **Why it converges.** Proposals happen only on belief changes; once
//! links recover, beliefs settle (live peers are heard, the dead stay
//! declared) and proposals stop. From then on the best view in a
//! connected group can only spread: a neighbour on a worse view shows
//! its id, the holder answers with the whole view, the neighbour adopts
//! it, and nothing ever replaces the best view, because only a proposal
//! can beat it. Adopting never triggers a proposal by itself (except for
//! an agent left out, whose proposal puts it back), which is what keeps
//! two agents with different beliefs from outbidding each other forever.

use crate::decide::Heard;
use std::collections::BTreeMap;
use surveil_world::messages::{PeerUpdate, UavId, View, ViewId};
use surveil_world::{Pose, Tick};

/// Ticks between the latest tick an agent can have heard and the
/// *settled* tick a view is made from after a member left: 4. A record
/// lost on its own link is asked for in the next digest and relayed the
/// tick after, so two ticks suffice when one relay path works; four leave
/// room for a second try under 30 % loss (a record still missing after
/// two tries: about 0.3⁴ ≈ 1 % a link with one relay, far less with
/// several).
pub const SETTLE: Tick = 4;

/// The views kept by member set, for reuse: 16, far more member sets than
/// the failures and partitions of any shipped scenario make.
pub const HISTORY: usize = 16;

/// The first view's inputs at `now`: every member believed alive with its
/// start pose, once all are held; from `patience` on, the members with
/// any pose heard, each with its start pose or else its latest. `None`:
/// keep waiting.
pub fn first_view(h: &Heard, now: Tick) -> Option<(Vec<UavId>, Vec<Pose>)> {
    let starts: Option<Vec<Pose>> = h.alive.iter().map(|&u| h.poses.start(u)).collect();
    if let Some(poses) = starts {
        return Some((h.alive.to_vec(), poses));
    }
    if now < h.patience {
        return None;
    }
    let (members, poses) = h
        .alive
        .iter()
        .filter_map(|&u| {
            let p = h.poses.start(u).or_else(|| h.poses.at(u, h.latest))?;
            Some((u, p))
        })
        .unzip();
    Some((members, poses))
}

/// The members a new view is for: those believed alive whose pose has
/// been heard, sorted.
pub fn members(h: &Heard) -> Vec<UavId> {
    h.alive
        .iter()
        .copied()
        .filter(|&u| h.poses.at(u, h.latest).is_some())
        .collect()
}

/// The tick a new view's poses are taken at: the latest after a member
/// joined, the settled one otherwise (see the module notes).
pub fn basis(h: &Heard) -> Tick {
    if h.joined { h.latest } else { h.settled }
}

/// Whether two member lists hold the same members, in any order.
pub fn same_members(a: &[UavId], b: &[UavId]) -> bool {
    a.len() == b.len() && sorted(a) == sorted(b)
}

fn sorted(a: &[UavId]) -> Vec<UavId> {
    let mut v = a.to_vec();
    v.sort_unstable();
    v
}

/// The members of a hand-over from view members `current` to the sorted
/// `members` now believed alive: when as many left as joined (at least
/// one), `current` with each leaver's entry taken by a joiner: by its
/// own relief when `pairs` (`(relief, leaver)`, as endurance paired
/// them) names a joiner for it, else by the lowest joiner left, leavers
/// in index order; `None` otherwise. (Without the pairs, two leavers
/// declared at one tick could swap reliefs: each relief flies to its own
/// leaver's place, and would then cross to the other's.)
pub fn substitution(
    current: &[UavId],
    members: &[UavId],
    pairs: &[(UavId, UavId)],
) -> Option<Vec<UavId>> {
    let joiners: Vec<UavId> = members
        .iter()
        .copied()
        .filter(|u| !current.contains(u))
        .collect();
    let leavers: Vec<UavId> = current
        .iter()
        .copied()
        .filter(|u| !members.contains(u))
        .collect();
    if leavers.is_empty() || leavers.len() != joiners.len() {
        return None;
    }
    let mut free = joiners.clone();
    let own: Vec<Option<UavId>> = leavers
        .iter()
        .map(|&l| {
            let r = pairs.iter().find(|p| p.1 == l && joiners.contains(&p.0))?.0;
            free.retain(|&j| j != r);
            Some(r)
        })
        .collect();
    let mut rest = free.into_iter();
    let mut next = leavers.iter().zip(own);
    let out = current
        .iter()
        .map(|&u| match members.contains(&u) {
            true => u,
            false => {
                let (_, own) = next.next().expect("one entry per leaver");
                own.or_else(|| rest.next())
                    .expect("as many joiners as leavers")
            }
        })
        .collect();
    Some(out)
}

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
    /// Propose a member set's old view again. Off, every proposal takes
    /// the poses given.
    reuse: bool,
    current: Option<View>,
    current_id: ViewId,
    /// Highest epoch in any view seen, own or heard.
    max_epoch: u64,
    /// The best whole view heard at this tick that beats the own.
    offered: Option<(ViewId, View)>,
    /// The view ids heard at this tick.
    heard: Vec<ViewId>,
    /// The last view installed for each member set (sorted).
    history: BTreeMap<Vec<UavId>, View>,
}

impl Agreement {
    pub fn new(adopt: bool, reuse: bool) -> Self {
        Self {
            adopt,
            reuse,
            current: None,
            current_id: ViewId::NONE,
            max_epoch: 0,
            offered: None,
            heard: vec![],
            history: BTreeMap::new(),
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

    /// Proposes a view of `members` (sorted) planned from `poses` at
    /// `at`, under the next epoch; a member set some view was made for
    /// before takes that view's members, poses and tick instead. The
    /// members too: a hand-over view lists them in substitution order
    /// (the relief at its leaver's index), and its poses follow that
    /// order, so the sorted set with the old poses would plan each UAV
    /// from another's pose.
    pub fn propose(&mut self, members: Vec<UavId>, poses: Vec<Pose>, at: Tick) {
        let epoch = self.max_epoch + 1;
        let old = self.history.get(&members).filter(|_| self.reuse);
        let (members, poses, at) = match old {
            Some(old) => (old.members.clone(), old.poses.clone(), old.at),
            None => (members, poses, at),
        };
        self.install(View {
            epoch,
            at,
            members,
            poses,
        });
    }

    /// Proposes the hand-over view of `members` (from [`substitution`]
    /// of the current view's): the current view's poses and tick under
    /// the next epoch, never an old view of that member set, which would
    /// bring its own plan back.
    pub fn hand_over(&mut self, members: Vec<UavId>) {
        let Some(cur) = self.current.as_ref() else {
            return;
        };
        let view = View {
            epoch: self.max_epoch + 1,
            at: cur.at,
            members,
            poses: cur.poses.clone(),
        };
        self.install(view);
    }

    /// Whether a view was made for exactly `members` before (and would
    /// be proposed again).
    pub fn planned_before(&self, members: &[UavId]) -> bool {
        self.reuse && self.history.contains_key(members)
    }

    /// Installs the first view (epoch 1): every agent that makes it from
    /// the same inputs names it alike.
    pub fn genesis(&mut self, members: Vec<UavId>, poses: Vec<Pose>, at: Tick) {
        self.install(View {
            epoch: 1,
            at,
            members,
            poses,
        });
    }

    fn install(&mut self, v: View) {
        self.current_id = v.id();
        self.max_epoch = self.max_epoch.max(v.epoch);
        let key = sorted(&v.members);
        if self.history.len() >= HISTORY && !self.history.contains_key(&key) {
            let oldest = self
                .history
                .iter()
                .min_by_key(|(_, w)| w.epoch)
                .map(|(k, _)| k.clone());
            oldest.map(|k| self.history.remove(&k));
        }
        self.history.insert(key, v.clone());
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
#[path = "agree_tests.rs"]
mod tests;
