use super::*;

fn view(epoch: u64, members: &[UavId]) -> View {
    View {
        epoch,
        at: 0,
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
        gossip: Default::default(),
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
    let mut g = Agreement::new(true, true);
    g.propose(vec![0, 1], vec![Pose::default(); 2], 0);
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
    g.propose(vec![0, 2], vec![Pose::default(); 2], 0);
    assert_eq!(g.current_id().epoch, 5);
    // Switched off, nothing heard is adopted.
    let mut off = Agreement::new(false, true);
    off.hear(&update(1, &better, true));
    assert!(!off.adopt_offered() && off.current().is_none());
}

/// A hand-over gives each leaver's entry to its own relief when the
/// pairs name one, whatever the ids; to the joiners in id order
/// otherwise.
#[test]
fn a_hand_over_follows_the_pairs_of_reliefs_and_leavers() {
    let current = [0, 1, 2, 5];
    let members = [0, 3, 4, 5];
    assert_eq!(
        substitution(&current, &members, &[(4, 1), (3, 2)]),
        Some(vec![0, 4, 3, 5])
    );
    assert_eq!(
        substitution(&current, &members, &[]),
        Some(vec![0, 3, 4, 5])
    );
    // One pair known: that leaver gets its relief, the other the rest.
    assert_eq!(
        substitution(&current, &members, &[(4, 1)]),
        Some(vec![0, 4, 3, 5])
    );
    // A pair whose relief did not join is ignored.
    assert_eq!(
        substitution(&current, &members, &[(6, 1)]),
        Some(vec![0, 3, 4, 5])
    );
    assert_eq!(substitution(&current, &[0, 3, 5], &[]), None);
}

mod reuse_tests {
    use super::*;
    use surveil_world::Point;

    fn at(x: f64) -> Pose {
        Pose {
            pos: Point::new(x, 0.0),
            heading: 0.0,
        }
    }

    /// A member set planned before gets its old poses and tick back under
    /// a new epoch; a new one takes the poses given.
    #[test]
    fn a_member_set_seen_before_gets_its_old_poses_back() {
        let mut g = Agreement::new(true, true);
        g.genesis(vec![0, 1, 2], vec![at(0.0), at(1.0), at(2.0)], 0);
        g.propose(vec![0, 1], vec![at(5.0), at(6.0)], 40);
        assert_eq!(g.current().unwrap().poses, vec![at(5.0), at(6.0)]);
        assert!(g.planned_before(&[0, 1, 2]) && !g.planned_before(&[1, 2]));
        g.propose(vec![0, 1, 2], vec![at(9.0); 3], 60);
        let v = g.current().unwrap();
        assert_eq!((v.epoch, v.at), (3, 0));
        assert_eq!(v.poses, vec![at(0.0), at(1.0), at(2.0)]);
    }

    /// A member set last planned by a hand-over (members in substitution
    /// order) comes back with its members in that order, each with its
    /// own pose, not sorted against the old poses.
    #[test]
    fn a_hand_over_view_comes_back_with_its_members_in_their_order() {
        let mut g = Agreement::new(true, true);
        g.genesis(vec![0, 1, 2], vec![at(0.0), at(1.0), at(2.0)], 0);
        g.hand_over(vec![0, 3, 2]);
        let handed = g.current().unwrap().clone();
        g.propose(vec![0, 2], vec![at(7.0), at(8.0)], 50);
        g.propose(vec![0, 2, 3], vec![at(9.0); 3], 60);
        let v = g.current().unwrap();
        let pairs = |v: &View| {
            v.members
                .iter()
                .copied()
                .zip(v.poses.clone())
                .collect::<Vec<_>>()
        };
        assert_eq!(pairs(v), pairs(&handed));
        assert_eq!(pairs(v), vec![(0, at(0.0)), (3, at(1.0)), (2, at(2.0))]);
    }
}
