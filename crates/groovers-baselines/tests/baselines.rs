//! The comparison baselines on a real adapter (lavapipe is enough): a synthetic V-groove
//! height field seen straight down orthographically, each baseline's position AOV against the
//! height function, its colour against the shading of docs/semantics.md, and its self-shadows against
//! the groove's analytic shadow line. Skipped where wgpu finds no adapter, unless
//! GROOVERS_REQUIRE_GPU=1.

use glam::{DVec2, DVec3};
use groovers_baselines::mesh::resample_vertex_heights;
use groovers_baselines::{MapsRef, MeshSurface, ReliefSteps, ReliefSurface, TexturedPlane};
use groovers_core::scene::{Material, parse_view_json};
use groovers_gpu::{Aovs, Backend, FrameImages, FrameRequest, GpuContext, GpuError};

/// The groove: along v at u = 0.5, half-width W, depth D (walls of slope S = D/W).
// Off the vertex and texel grids, so that the kinks fall between samples.
const U0: f64 = 0.5037;
const W: f64 = 0.2411;
const D: f64 = 0.1;
const S: f64 = D / W;

fn height(u: f64) -> f64 {
    -D * (1.0 - (u - U0).abs() / W).max(0.0)
}

fn normal(u: f64) -> [f32; 3] {
    let slope = if (u - U0).abs() >= W {
        0.0
    } else if u < U0 {
        -S
    } else {
        S
    };
    let n = DVec3::new(-slope, 0.0, 1.0).normalize();
    [n.x as f32, n.y as f32, n.z as f32]
}

struct Maps {
    width: u32,
    height: u32,
    heights: Vec<f32>,
    normals: Vec<[f32; 3]>,
    materials: Vec<i32>,
}

impl Maps {
    /// The groove's maps at texel centres, as groovers_core::maps::bake_maps lays them out.
    fn groove(width: u32, height: u32) -> Self {
        let mut m = Maps {
            width,
            height,
            heights: Vec::new(),
            normals: Vec::new(),
            materials: Vec::new(),
        };
        for _j in 0..height {
            for i in 0..width {
                let u = (i as f64 + 0.5) / width as f64;
                m.heights.push(height_of(u));
                m.normals.push(normal(u));
                m.materials.push(((u - U0).abs() < W) as i32);
            }
        }
        m
    }

    fn view(&self) -> MapsRef<'_> {
        MapsRef {
            width: self.width,
            height: self.height,
            heights: &self.heights,
            normals: &self.normals,
            materials: &self.materials,
        }
    }
}

fn height_of(u: f64) -> f32 {
    height(u) as f32
}

fn materials() -> Vec<Material> {
    vec![
        Material {
            diffuse: DVec3::new(0.6, 0.4, 0.2),
            specular: DVec3::ZERO,
            shininess: 1.0,
        },
        Material {
            diffuse: DVec3::new(0.2, 0.3, 0.5),
            specular: DVec3::ZERO,
            shininess: 1.0,
        },
    ]
}

/// Straight down on the unit plane, which fills the `size`² image exactly.
fn top_down(lights: &str, shadows: bool) -> String {
    format!(
        r#"{{"groovers_scene": 1,
        "camera": {{"eye": [0.5, 0.5, 1.0], "target": [0.5, 0.5, 0.0], "up": [0, 1, 0],
                    "projection": "orthographic", "ortho_height": 1.0}},
        "lights": {lights}, "ambient": [0.5, 0.5, 0.5], "background": [0.2, 0.4, 0.6, 0.5],
        "render": {{"width": 48, "height": 48, "shadows": {shadows}}}}}"#
    )
}

const SIDE: u32 = 64;

#[path = "../../groovers-gpu/tests/support/adapter.rs"]
mod adapter;

fn context() -> Option<GpuContext> {
    adapter::or_skip(GpuContext::new(Backend::Auto))
}

fn all_aovs() -> Aovs {
    Aovs {
        color: true,
        position: true,
        normal: true,
        material: true,
        depth: true,
    }
}

/// The u of pixel column i (pixel centres, which are also the maps' texel centres here).
fn pixel_u(i: u32) -> f64 {
    (i as f64 + 0.5) / SIDE as f64
}

