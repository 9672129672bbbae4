//! The min pyramid over an age map's stored last-seen ticks: level 1
//! holds, for every 8 × 8 block of cells, the smallest value beneath it
//! (the oldest cell), and every level above holds the minimum of a 4 × 4
//! block of the level below, up to a single root. The root is the map's
//! oldest cell, so the world's max age is one read; a policy searching for
//! the best cell walks the levels best-first and skips every block whose
//! oldest age cannot beat what it has (branch and bound).
//!
//! **Why these fan-outs.** Leaves of 8 × 8 = 64 cells are long enough rows
//! for a vectorised inner loop and cost 1/16 byte a cell; 4 × 4 above them
//! keeps each expansion of the search to 16 children. All levels together
//! add `4/64 · (1 + 1/16 + …) ≈ 0.067` bytes a cell to the map's 4, and
//! a one-byte count per leaf block (how many of its cells hold the
//! minimum) another `1/64`.
//!
//! **Updates touch only what changed.** A sighting only raises a cell. If
//! the cell was not its block's minimum, or another cell of the block holds
//! the same minimum (the count), the block is unchanged; otherwise the
//! block's minimum is recomputed from its 64 cells (or 16 children) and
//! the walk goes up only while a minimum actually moved.

/// Side, in cells, of a level-1 block: `1 << LEAF_SHIFT`.
pub const LEAF_SHIFT: u32 = 3;
/// Side, in nodes of the level below, of a block above level 1.
pub const UPPER_SHIFT: u32 = 2;

/// One level: `nx × ny` nodes, node `(i, j)` covering cells
/// `[i·span, (i+1)·span) × [j·span, (j+1)·span)` clipped to the grid.
#[derive(Clone, Debug)]
pub struct Level {
    pub nx: u32,
    pub ny: u32,
    /// log2 of the side in cells of one node.
    pub span_shift: u32,
    /// log2 of the side, in nodes of the level below, of one node.
    pub shift: u32,
    pub min: Vec<u32>,
    /// Level 1 only: how many cells of each block hold its minimum, so
    /// that raising one of several oldest cells costs no rescan.
    count: Vec<u8>,
}

impl Level {
    pub fn get(&self, i: u32, j: u32) -> u32 {
        self.min[(j * self.nx + i) as usize]
    }
}

/// Every level above the cells; `levels[0]` is level 1, the last the root.
#[derive(Clone, Debug)]
pub struct Pyramid {
    levels: Vec<Level>,
}

impl Pyramid {
    /// Nodes of all levels of the pyramid of a `nx × ny` array, without
    /// building it (for memory estimates).
    pub fn nodes_for(nx: u32, ny: u32) -> u64 {
        let (mut w, mut h, mut shift, mut nodes) = (nx, ny, LEAF_SHIFT, 0u64);
        loop {
            let (lw, lh) = (w.div_ceil(1 << shift).max(1), h.div_ceil(1 << shift).max(1));
            nodes += lw as u64 * lh as u64;
            if lw <= 1 && lh <= 1 {
                return nodes;
            }
            (w, h, shift) = (lw, lh, UPPER_SHIFT);
        }
    }

    /// Bytes the pyramid of a `nx × ny` array takes: 4 a node and 1 a
    /// level-1 block for its count.
    pub fn bytes_for(nx: u32, ny: u32) -> u64 {
        let leaves =
            nx.div_ceil(1 << LEAF_SHIFT).max(1) as u64 * ny.div_ceil(1 << LEAF_SHIFT).max(1) as u64;
        Self::nodes_for(nx, ny) * 4 + leaves
    }

    /// Bytes this pyramid's nodes and counts take.
    pub fn bytes(&self) -> u64 {
        self.levels
            .iter()
            .map(|l| (l.min.len() * 4 + l.count.len()) as u64)
            .sum()
    }

