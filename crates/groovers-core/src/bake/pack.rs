//! Packing of the baked surface into the two textures (paper §3.1). The layout is documented
//! in `docs/baked-format.md`; the surface shaders (`crates/groovers-gpu/shaders/surface/common.wgsl`) read it. Keep all three in sync.

use crate::geometry::cell_lists::CellLists;
use crate::geometry::grid::GridLayout;
use crate::geometry::profile::ProfileShape;
use crate::geometry::segments::{EndKind, Segment};
use crate::scene::{Cap, Surface};
use rayon::prelude::*;

/// Version of the packed layout; bump on any change to it.
pub const FORMAT_VERSION: u32 = 4;

/// Width in texels of the data texture, always (its height grows with the content): a power of
/// two, so the shader turns a texel index into coordinates with a mask and a shift instead of
/// an integer division (which a CPU rasteriser such as lavapipe does lane by lane).
pub const DATA_TEXTURE_WIDTH: u32 = 4096;

/// The grid texture's format, as WebGPU (and wgpu's serde form) names it: four u32 a cell.
pub const GRID_TEXTURE_FORMAT: &str = "rgba32uint";

/// The data texture's format, as WebGPU names it: four f32 a texel.
pub const DATA_TEXTURE_FORMAT: &str = "rgba32float";

/// Texels per segment record.
pub const SEGMENT_TEXELS: u32 = 4;

/// Texels in the header at the start of the data texture.
pub const HEADER_TEXELS: u32 = 5;

/// Largest index stored in a float channel: f32 holds integers exactly up to 2^24.
pub const MAX_FLOAT_INDEX: u32 = 1 << 24;

/// End kinds as stored in a segment's clip texel.
pub mod end_kind {
    /// A plane wall at the end (free "butt" end).
    pub const BUTT: f32 = 0.0;
    /// A free end revolved about its endpoint ("round" cap).
    pub const ROUND: f32 = 1.0;
    /// A mitred join: the clip line is the bisector; no wall is ever seen there.
    pub const MITRE: f32 = 2.0;
    /// An intersected end (T-junction): the clip line is the other segment's centreline.
    pub const INTERSECTED: f32 = 3.0;
}

/// Flags in the top 8 bits of a grid texel's count channel.
pub mod cell_flags {
    /// The cell holds a special case (paper §4.4): a segment end of any kind — join, free end,
    /// intersected end.
    pub const SPECIAL: u32 = 1 << 24;
    /// The cell lists segments of two or more paths (crossings, paper §4.3).
    pub const CROSSING: u32 = 1 << 25;
    /// Mask of the count below the flags.
    pub const COUNT_MASK: u32 = (1 << 24) - 1;
}

/// The two textures and where things sit in the data texture.
#[derive(Debug, Clone, PartialEq)]
pub struct PackedTextures {
    /// Rgba32Uint, `grid.nx × grid.ny`, row-major from v = 0: per cell
    /// `[list texel offset, count | flags, bits(h_max), bits(h_min)]`.
    pub grid_texels: Vec<[u32; 4]>,
    /// Rgba32Float, [`DATA_TEXTURE_WIDTH`] wide.
    pub data_texels: Vec<[f32; 4]>,
    /// Width of the data texture.
    pub data_width: u32,
    /// Height of the data texture.
    pub data_height: u32,
}

impl PackedTextures {
    /// The grid texture's bytes exactly as they are uploaded: texels row-major from v = 0,
    /// each channel little-endian (explicitly, so an export reads the same on any host).
    pub fn grid_bytes_le(&self) -> Vec<u8> {
        self.grid_texels
            .iter()
            .flatten()
            .flat_map(|c| c.to_le_bytes())
            .collect()
    }

    /// The data texture's bytes exactly as they are uploaded (as [`Self::grid_bytes_le`]).
    pub fn data_bytes_le(&self) -> Vec<u8> {
        self.data_texels
            .iter()
            .flatten()
            .flat_map(|c| c.to_le_bytes())
            .collect()
    }
}

/// Why a surface cannot be packed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PackError {
    /// More content than float channels can index.
    #[error("the baked data needs {0} texels, more than the 2^24 the format can address")]
    TooLarge(usize),
}