/// Every pixel hits, at the pixel's own (u, v), within `tol` of the height function, with the
/// right material and depth 1 − h.
fn check_positions(f: &FrameImages, tol: f64, what: &str) {
    let pos = f.position.as_ref().unwrap();
    let mat = f.material.as_ref().unwrap();
    let depth = f.depth.as_ref().unwrap();
    let mut worst = 0.0f64;
    for j in 0..SIDE {
        for i in 0..SIDE {
            let k = (j * SIDE + i) as usize;
            let p = &pos[4 * k..4 * k + 4];
            assert_eq!(p[3], 1.0, "{what}: pixel ({i}, {j}) missed");
            let (u, v) = (pixel_u(i), 1.0 - (j as f64 + 0.5) / SIDE as f64);
            assert!((p[0] as f64 - u).abs() < 1e-5 && (p[1] as f64 - v).abs() < 1e-5);
            let err = (p[2] as f64 - height(p[0] as f64)).abs();
            worst = worst.max(err);
            assert!(
                err <= tol,
                "{what}: pixel ({i}, {j}) at h {} vs {}",
                p[2],
                height(u)
            );
            assert!(((1.0 - p[2]) as f64 - depth[k] as f64).abs() < 1e-5);
            // Materials are nearest-texel, so only away from the groove's edge.
            if ((u - U0).abs() - W).abs() > 1.5 / SIDE as f64 {
                assert_eq!(
                    mat[k],
                    ((u - U0).abs() < W) as i32,
                    "{what}: material at ({i}, {j})"
                );
            }
        }
    }
    eprintln!("{what}: worst height error {worst:.2e} (tolerance {tol:.2e})");
}

fn srgb8(c: f64) -> u8 {
    (255.0 * groovers_gpu::uniforms::srgb_encode(c) + 0.5).floor() as u8
}

/// Lit by one directional light from +u at a low elevation (tan e = 1/10 < S): the bottom of
/// the groove's left wall, where u0 − u < W (S − tan e)/(S + tan e), lies in the shadow of the
/// right wall; the right wall faces away from the light.
fn check_shadows(f: &FrameImages, margin: f64, what: &str) {
    let color = f.color.as_ref().unwrap();
    let tan_e: f64 = 0.1;
    let l = DVec3::new(1.0, 0.0, tan_e).normalize();
    let line = W * (S - tan_e) / (S + tan_e);
    let groove = materials()[1].diffuse;
    let n_left = DVec3::new(S, 0.0, 1.0).normalize();
    let lit = groove * (0.5 + n_left.dot(l));
    let dark = groove * 0.5;
    let j = SIDE / 2;
    let mut checked = 0;
    for i in 0..SIDE {
        let u = pixel_u(i);
        let a = U0 - u;
        if a <= margin || a >= W - margin {
            continue;
        }
        let expect = if a < line - margin {
            dark
        } else if a > line + margin {
            lit
        } else {
            continue;
        };
        let k = 4 * (j * SIDE + i) as usize;
        let got = &color[k..k + 3];
        let want = [srgb8(expect.x), srgb8(expect.y), srgb8(expect.z)];
        for c in 0..3 {
            assert!(
                (got[c] as i32 - want[c] as i32).abs() <= 2,
                "{what}: pixel {i} (u0 − u = {a:.3}, shadow line {line:.3}): {got:?} vs {want:?}"
            );
        }
        checked += 1;
    }
    assert!(checked >= 4, "{what}: only {checked} pixels checked");
}

#[test]
fn relief_mapping_finds_the_height_field() {
    let Some(ctx) = context() else { return };
    // A finer map than the image, so that the bilinear filter is exercised.
    let maps = Maps::groove(96, 64);
    let steps = ReliefSteps::default();
    let surface =
        ReliefSurface::upload(&ctx, &maps.view(), &materials(), DVec2::ONE, None).unwrap();
    assert_eq!(surface.bytes(), 96 * 64 * (4 + 16 + 2) + 2 * 32);
    let view = parse_view_json(&top_down("[]", true)).unwrap();
    let req = FrameRequest {
        view: &view,
        width: SIDE,
        height: SIDE,
        aovs: all_aovs(),
    };
    let f = surface.render(&ctx, &req, steps).unwrap();
    // The binary refinement's bracket, plus the bilinear filter's error at the kinks (S times
    // half a texel).
    let tol = steps.height_error(surface.h_range()) + S * 0.5 / 96.0 + 1e-5;
    check_positions(&f, tol, "relief");
    // Ambient only: the flat base's colour.
    let c = f.color.as_ref().unwrap();
    assert_eq!(&c[0..4], &[srgb8(0.3), srgb8(0.2), srgb8(0.1), 255]);

    let lit = top_down(
        r#"[{"type": "directional", "to_light": [1, 0, 0.1]}]"#,
        true,
    );
    let view = parse_view_json(&lit).unwrap();
    let req = FrameRequest { view: &view, ..req };
    let f = surface.render(&ctx, &req, steps).unwrap();
    check_shadows(&f, 2.0 / 96.0, "relief");
    assert_eq!(surface.time(&ctx, &req, steps, 2).unwrap().len(), 2);
}

