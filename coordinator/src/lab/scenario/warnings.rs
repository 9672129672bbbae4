//! What a scenario allows but a user most likely did not mean: said on
//! stderr before the run, never an error.

use super::Scenario;
use surveil_world::check::num;

impl Scenario {
    /// One line per doubtful setting (without the file's name).
    ///
    /// **A priority map that makes most cells irrelevant.** A cell of
    /// weight `w` left unseen for the whole run reaches the weighted age
    /// `w · ticks` at most; when that is no more than the weighted lower
    /// bound `B = max(c·Σw/ΣV, max w)`, which every run reaches, the cell
    /// can never set the objective. When more than half the cells are of
    /// that kind, the objective measures only the heavy ones: a weight
    /// typed a few zeros too long, most likely.
    ///
    /// **A run shorter than its bound** ([`Scenario::shorter_than_bound`]):
    /// its ratio is capped by the ticks, not earned by the policy.
    pub fn warnings(&self) -> Vec<String> {
        let mut out = vec![];
        if self.shorter_than_bound() {
            out.push(format!(
                "ticks: {} ticks are fewer than the lower bound {}: no age can reach the bound, so the ratio is below 1 whatever the policy does and is not a result",
                self.ticks,
                num((self.ratio_bound() * 10.0).round() / 10.0),
            ));
        }
        let Some(bound) = self.weighted_lower_bound() else {
            return out;
        };
        let Some(p) = &self.priorities else {
            return out;
        };
        let w = p.weights(&self.grid());
        let heaviest = w.iter().copied().fold(0.0, f64::max);
        let bound = bound.max(heaviest);
        let ticks = self.ticks as f64;
        let idle = w.iter().filter(|&&x| x * ticks <= bound).count();
        if 2 * idle > w.len() {
            out.push(format!(
                "priorities: {idle} of {} cells could go unseen for the whole run ({} ticks) without raising the max weighted age above its lower bound {} (set by the heaviest weight, {}): the objective counts only the heavy cells",
                w.len(),
                self.ticks,
                num((bound * 10.0).round() / 10.0),
                num(heaviest),
            ));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn with_weight(w: &str) -> Scenario {
        let text = format!(
            "ticks = 100\n[area]\nr_sensor = 0.1\n[uav]\ncount = 2\nspeed = 0.2\n[policy]\npolicy = \"target\"\n[[priorities.areas]]\nrect = [0, 0, 0.2, 0.2]\nweight = {w}\n"
        );
        Scenario::parse(&text, Path::new("w.toml")).unwrap()
    }

    /// 100 cells, one UAV, tick rule: bound 100. In 99 ticks no age can
    /// reach it (`experiments/scale/trace-100.toml` in small); 100 can.
    #[test]
    fn a_run_shorter_than_its_bound_is_warned_about() {
        let sc = |ticks: u32| {
            let text = format!(
                "ticks = {ticks}\nwarmup = 0\n[sensing]\nrule = \"tick\"\n[area]\nr_sensor = 0.05\n[uav]\ncount = 1\nspeed = 0.1\n[policy]\npolicy = \"target\"\n"
            );
            Scenario::parse(&text, Path::new("s.toml")).unwrap()
        };
        let short = sc(99);
        assert!(short.shorter_than_bound());
        let w = short.warnings();
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].contains("99 ticks are fewer than the lower bound 100"),
            "{w:?}"
        );
        assert!(w[0].contains("not a result"), "{w:?}");
        assert!(!sc(100).shorter_than_bound());
        assert_eq!(sc(100).warnings(), Vec::<String>::new());
    }

    /// 25 cells, one of them weighted: at weight 4 every cell still
    /// counts; at 10⁶ the other 24 could go unseen all run.
    #[test]
    fn a_weight_that_leaves_most_cells_irrelevant_is_warned_about() {
        assert_eq!(with_weight("4").warnings(), Vec::<String>::new());
        let w = with_weight("1e6").warnings();
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].contains("24 of 25 cells"), "{w:?}");
        // Weight 1 cells matter as long as 100 ticks of age beat the bound.
        assert_eq!(with_weight("99").warnings(), Vec::<String>::new());
        assert_eq!(with_weight("150").warnings().len(), 1);
    }
}