/// Packs segments, cell lists, profiles and materials.
// Each argument is one product of the bake's earlier stages; a struct of them would only
// rename the call.
#[allow(clippy::too_many_arguments)]
pub fn pack(
    surface: &Surface,
    grid: &GridLayout,
    segments: &[Segment],
    shapes: &[ProfileShape],
    lists: &CellLists,
    near_ends: &[bool],
    cell_heights: &[(f32, f32)],
    cell_flag_bits: &[u32],
    slab: (f64, f64),
    epsilon: f64,
) -> Result<PackedTextures, PackError> {
    // Per block of cells, how many texels its lists take (blocks so that the serial scan
    // below is short): with it the data texture's size is known, and allocated once.
    let cells = grid.cell_count();
    let list_texels = |c: usize| lists.cell(c).len().div_ceil(4);
    let blocks = cells.div_ceil(LIST_BLOCK);
    let block_texels: Vec<usize> = (0..blocks)
        .into_par_iter()
        .map(|b| {
            (b * LIST_BLOCK..((b + 1) * LIST_BLOCK).min(cells))
                .map(list_texels)
                .sum()
        })
        .collect();
    let total: usize = block_texels.iter().sum();
    let fixed: usize = HEADER_TEXELS as usize
        + 2 * surface.materials.len()
        + shapes
            .iter()
            .map(|s| 2 + (2 * s.points.len()).div_ceil(4) + (2 * s.opening.len()).div_ceil(4))
            .sum::<usize>()
        + surface
            .profiles
            .iter()
            .map(|(_, p)| p.facet_materials.len().div_ceil(4))
            .sum::<usize>();
    let perturbed = segments.iter().any(|s| s.scale.is_some());
    let scale_texels = if perturbed { 2 * segments.len() } else { 0 };
    let texels = fixed + SEGMENT_TEXELS as usize * segments.len() + scale_texels + total;
    let mut data: Vec<[f32; 4]> = Vec::with_capacity(
        texels.div_ceil(DATA_TEXTURE_WIDTH as usize) * DATA_TEXTURE_WIDTH as usize,
    );
    data.resize(HEADER_TEXELS as usize, [0.0; 4]);

    // Profiles first: segments refer to their offsets.
    let profiles_offset = data.len();
    let mut profile_offsets = Vec::with_capacity(shapes.len());
    for (shape, (_, profile)) in shapes.iter().zip(&surface.profiles) {
        profile_offsets.push(data.len() as f32);
        let n = shape.points.len();
        data.push([
            n as f32,
            shape.opening.len() as f32,
            shape.x_min as f32,
            shape.x_max as f32,
        ]);
        data.push([shape.y_min as f32, shape.y_max as f32, 0.0, 0.0]);
        push_packed(
            &mut data,
            shape.points.iter().flat_map(|p| [p.x as f32, p.y as f32]),
        );
        push_packed(
            &mut data,
            shape
                .opening
                .iter()
                .flat_map(|&(lo, hi)| [lo as f32, hi as f32]),
        );
        push_packed(
            &mut data,
            profile
                .facet_materials
                .iter()
                .map(|m| m.map_or(-1.0, |i| i as f32)),
        );
    }

    let materials_offset = data.len();
    for (_, m) in &surface.materials {
        data.push([
            m.diffuse.x as f32,
            m.diffuse.y as f32,
            m.diffuse.z as f32,
            m.shininess as f32,
        ]);
        data.push([
            m.specular.x as f32,
            m.specular.y as f32,
            m.specular.z as f32,
            0.0,
        ]);
    }

    // Segments and cell lists take nearly all the texels; both are filled in parallel, into
    // texels allocated at once.
    let segments_offset = data.len();
    data.resize(
        segments_offset + SEGMENT_TEXELS as usize * segments.len(),
        [0.0; 4],
    );
    data[segments_offset..]
        .par_chunks_mut(SEGMENT_TEXELS as usize)
        .zip(segments.par_iter())
        .for_each(|(texels, s)| texels.copy_from_slice(&segment_texels(s, &profile_offsets)));

    // Perturbed surfaces: two texels a segment, its profile factors at its two ends (width at
    // start, width at end, depth at start, depth at end; 1 for a segment that is not
    // perturbed) and their derivatives along the axis there (0).
    let scales_offset = if perturbed { data.len() } else { 0 };
    if perturbed {
        data.extend(segments.iter().flat_map(|s| {
            let f = |v: [f64; 2]| [v[0] as f32, v[1] as f32];
            s.scale.map_or([[1.0; 4], [0.0; 4]], |k| {
                let ([w0, w1], [d0, d1]) = (f(k.width), f(k.depth));
                let ([sw0, sw1], [sd0, sd1]) = (f(k.width_slope), f(k.depth_slope));
                [[w0, w1, d0, d1], [sw0, sw1, sd0, sd1]]
            })
        }));
    }

    // Cell lists: each starts on a texel boundary, four segment indices a texel, −1 padding; an
    // entry whose segment has an end near the cell (super::end_cells) is stored as −(k + 1).
    let lists_offset = data.len();
    data.resize(lists_offset + total, [-1.0; 4]);
    let mut pieces = Vec::with_capacity(blocks);
    {
        let mut rest = &mut data[lists_offset..];
        let mut start = lists_offset;
        for (b, &n) in block_texels.iter().enumerate() {
            let (piece, r) = rest.split_at_mut(n);
            pieces.push((b, start, piece));
            rest = r;
            start += n;
        }
    }
    let mut grid_texels = vec![[0u32; 4]; cells];
    grid_texels.par_chunks_mut(LIST_BLOCK).zip(pieces).for_each(
        |(block_texels, (b, start, piece))| {
            let mut at = 0usize;
            for (texel, c) in block_texels.iter_mut().zip(b * LIST_BLOCK..) {
                let items = lists.cell(c);
                let near = &near_ends[lists.offsets[c] as usize..lists.offsets[c + 1] as usize];
                let offset = if items.is_empty() {
                    0
                } else {
                    (start + at) as u32
                };
                for ((list_texel, four), near) in piece[at..]
                    .iter_mut()
                    .zip(items.chunks(4))
                    .zip(near.chunks(4))
                {
                    for ((channel, &k), &near) in list_texel.iter_mut().zip(four).zip(near) {
                        *channel = if near { -(k as f32) - 1.0 } else { k as f32 };
                    }
                }
                at += items.len().div_ceil(4);
                let (h_max, h_min) = cell_heights[c];
                let count = items.len() as u32 | cell_flag_bits[c];
                *texel = [offset, count, h_max.to_bits(), h_min.to_bits()];
            }
        },
    );

    let longest = (0..cells)
        .into_par_iter()
        .map(|c| lists.cell(c).len())
        .max()
        .unwrap_or(0);
    if data.len() >= MAX_FLOAT_INDEX as usize || longest > cell_flags::COUNT_MASK as usize {
        return Err(PackError::TooLarge(data.len()));
    }
    data[0] = [
        FORMAT_VERSION as f32,
        segments.len() as f32,
        shapes.len() as f32,
        surface.materials.len() as f32,
    ];
    data[1] = [
        segments_offset as f32,
        profiles_offset as f32,
        materials_offset as f32,
        lists_offset as f32,
    ];
    data[2] = [
        grid.nx as f32,
        grid.ny as f32,
        grid.cell.x as f32,
        grid.cell.y as f32,
    ];
    data[3] = [
        grid.extent.x as f32,
        grid.extent.y as f32,
        slab.0 as f32,
        slab.1 as f32,
    ];
    data[4] = [
        surface.base_material as f32,
        epsilon as f32,
        scales_offset as f32,
        0.0,
    ];

    let data_width = DATA_TEXTURE_WIDTH;
    let data_height = (data.len() as u32).div_ceil(data_width);
    data.resize((data_width * data_height) as usize, [0.0; 4]);
    Ok(PackedTextures {
        grid_texels,
        data_texels: data,
        data_width,
        data_height,
    })
}

