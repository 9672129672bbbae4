//! The lower bound on the worst age (placeholder until the sensing work lands).

/// `cells · c / Σ Vᵢ` ticks.
pub fn lower_bound(cells: usize, cell: f64, speeds: &[f64]) -> f64 {
    cells as f64 * cell / speeds.iter().sum::<f64>()
}
