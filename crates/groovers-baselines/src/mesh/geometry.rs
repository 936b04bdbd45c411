//! The mesh's geometry on the CPU: the vertex grid over the plane, its sides and the base
//! ring around it, and the heights at its vertices (resampled from the height map, or exact).

use crate::maps::MapsRef;
use glam::DVec2;

/// A vertex: its position, three f32.
pub(crate) const VERTEX_BYTES: usize = 12;
/// An index: u32.
pub(crate) const INDEX_BYTES: usize = 4;
/// Bytes of the vertex and index buffers of an `n` × `n` vertex grid with its four sides and
/// the base ring around it: n² + 4n + 8 vertices of 12 bytes, 2(n − 1)² + 8(n − 1) + 8
/// triangles of three u32 indices.
pub fn mesh_geometry_bytes(n: u32) -> usize {
    let n = n as usize;
    let cells = n.saturating_sub(1);
    (n * n + 4 * n + 8) * VERTEX_BYTES + (cells * cells + 4 * cells + 4) * 6 * INDEX_BYTES
}

/// How far the flat base around the rectangle reaches, in units of its larger side.
pub(crate) const RING: f64 = 4.0;

/// The heights at the vertices of an `n` × `n` grid over a plane of `size`, filtered
/// bilinearly from `maps` (whose texels hold the heights at their centres; outside the texel
/// centres' rectangle the edge texels continue). An approximation of the exact heights at the
/// vertices, within the bilinear error of the map; give exact ones to [`crate::mesh::MeshSurface::upload`]
/// where the caller can evaluate the surface there. Vertex (i, j) (column i, row j, row 0 at
/// the top) is at u = i·sx/(n − 1), v = sy − j·sy/(n − 1).
pub fn resample_vertex_heights(maps: &MapsRef, n: u32, size: DVec2) -> Vec<f32> {
    let (w, h) = (maps.width as usize, maps.height as usize);
    let at = |c: i64, max: usize| c.clamp(0, max as i64 - 1) as usize;
    let step = DVec2::new(size.x, size.y) / (n.max(2) - 1) as f64;
    let mut out = Vec::with_capacity(n as usize * n as usize);
    for j in 0..n {
        for i in 0..n {
            let (u, v) = (i as f64 * step.x, size.y - j as f64 * step.y);
            let fx = u / size.x * w as f64 - 0.5;
            let fy = (size.y - v) / size.y * h as f64 - 0.5;
            let (x0, y0) = (fx.floor(), fy.floor());
            let (wx, wy) = (fx - x0, fy - y0);
            let (x0, y0) = (x0 as i64, y0 as i64);
            let t = |x: i64, y: i64| maps.heights[at(y, h) * w + at(x, w)] as f64;
            let top = t(x0, y0) * (1.0 - wx) + t(x0 + 1, y0) * wx;
            let bottom = t(x0, y0 + 1) * (1.0 - wx) + t(x0 + 1, y0 + 1) * wx;
            out.push((top * (1.0 - wy) + bottom * wy) as f32);
        }
    }
    out
}

/// The exact heights at the vertices of an `n` × `n` grid over `baked`'s rectangle (vertex
/// (i, j) at u = i·sx/(n − 1), v = sy − j·sy/(n − 1), row 0 at the top): the top surface a
/// vertical ray meets there ([`groovers_core::maps::top_surface`], docs/semantics.md), rows spread
/// over the machine's cores.
pub fn exact_vertex_heights(
    baked: &groovers_core::BakedSurface,
    surface: &groovers_core::scene::Surface,
    n: u32,
) -> Vec<f32> {
    let n = n.max(2) as usize;
    let size = baked.grid.extent;
    let step = size / (n - 1) as f64;
    let mut out = vec![0.0f32; n * n];
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get());
    let rows_per = n.div_ceil(threads);
    std::thread::scope(|scope| {
        for (chunk, rows) in out.chunks_mut(rows_per * n).enumerate() {
            scope.spawn(move || {
                for (k, h) in rows.iter_mut().enumerate() {
                    let (j, i) = (chunk * rows_per + k / n, k % n);
                    // The last row and column land exactly on the far edges.
                    let u = if i == n - 1 {
                        size.x
                    } else {
                        i as f64 * step.x
                    };
                    let v = if j == n - 1 {
                        0.0
                    } else {
                        size.y - j as f64 * step.y
                    };
                    *h = groovers_core::maps::top_surface(baked, surface, DVec2::new(u, v)).height
                        as f32;
                }
            });
        }
    });
    out
}