/// Cells per block of the list packing: each block is filled by one task.
const LIST_BLOCK: usize = 4096;

/// The texels of a segment's record: start and direction; length, profile offset, material
/// and path; the two ends' clip lines and kinds.
fn segment_texels(s: &Segment, profile_offsets: &[f32]) -> [[f32; 4]; SEGMENT_TEXELS as usize] {
    let end = |end: &crate::geometry::segments::End| {
        let kind = match end.kind {
            EndKind::Free(Cap::Butt) => end_kind::BUTT,
            EndKind::Free(Cap::Round) => end_kind::ROUND,
            EndKind::Mitre => end_kind::MITRE,
            EndKind::Intersected { .. } => end_kind::INTERSECTED,
        };
        [
            end.clip.normal.x as f32,
            end.clip.normal.y as f32,
            end.clip.offset as f32,
            kind,
        ]
    };
    [
        [s.a.x as f32, s.a.y as f32, s.dir.x as f32, s.dir.y as f32],
        [
            s.length as f32,
            profile_offsets[s.profile],
            s.material as f32,
            s.path as f32,
        ],
        end(&s.start),
        end(&s.end),
    ]
}

/// Appends `values` four to a texel, padding the last texel with −1.
fn push_packed(data: &mut Vec<[f32; 4]>, values: impl Iterator<Item = f32>) {
    let mut texel = [-1.0f32; 4];
    let mut filled = 0;
    for v in values {
        texel[filled] = v;
        filled += 1;
        if filled == 4 {
            data.push(texel);
            texel = [-1.0; 4];
            filled = 0;
        }
    }
    if filled > 0 {
        data.push(texel);
    }
}

