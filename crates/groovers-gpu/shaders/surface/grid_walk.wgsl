// grid_walk.wgsl — the cells under the ray (paper §4.1).
//
// A 2D DDA over the grid's cells along the ray's projection, in order; the part of each cell's
// interval inside its height slab is marched (csg.wgsl), cells the ray passes above are skipped.
// Beyond the grid's rectangle there are no features (docs/semantics.md).

const MAX_CELL_STEPS: u32 = 32768u;
// Solid beyond the grid: no features there, so solid iff below the base (docs/semantics.md,
// "Beyond the plane's rectangle"). The first solid point of [t0, t1] outside the grid, if any.
fn outside_hit(h: Header, r: Ray, t0: f32, t1: f32) -> Hit {
    let base_material = h.base_material;
    if (t1 < t0) {
        return no_hit();
    }
    let x0 = ray_at(r, t0);
    if (x0.z < 0.0) {
        // Already below the base where the grid ends: the rectangle's side is a wall of base
        // material, facing along the axis of the side crossed.
        let d = vec4<f32>(abs(x0.x), abs(x0.x - h.extent.x), abs(x0.y), abs(x0.y - h.extent.y));
        var n = vec3<f32>(1.0, 0.0, 0.0);
        if (min(d.z, d.w) < min(d.x, d.y)) {
            n = vec3<f32>(0.0, 1.0, 0.0);
        }
        return Hit(true, t0, facing(n, r.d), base_material, NO_SEGMENT, 0u);
    }
    if (r.d.z < 0.0) {
        let tz = -r.o.z / r.d.z;
        if (tz >= t0 && tz <= t1) {
            return Hit(true, tz, vec3<f32>(0.0, 0.0, 1.0), base_material, NO_SEGMENT, 0u);
        }
    }
    return no_hit();
}

// A ray parameter step that takes the ray ε below a plane it crosses going down.
fn past_floor(h: Header, r: Ray) -> f32 {
    return h.epsilon / max(-r.d.z, 1e-6);
}

// The first point in [t_start, t_end] where the ray passes from air into solid (§4.1: cells
// under the ray's 2D projection, in order; cells the ray passes above are skipped). With
// `seam_u`, the grid's sides of constant u are a seam, not the surface's end: the caller
// (trace_wrapping, pixel.wgsl) keeps [t_start, t_end] within them and goes on across, so they
// bound the walk but are no walls.
fn trace(h: Header, r: Ray, t_start: f32, t_end: f32, seam_u: bool) -> Hit {
    // The ray's parameter range over the grid's rectangle [0, extent] (slab test).
    var t_gin = t_start;
    var t_gout = t_end;
    for (var axis = select(0u, 1u, seam_u); axis < 2u; axis++) {
        if (r.d[axis] != 0.0) {
            let ta = (0.0 - r.o[axis]) / r.d[axis];
            let tb = (h.extent[axis] - r.o[axis]) / r.d[axis];
            t_gin = max(t_gin, min(ta, tb));
            t_gout = min(t_gout, max(ta, tb));
        } else if (r.o[axis] < 0.0 || r.o[axis] > h.extent[axis]) {
            t_gout = -INF;
        }
    }
    if (t_gin > t_gout) {
        return outside_hit(h, r, t_start, t_end);
    }
    if (t_gin > t_start) {
        let before = outside_hit(h, r, t_start, t_gin);
        if (before.found) {
            return before;
        }
    }

    // 2D DDA over the cells (Amanatides & Woo), starting in the cell holding the entry point.
    let p0 = ray_at(r, t_gin).xy;
    var cell = vec2<i32>(clamp(vec2<i32>(floor(p0 / h.cell)), vec2<i32>(0),
                               vec2<i32>(i32(h.nx) - 1, i32(h.ny) - 1)));
    let step_dir = vec2<i32>(select(-1, 1, r.d.x >= 0.0), select(-1, 1, r.d.y >= 0.0));
    var t_in = t_gin;
    var cell_hit = no_cell_hit();
    for (var n = 0u; n < MAX_CELL_STEPS; n++) {
        // Where the ray leaves this cell.
        var t_out = t_gout;
        for (var axis = 0u; axis < 2u; axis++) {
            if (r.d[axis] != 0.0) {
                let edge = f32(cell[axis] + select(0, 1, step_dir[axis] > 0)) * h.cell[axis];
                t_out = min(t_out, (edge - r.o[axis]) / r.d[axis]);
            }
        }
        t_out = max(t_out, t_in);

        let g = textureLoad(grid_tex, vec2<u32>(cell), 0);
        let count = g.y & COUNT_MASK;
        let h_max = bitcast<f32>(g.z);
        let h_min = bitcast<f32>(g.w);
        // The part of [t_in, t_out] inside the cell's height slab [h_min, h_max]; below the
        // slab everything is solid (below every listed profile, and h < 0).
        // Past the slab's floor (going down) the march runs on by a hair, so that its last
        // interval lies in that solid and the floor itself is found as a hit.
        var ta = t_in;
        var tb = t_out;
        if (r.d.z < 0.0) {
            ta = max(ta, (h_max - r.o.z) / r.d.z);
            tb = min(tb, (h_min - r.o.z) / r.d.z + past_floor(h, r));
        } else if (r.d.z > 0.0) {
            tb = min(tb, (h_max - r.o.z) / r.d.z);
        }
        let z_in = r.o.z + r.d.z * t_in;
        if (z_in < h_min) {
            // Entered the cell below everything it holds: the wall is on the cell line.
            ta = t_in;
            tb = t_in;
        }
        if (ta <= tb) {
            cell_hit = march_cell(h, g.x, count, r, ta, tb);
            if (cell_hit.found) {
                break;
            }
        }
        if (t_out >= t_gout) {
            break;
        }
        // Step into the neighbour across the nearer cell line.
        var axis_next = 0u;
        var t_x = INF;
        var t_y = INF;
        if (r.d.x != 0.0) {
            t_x = (f32(cell.x + select(0, 1, step_dir.x > 0)) * h.cell.x - r.o.x) / r.d.x;
        }
        if (r.d.y != 0.0) {
            t_y = (f32(cell.y + select(0, 1, step_dir.y > 0)) * h.cell.y - r.o.y) / r.d.y;
        }
        if (t_y < t_x) {
            axis_next = 1u;
        }
        cell[axis_next] += step_dir[axis_next];
        if (cell.x < 0 || cell.y < 0 || cell.x >= i32(h.nx) || cell.y >= i32(h.ny)) {
            break;
        }
        t_in = t_out;
    }
    // The surface the march found, named once here, outside the loops (march_cell).
    if (cell_hit.found) {
        return surface_hit(h, r, cell_hit.e, cell_hit.t, cell_hit.inside);
    }
    if (t_gout < t_end) {
        return outside_hit(h, r, t_gout, t_end);
    }
    return no_hit();
}