    /// The pyramid of a `nx × ny` row-major array of values.
    pub fn build(nx: u32, ny: u32, cells: &[u32]) -> Self {
        assert_eq!(cells.len(), nx as usize * ny as usize, "shape mismatch");
        let mut levels = vec![];
        let (mut w, mut h, mut shift, mut span) = (nx, ny, LEAF_SHIFT, LEAF_SHIFT);
        loop {
            let (lw, lh) = (w.div_ceil(1 << shift), h.div_ceil(1 << shift));
            levels.push(Level {
                nx: lw.max(1),
                ny: lh.max(1),
                span_shift: span,
                shift,
                min: vec![u32::MAX; lw.max(1) as usize * lh.max(1) as usize],
                count: if levels.is_empty() {
                    vec![0; lw.max(1) as usize * lh.max(1) as usize]
                } else {
                    vec![]
                },
            });
            if lw <= 1 && lh <= 1 {
                break;
            }
            (w, h, shift) = (lw, lh, UPPER_SHIFT);
            span += UPPER_SHIFT;
        }
        let mut p = Self { levels };
        p.rebuild(nx, cells);
        p
    }

    /// Recomputes every level from the cells.
    pub fn rebuild(&mut self, nx: u32, cells: &[u32]) {
        let ny = (cells.len() / nx.max(1) as usize) as u32;
        for k in 0..self.levels.len() {
            let (below, rest) = self.levels.split_at_mut(k);
            let level = &mut rest[0];
            let (src, sw, sh): (&[u32], u32, u32) = match below.last() {
                None => (cells, nx, ny),
                Some(b) => (&b.min, b.nx, b.ny),
            };
            for j in 0..level.ny {
                for i in 0..level.nx {
                    let slot = (j * level.nx + i) as usize;
                    if k == 0 {
                        (level.min[slot], level.count[slot]) =
                            block_min_count(src, sw, sh, i, j, level.shift);
                    } else {
                        level.min[slot] = block_min(src, sw, sh, i, j, level.shift);
                    }
                }
            }
        }
    }

    pub fn levels(&self) -> &[Level] {
        &self.levels
    }

    /// The smallest value of all (`u32::MAX` for an empty array).
    pub fn root(&self) -> u32 {
        self.levels.last().map_or(u32::MAX, |l| l.min[0])
    }

    /// After cell `(ix, iy)` was raised from `old`: updates the minima above
    /// it, stopping as soon as one did not move.
    pub fn raised(&mut self, nx: u32, cells: &[u32], ix: u32, iy: u32, old: u32) {
        let ny = (cells.len() / nx as usize) as u32;
        let (mut i, mut j, mut old) = (ix, iy, old);
        for k in 0..self.levels.len() {
            let (below, rest) = self.levels.split_at_mut(k);
            let level = &mut rest[0];
            let (pi, pj) = (i >> level.shift, j >> level.shift);
            let slot = (pj * level.nx + pi) as usize;
            if level.min[slot] != old {
                return; // the raised child was not this block's minimum
            }
            let new = match below.last() {
                None => {
                    if level.count[slot] > 1 {
                        level.count[slot] -= 1;
                        return; // another cell still holds the minimum
                    }
                    let (m, c) = block_min_count(cells, nx, ny, pi, pj, level.shift);
                    level.count[slot] = c;
                    m
                }
                Some(b) => block_min(&b.min, b.nx, b.ny, pi, pj, level.shift),
            };
            if new == old {
                return; // another child holds the same minimum
            }
            level.min[slot] = new;
            (i, j, old) = (pi, pj, old);
        }
    }
}

/// Minimum of block `(i, j)` of side `1 << shift` in a `w × h` array.
fn block_min(src: &[u32], w: u32, h: u32, i: u32, j: u32, shift: u32) -> u32 {
    let (x0, y0) = (i << shift, j << shift);
    let (x1, y1) = ((x0 + (1 << shift)).min(w), (y0 + (1 << shift)).min(h));
    let mut m = u32::MAX;
    for y in y0..y1 {
        let row = &src[(y * w + x0) as usize..(y * w + x1) as usize];
        m = m.min(row.iter().copied().min().unwrap_or(u32::MAX));
    }
    m
}