#[cfg(test)]
pub(crate) mod reference {
    //! The packing as it was before it was parallel, to test against.

    use super::*;

    /// Packs segments, cell lists, profiles and materials.
    // Each argument is one product of the bake's earlier stages; a struct of them would only
    // rename the call.
    #[allow(clippy::too_many_arguments)]
    pub fn pack(
        surface: &Surface,
        grid: &GridLayout,
        segments: &[Segment],
        shapes: &[ProfileShape],
        lists: &CellLists,
        near_ends: &[bool],
        cell_heights: &[(f32, f32)],
        cell_flag_bits: &[u32],
        slab: (f64, f64),
        epsilon: f64,
    ) -> Result<PackedTextures, PackError> {
        // Per block of cells, how many texels its lists take (blocks so that the serial scan
        // below is short): with it the data texture's size is known, and allocated once.
        let cells = grid.cell_count();
        let list_texels = |c: usize| lists.cell(c).len().div_ceil(4);
        let blocks = cells.div_ceil(LIST_BLOCK);
        let block_texels: Vec<usize> = (0..blocks)
            .into_par_iter()
            .map(|b| {
                (b * LIST_BLOCK..((b + 1) * LIST_BLOCK).min(cells))
                    .map(list_texels)
                    .sum()
            })
            .collect();
        let total: usize = block_texels.iter().sum();
        let fixed: usize = HEADER_TEXELS as usize
            + 2 * surface.materials.len()
            + shapes
                .iter()
                .map(|s| 2 + (2 * s.points.len()).div_ceil(4) + (2 * s.opening.len()).div_ceil(4))
                .sum::<usize>()
            + surface
                .profiles
                .iter()
                .map(|(_, p)| p.facet_materials.len().div_ceil(4))
                .sum::<usize>();
        let texels = fixed + SEGMENT_TEXELS as usize * segments.len() + total;
        let mut data: Vec<[f32; 4]> = Vec::with_capacity(
            texels.div_ceil(DATA_TEXTURE_WIDTH as usize) * DATA_TEXTURE_WIDTH as usize,
        );
        data.resize(HEADER_TEXELS as usize, [0.0; 4]);

        // Profiles first: segments refer to their offsets.
        let profiles_offset = data.len();
        let mut profile_offsets = Vec::with_capacity(shapes.len());
        for (shape, (_, profile)) in shapes.iter().zip(&surface.profiles) {
            profile_offsets.push(data.len() as f32);
            let n = shape.points.len();
            data.push([
                n as f32,
                shape.opening.len() as f32,
                shape.x_min as f32,
                shape.x_max as f32,
            ]);
            data.push([shape.y_min as f32, shape.y_max as f32, 0.0, 0.0]);
            push_packed(
                &mut data,
                shape.points.iter().flat_map(|p| [p.x as f32, p.y as f32]),
            );
            push_packed(
                &mut data,
                shape
                    .opening
                    .iter()
                    .flat_map(|&(lo, hi)| [lo as f32, hi as f32]),
            );
            push_packed(
                &mut data,
                profile
                    .facet_materials
                    .iter()
                    .map(|m| m.map_or(-1.0, |i| i as f32)),
            );
        }

        let materials_offset = data.len();
        for (_, m) in &surface.materials {
            data.push([
                m.diffuse.x as f32,
                m.diffuse.y as f32,
                m.diffuse.z as f32,
                m.shininess as f32,
            ]);
            data.push([
                m.specular.x as f32,
                m.specular.y as f32,
                m.specular.z as f32,
                0.0,
            ]);
        }

        let segments_offset = data.len();
        for s in segments {
            data.push([s.a.x as f32, s.a.y as f32, s.dir.x as f32, s.dir.y as f32]);
            data.push([
                s.length as f32,
                profile_offsets[s.profile],
                s.material as f32,
                s.path as f32,
            ]);
            for end in [&s.start, &s.end] {
                let kind = match end.kind {
                    EndKind::Free(Cap::Butt) => end_kind::BUTT,
                    EndKind::Free(Cap::Round) => end_kind::ROUND,
                    EndKind::Mitre => end_kind::MITRE,
                    EndKind::Intersected { .. } => end_kind::INTERSECTED,
                };
                data.push([
                    end.clip.normal.x as f32,
                    end.clip.normal.y as f32,
                    end.clip.offset as f32,
                    kind,
                ]);
            }
        }

        // Cell lists: each starts on a texel boundary, four segment indices a texel, −1 padding;
        // an entry near its segment's end stored as −(k + 1).
        let lists_offset = data.len();
        let mut grid_texels = Vec::with_capacity(grid.cell_count());
        for (c, &(h_max, h_min)) in cell_heights.iter().enumerate() {
            let items = lists.cell(c);
            let offset = if items.is_empty() {
                0
            } else {
                data.len() as u32
            };
            let near = &near_ends[lists.offsets[c] as usize..lists.offsets[c + 1] as usize];
            push_packed(
                &mut data,
                items
                    .iter()
                    .zip(near)
                    .map(|(&k, &near)| if near { -(k as f32) - 1.0 } else { k as f32 }),
            );
            let count = items.len() as u32 | cell_flag_bits[c];
            grid_texels.push([offset, count, h_max.to_bits(), h_min.to_bits()]);
        }

        let longest = (0..grid.cell_count())
            .map(|c| lists.cell(c).len())
            .max()
            .unwrap_or(0);
        if data.len() >= MAX_FLOAT_INDEX as usize || longest > cell_flags::COUNT_MASK as usize {
            return Err(PackError::TooLarge(data.len()));
        }
        data[0] = [
            FORMAT_VERSION as f32,
            segments.len() as f32,
            shapes.len() as f32,
            surface.materials.len() as f32,
        ];
        data[1] = [
            segments_offset as f32,
            profiles_offset as f32,
            materials_offset as f32,
            lists_offset as f32,
        ];
        data[2] = [
            grid.nx as f32,
            grid.ny as f32,
            grid.cell.x as f32,
            grid.cell.y as f32,
        ];
        data[3] = [
            grid.extent.x as f32,
            grid.extent.y as f32,
            slab.0 as f32,
            slab.1 as f32,
        ];
        data[4] = [surface.base_material as f32, epsilon as f32, 0.0, 0.0];

        let data_width = DATA_TEXTURE_WIDTH;
        let data_height = (data.len() as u32).div_ceil(data_width);
        data.resize((data_width * data_height) as usize, [0.0; 4]);
        Ok(PackedTextures {
            grid_texels,
            data_texels: data,
            data_width,
            data_height,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bake::BakedSurface;
    use crate::bake::cells;
    use crate::bake::golden::{brick_wall, polylines, scratches, surface};
    use crate::scene::{GridSpec, Mesh};

    /// The parallel packing gives the serial one's textures on random bakes (more cells than
    /// a block holds, empty cells between full ones).
    #[test]
    fn parallel_packing_matches_the_serial_one() {
        let mesh = Mesh::Plane {
            size: glam::DVec2::ONE,
        };
        for s in [
            surface(scratches(5000, 11, 1.0), GridSpec::Auto),
            surface(polylines(1500, 12), GridSpec::Fixed { nx: 97, ny: 61 }),
            surface(brick_wall(10, 10), GridSpec::Auto),
            surface(Vec::new(), GridSpec::Auto),
        ] {
            let baked = BakedSurface::bake(&s, &mesh).expect("bakes");
            let c = cells::rasterise(&baked.grid, &baked.segments, &baked.shapes, baked.epsilon);
            let expected = reference::pack(
                &s,
                &baked.grid,
                &baked.segments,
                &baked.shapes,
                &c.lists,
                &c.near_ends,
                &c.heights,
                &c.flags,
                baked.slab,
                baked.epsilon,
            );
            assert_eq!(Ok(baked.textures), expected);
        }
    }
}