/// The vertex positions and triangle indices of the grid (each quad split along the diagonal
/// from its top-left to its bottom-right vertex), and the rectangle's four sides: vertical
/// strips from each edge vertex to the base h = 0. Beyond the rectangle texture space is bare
/// base (docs/semantics.md), so where a groove runs off the edge its end is closed by such a
/// wall, and a ridge's end is one; where the edge lies on the base the strip has no area.
/// Last, that bare base itself: a flat ring at h = 0 around the rectangle, [`RING`] times the
/// plane's larger side wide, which rays entering the proxy (lifted to the highest ridge) may
/// reach beyond the edge. Returns the vertices, the indices, and how many of the indices come
/// before the ring's (the shadow casters).
pub(crate) fn grid_geometry(
    heights: &[f32],
    n: u32,
    size: DVec2,
) -> (Vec<[f32; 3]>, Vec<u32>, u32) {
    let step = size / (n - 1) as f64;
    let mut vertices = Vec::with_capacity(n as usize * (n as usize + 4));
    for j in 0..n {
        for i in 0..n {
            vertices.push([
                (i as f64 * step.x) as f32,
                (size.y - j as f64 * step.y) as f32,
                heights[(j * n + i) as usize],
            ]);
        }
    }
    let mut indices = Vec::with_capacity(((n as usize - 1).pow(2) + 4 * (n as usize - 1)) * 6);
    for j in 0..n - 1 {
        for i in 0..n - 1 {
            let a = j * n + i;
            let (b, c, d) = (a + 1, a + n, a + n + 1);
            indices.extend_from_slice(&[a, b, d, a, d, c]);
        }
    }
    // The sides: top row, bottom row, left column, right column of the grid.
    let sides: [Box<dyn Fn(u32) -> u32>; 4] = [
        Box::new(|k| k),
        Box::new(move |k| (n - 1) * n + k),
        Box::new(move |k| k * n),
        Box::new(move |k| k * n + n - 1),
    ];
    for side in sides {
        let base = vertices.len() as u32;
        for k in 0..n {
            let [x, y, _] = vertices[side(k) as usize];
            vertices.push([x, y, 0.0]);
        }
        for k in 0..n - 1 {
            let (a, b) = (side(k), side(k + 1));
            let (c, d) = (base + k, base + k + 1);
            indices.extend_from_slice(&[a, b, d, a, d, c]);
        }
    }
    let casters = indices.len() as u32;
    let base = vertices.len() as u32;
    let r = RING * size.x.max(size.y);
    for (x, y, dx, dy) in [
        (0.0, 0.0, -r, -r),
        (size.x, 0.0, r, -r),
        (size.x, size.y, r, r),
        (0.0, size.y, -r, r),
    ] {
        vertices.push([x as f32, y as f32, 0.0]);
        vertices.push([(x + dx) as f32, (y + dy) as f32, 0.0]);
    }
    for k in 0..4 {
        let (a, b) = (base + 2 * k, base + 2 * k + 1);
        let (c, d) = (base + (2 * k + 2) % 8, base + (2 * k + 3) % 8);
        indices.extend_from_slice(&[a, b, d, a, d, c]);
    }
    (vertices, indices, casters)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_covers_the_plane_row_zero_at_the_top() {
        let heights: Vec<f32> = (0..9).map(|k| k as f32).collect();
        let (v, idx, casters) = grid_geometry(&heights, 3, DVec2::new(2.0, 1.0));
        assert_eq!(v[0], [0.0, 1.0, 0.0]);
        assert_eq!(v[2], [2.0, 1.0, 2.0]);
        assert_eq!(v[8], [2.0, 0.0, 8.0]);
        // The sides' other ends lie on the base: the right side's last one.
        assert_eq!(v[9 + 3 * 3 + 2], [2.0, 0.0, 0.0]);
        assert_eq!(casters as usize, (4 + 4 * 2) * 6);
        // Then the base ring: 8 vertices, 4 quads, 8 units out (4 times the larger side).
        assert_eq!(v.len(), 9 + 4 * 3 + 8);
        assert_eq!(v[9 + 12 + 1], [-8.0, -8.0, 0.0]);
        assert_eq!(idx.len(), casters as usize + 4 * 6);
        assert!(idx.iter().all(|&i| (i as usize) < v.len()));
        assert_eq!(mesh_geometry_bytes(3), v.len() * 12 + idx.len() * 4);
    }

    #[test]
    fn resampling_hits_texel_centres_and_clamps_at_the_edges() {
        // A 2x2 map whose texel centres are at u, v ∈ {0.25, 0.75}; heights 1, 2 / 3, 4.
        let heights = [1.0, 2.0, 3.0, 4.0];
        let maps = MapsRef {
            width: 2,
            height: 2,
            heights: &heights,
            normals: &[[0.0, 0.0, 1.0]; 4],
            materials: &[0; 4],
        };
        // 5 vertices per side: u = 0, 0.25, 0.5, 0.75, 1.
        let h = resample_vertex_heights(&maps, 5, DVec2::ONE);
        // Row 1 (v = 0.75) is the top texel row: columns at 0.25 and 0.75 are texels 1 and 2.
        assert_eq!(h[5 + 1], 1.0);
        assert_eq!(h[5 + 3], 2.0);
        assert_eq!(h[5 + 2], 1.5);
        // Corners clamp to the corner texels.
        assert_eq!(h[0], 1.0);
        assert_eq!(h[24], 4.0);
    }
}