/// [`block_min`] and how many values of the block equal it (at most
/// 64, a level-1 block's cells).
fn block_min_count(src: &[u32], w: u32, h: u32, i: u32, j: u32, shift: u32) -> (u32, u8) {
    let (x0, y0) = (i << shift, j << shift);
    let (x1, y1) = ((x0 + (1 << shift)).min(w), (y0 + (1 << shift)).min(h));
    let (mut m, mut n) = (u32::MAX, 0u8);
    for y in y0..y1 {
        for &v in &src[(y * w + x0) as usize..(y * w + x1) as usize] {
            if v < m {
                (m, n) = (v, 1);
            } else if v == m {
                n += 1;
            }
        }
    }
    (m, n)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute(p: &Pyramid, nx: u32, ny: u32, cells: &[u32]) {
        for l in p.levels() {
            let span = 1u32 << l.span_shift;
            for j in 0..l.ny {
                for i in 0..l.nx {
                    let mut m = u32::MAX;
                    for y in j * span..((j + 1) * span).min(ny) {
                        for x in i * span..((i + 1) * span).min(nx) {
                            m = m.min(cells[(y * nx + x) as usize]);
                        }
                    }
                    assert_eq!(l.get(i, j), m, "level span {span} node ({i}, {j})");
                    if !l.count.is_empty() {
                        let mut n = 0;
                        for y in j * span..((j + 1) * span).min(ny) {
                            for x in i * span..((i + 1) * span).min(nx) {
                                n += (cells[(y * nx + x) as usize] == m) as u8;
                            }
                        }
                        assert_eq!(l.count[(j * l.nx + i) as usize], n, "count of ({i}, {j})");
                    }
                }
            }
        }
        assert_eq!(p.root(), cells.iter().copied().min().unwrap());
    }

    proptest! {
        /// After any sequence of raises every node holds the minimum of
        /// the cells beneath it, as a rebuild from scratch would.
        #[test]
        fn incremental_raises_equal_a_rebuild(
            nx in 1u32..70, ny in 1u32..70,
            raises in proptest::collection::vec((0u32..5000, 0u32..5000, 1u32..20), 0..200),
        ) {
            let mut cells: Vec<u32> = (0..nx * ny).map(|k| (k * 7919) % 13).collect();
            let mut p = Pyramid::build(nx, ny, &cells);
            brute(&p, nx, ny, &cells);
            for (x, y, by) in raises {
                let (ix, iy) = (x % nx, y % ny);
                let c = (iy * nx + ix) as usize;
                let old = cells[c];
                cells[c] = old + by;
                p.raised(nx, &cells, ix, iy, old);
            }
            brute(&p, nx, ny, &cells);
        }
    }

    #[test]
    fn a_million_cells_cost_under_a_tenth_of_a_byte_each() {
        let p = Pyramid::build(1000, 1000, &vec![0; 1_000_000]);
        assert!(p.bytes() < 100_000, "{} bytes", p.bytes());
        assert_eq!(p.levels().last().unwrap().min.len(), 1);
    }

    #[test]
    fn node_count_without_building_is_the_built_count() {
        for (nx, ny) in [(1, 1), (8, 8), (9, 1), (25, 25), (333, 777), (4097, 3)] {
            let p = Pyramid::build(nx, ny, &vec![0; (nx * ny) as usize]);
            let nodes: usize = p.levels().iter().map(|l| l.min.len()).sum();
            assert_eq!(Pyramid::nodes_for(nx, ny), nodes as u64, "{nx}x{ny}");
            assert_eq!(Pyramid::bytes_for(nx, ny), p.bytes(), "{nx}x{ny}");
        }
    }
}