#[test]
fn the_mesh_is_the_height_field_up_to_its_triangulation() {
    let Some(ctx) = context() else { return };
    let maps = Maps::groove(128, 128);
    for (n, exact) in [(65u32, true), (129, false)] {
        let heights: Vec<f32> = if exact {
            (0..n)
                .flat_map(|_j| (0..n).map(move |i| height_of(i as f64 / (n - 1) as f64)))
                .collect()
        } else {
            resample_vertex_heights(&maps.view(), n, DVec2::ONE)
        };
        let surface =
            MeshSurface::upload(&ctx, &maps.view(), &heights, n, &materials(), 0, DVec2::ONE)
                .unwrap();
        let fixed = ((n * n + 4 * n + 8) * 12 + ((n - 1) * (n - 1) + 4 * (n - 1) + 4) * 24)
            as usize
            + 128 * 128 * 18
            + 64;
        assert_eq!(surface.bytes(), fixed);
        let view = parse_view_json(&top_down("[]", true)).unwrap();
        let req = FrameRequest {
            view: &view,
            width: SIDE,
            height: SIDE,
            aovs: all_aovs(),
        };
        let f = surface.render(&ctx, &req).unwrap();
        // Linear interpolation of the V between vertices c = 1/(n − 1) apart: S c/2 at a kink;
        // resampled vertex heights add the map's bilinear error there (S times half a texel).
        let c = 1.0 / (n - 1) as f64;
        let resampling = if exact { 0.0 } else { S * 0.5 / 128.0 };
        check_positions(&f, S * c / 2.0 + resampling + 1e-5, &format!("mesh {n}²"));

        let lit = top_down(
            r#"[{"type": "directional", "to_light": [1, 0, 0.1]}]"#,
            true,
        );
        let view = parse_view_json(&lit).unwrap();
        let req = FrameRequest { view: &view, ..req };
        let f = surface.render(&ctx, &req).unwrap();
        // The mesh rounds the rim that casts the shadow over one facet (c) and, resampled, over
        // a map texel; a shadow-map texel is ~1/2048 of the light's view.
        check_shadows(&f, c + 2.0 / 128.0, &format!("mesh {n}²"));
        assert_eq!(surface.shadow_map_layers(), 1);
        assert_eq!(surface.bytes(), fixed + 2048 * 2048 * 4);
        assert_eq!(surface.time(&ctx, &req, 2).unwrap().len(), 2);
    }
}

#[test]
fn the_textured_plane_shows_its_texture() {
    let Some(ctx) = context() else { return };
    let rgba: Vec<u8> = (0..SIDE * SIDE)
        .flat_map(|k| {
            let (i, j) = (k % SIDE, k / SIDE);
            [(i * 5) as u8, (j * 5) as u8, ((i ^ j) * 3) as u8, 255]
        })
        .collect();
    let plane = TexturedPlane::upload(&ctx, &rgba, SIDE, SIDE, DVec2::ONE).unwrap();
    assert_eq!(plane.bytes(), (SIDE * SIDE * 4) as usize);
    let view = parse_view_json(&top_down("[]", true)).unwrap();
    let req = FrameRequest {
        view: &view,
        width: SIDE,
        height: SIDE,
        aovs: all_aovs(),
    };
    let f = plane.render(&ctx, &req).unwrap();
    assert_eq!(f.color.as_ref().unwrap(), &rgba);
    assert!(f.material.as_ref().unwrap().iter().all(|&m| m == 0));
    assert!(
        f.depth
            .as_ref()
            .unwrap()
            .iter()
            .all(|&d| (d - 1.0).abs() < 1e-6)
    );
    assert_eq!(plane.time(&ctx, &req, 2).unwrap().len(), 2);
}

#[test]
fn bad_maps_are_refused() {
    let Some(ctx) = context() else { return };
    let maps = Maps::groove(8, 8);
    let mut bad = maps.view();
    bad.heights = &maps.heights[..10];
    assert!(matches!(
        ReliefSurface::upload(&ctx, &bad, &materials(), DVec2::ONE, None),
        Err(GpuError::InvalidInput(_))
    ));
    assert!(matches!(
        ReliefSurface::upload(&ctx, &maps.view(), &materials()[..1], DVec2::ONE, None),
        Err(GpuError::InvalidInput(_))
    ));
    assert!(matches!(
        ReliefSurface::upload(
            &ctx,
            &maps.view(),
            &materials(),
            DVec2::ONE,
            Some((-0.01, 0.0))
        ),
        Err(GpuError::InvalidInput(_))
    ));
}
