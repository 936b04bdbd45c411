//! Where "auto" antialiasing samples a pixel it queued (auto_pass.wgsl): [`AUTO_SAMPLES`] of the
//! reference's 16 × 16 stratified positions (docs/semantics.md "Antialiasing"), chosen so that
//! their mean follows the reference's own mean closely for any straight edge across the pixel.
//!
//! Why a subset of the reference's grid, and which one. A pixel's antialiased colour is the
//! box filter's mean, which the reference estimates with 16 × 16 samples; near an edge the
//! estimate is the share of the samples on each side. A regular grid of fewer samples (4 × 4,
//! 8 × 8) quantises that share to its own steps: an edge along a pixel row moves a 4 × 4
//! pixel's share in steps of 1/4, where the reference's moves by 1/16, so such pixels land
//! 10–20 levels off (docs/performance.md "Antialiasing"). [`AUTO_PATTERN`] takes four
//! positions in every row and every column of the reference's grid, so along rows and columns
//! its share is the reference's exactly, and spreads them so that for an edge at any angle its
//! share stays within [`MAX_EDGE_ERROR`] of the reference's (the test below sweeps edges at
//! every half degree through every gap between the reference's samples). It was found by a
//! local search (swaps of two positions' columns, which keep four a row and a column) from a
//! set of shifted diagonals, minimising the worst edge's error (`scripts/auto_pattern.py`, which
//! prints this table).

/// Samples per side of the reference's grid, whose positions [`AUTO_PATTERN`] indexes.
pub const REFERENCE_SIDE: u32 = 16;

/// Samples "auto" takes in a pixel it queued.
pub const AUTO_SAMPLES: u32 = 64;

/// The samples' positions on the reference's grid, as y · [`REFERENCE_SIDE`] + x: sample (x, y)
/// lies at ((x + ½) / 16, (y + ½) / 16) in the pixel. Sorted; four in every row and column.
pub const AUTO_PATTERN: [u32; AUTO_SAMPLES as usize] = [
    0, 5, 7, 12, 18, 20, 25, 30, 39, 43, 44, 47, 50, 51, 53, 56, 64, 74, 77, 78, 82, 86, 88, 91,
    97, 100, 104, 111, 114, 118, 122, 125, 128, 133, 137, 140, 147, 151, 155, 159, 161, 165, 170,
    174, 179, 182, 185, 189, 192, 196, 199, 204, 209, 216, 218, 223, 227, 228, 235, 238, 241, 246,
    249, 253,
];

/// The most by which the share of [`AUTO_PATTERN`]'s samples on one side of a straight edge
/// differs from the share of the reference's 256 (the test checks it): 11 levels of 255 where
/// the edge separates black from white, proportionally less at lower contrast.
pub const MAX_EDGE_ERROR: f64 = 0.0431;

/// [`AUTO_PATTERN`] as a WGSL constant array.
pub fn wgsl() -> String {
    let items: Vec<String> = AUTO_PATTERN.iter().map(|i| format!("{i}u")).collect();
    format!(
        "const AUTO_PATTERN = array<u32, {AUTO_SAMPLES}>({});\n",
        items.join(", ")
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn position(index: u32) -> (f64, f64) {
        let side = REFERENCE_SIDE as f64;
        (
            ((index % REFERENCE_SIDE) as f64 + 0.5) / side,
            ((index / REFERENCE_SIDE) as f64 + 0.5) / side,
        )
    }

    #[test]
    fn four_positions_in_every_row_and_column_and_none_twice() {
        let mut rows = [0; REFERENCE_SIDE as usize];
        let mut columns = [0; REFERENCE_SIDE as usize];
        for pair in AUTO_PATTERN.windows(2) {
            assert!(pair[0] < pair[1], "sorted, no repeats");
        }
        for &i in &AUTO_PATTERN {
            assert!(i < REFERENCE_SIDE * REFERENCE_SIDE);
            rows[(i / REFERENCE_SIDE) as usize] += 1;
            columns[(i % REFERENCE_SIDE) as usize] += 1;
        }
        let per_line = AUTO_SAMPLES / REFERENCE_SIDE;
        assert!(rows.iter().chain(&columns).all(|&n| n == per_line));
    }

    #[test]
    fn every_straight_edge_splits_the_samples_as_the_reference_within_the_bound() {
        let all: Vec<(f64, f64)> = (0..REFERENCE_SIDE * REFERENCE_SIDE).map(position).collect();
        let ours: Vec<(f64, f64)> = AUTO_PATTERN.iter().map(|&i| position(i)).collect();
        let mut worst: f64 = 0.0;
        for step in 0..360 {
            let angle = (step as f64 * 0.5).to_radians();
            let (c, s) = (angle.cos(), angle.sin());
            let along = |p: &(f64, f64)| p.0 * c + p.1 * s;
            let mut cuts: Vec<f64> = all.iter().map(along).collect();
            cuts.sort_by(f64::total_cmp);
            for pair in cuts.windows(2) {
                let cut = 0.5 * (pair[0] + pair[1]);
                let share = |ps: &[(f64, f64)]| {
                    ps.iter().filter(|p| along(p) < cut).count() as f64 / ps.len() as f64
                };
                worst = worst.max((share(&ours) - share(&all)).abs());
            }
        }
        assert!(worst <= MAX_EDGE_ERROR, "worst edge off by {worst}");
        // The bound is the pattern's own, not a loose one that a worse pattern would meet too.
        assert!(
            worst > MAX_EDGE_ERROR - 0.002,
            "worst edge off by only {worst}"
        );
    }

    #[test]
    fn the_wgsl_array_lists_every_position() {
        let text = wgsl();
        let inside = text
            .strip_prefix("const AUTO_PATTERN = array<u32, 64>(")
            .and_then(|t| t.strip_suffix(");\n"))
            .expect("a WGSL constant array");
        let listed: Vec<u32> = inside
            .split(", ")
            .map(|item| {
                item.strip_suffix('u')
                    .expect("u32 literal")
                    .parse()
                    .expect("number")
            })
            .collect();
        assert_eq!(listed, AUTO_PATTERN);
    }
}
