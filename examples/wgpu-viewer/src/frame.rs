//! The `Frame` uniform, computed from the manifest's `view` and written at the byte offsets
//! its `shader.structs` give (so nothing here hard-codes the layout).
//!
//! The camera maths is docs/scene-format.md's, done in f64 and rounded to f32 once at the
//! end, in the same order groovers does it: then every pixel's ray is bit for bit the same
//! as in `groovers render`, and so is the image.

use glam::{DMat4, DVec3, DVec4};
use serde_json::Value;

/// A uniform struct's bytes, filled field by field by name.
struct Writer<'a> {
    structs: &'a Value,
    bytes: Vec<u8>,
}

impl Writer<'_> {
    /// `key` ("offset" or "size", in bytes) of `field` in struct `name`.
    fn field(&self, name: &str, field: &str, key: &str) -> Result<usize, String> {
        self.structs[name]["fields"]
            .as_array()
            .and_then(|fields| fields.iter().find(|f| f["name"] == field))
            .and_then(|f| f[key].as_u64())
            .map(|o| o as usize)
            .ok_or(format!("manifest.json: struct {name} has no field {field}"))
    }

    /// The byte offset of `field` in struct `name`.
    fn offset(&self, name: &str, field: &str) -> Result<usize, String> {
        self.field(name, field, "offset")
    }

    /// Writes `words` (f32 or u32 bit patterns, little-endian as WGSL's host layout is on
    /// every wgpu target) at `at`.
    fn put(&mut self, at: usize, words: &[u32]) {
        for (k, w) in words.iter().enumerate() {
            self.bytes[at + 4 * k..at + 4 * k + 4].copy_from_slice(&w.to_le_bytes());
        }
    }

    fn floats(&mut self, at: usize, values: &[f32]) {
        let words: Vec<u32> = values.iter().map(|v| v.to_bits()).collect();
        self.put(at, &words);
    }
}

fn number(v: &Value, what: &str) -> Result<f64, String> {
    v.as_f64()
        .ok_or(format!("manifest.json: {what} is not a number"))
}

fn vec3(v: &Value, what: &str) -> Result<DVec3, String> {
    let xs = v
        .as_array()
        .filter(|a| a.len() >= 3)
        .ok_or(format!("manifest.json: {what} is not a 3-vector"))?;
    Ok(DVec3::new(
        number(&xs[0], what)?,
        number(&xs[1], what)?,
        number(&xs[2], what)?,
    ))
}

fn v4(v: DVec3, w: f64) -> [f32; 4] {
    [v.x as f32, v.y as f32, v.z as f32, w as f32]
}

/// The standard sRGB curve of a linear value (the background is cleared to, and returned as,
/// encoded colour).
fn srgb_encode(c: f64) -> f64 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.0031308 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The camera of the manifest's view.
struct Camera {
    eye: DVec3,
    forward: DVec3,
    right: DVec3,
    up: DVec3,
    perspective: bool,
    /// tan(fov_y / 2) for perspective, ortho_height / 2 for orthographic.
    k: f64,
}

impl Camera {
    fn new(c: &Value) -> Result<Self, String> {
        let eye = vec3(&c["eye"], "view.camera.eye")?;
        let target = vec3(&c["target"], "view.camera.target")?;
        let up = vec3(&c["up"], "view.camera.up")?;
        let forward = (target - eye).normalize();
        let right = forward.cross(up).normalize();
        let perspective = c["projection"] == "perspective";
        let k = if perspective {
            (number(&c["fov_y_deg"], "view.camera.fov_y_deg")?.to_radians() * 0.5).tan()
        } else {
            number(&c["ortho_height"], "view.camera.ortho_height")? * 0.5
        };
        Ok(Self {
            eye,
            forward,
            right,
            up: right.cross(forward),
            perspective,
            k,
        })
    }

    /// World → clip (wgpu's depth 0..1) such that every point on a pixel's ray lands on that
    /// pixel's centre; `near` and `far` only need to enclose the proxy.
    fn view_projection(&self, aspect: f64, near: f64, far: f64) -> DMat4 {
        let (f, r, u, e) = (self.forward, self.right, self.up, self.eye);
        let view = DMat4::from_cols(
            DVec4::new(r.x, u.x, -f.x, 0.0),
            DVec4::new(r.y, u.y, -f.y, 0.0),
            DVec4::new(r.z, u.z, -f.z, 0.0),
            DVec4::new(-r.dot(e), -u.dot(e), f.dot(e), 1.0),
        );
        let projection = if self.perspective {
            let depth_scale = far / (near - far);
            let s = 1.0 / self.k;
            DMat4::from_cols(
                DVec4::new(s / aspect, 0.0, 0.0, 0.0),
                DVec4::new(0.0, s, 0.0, 0.0),
                DVec4::new(0.0, 0.0, depth_scale, -1.0),
                DVec4::new(0.0, 0.0, near * depth_scale, 0.0),
            )
        } else {
            let half = self.k;
            DMat4::from_cols(
                DVec4::new(1.0 / (half * aspect), 0.0, 0.0, 0.0),
                DVec4::new(0.0, 1.0 / half, 0.0, 0.0),
                DVec4::new(0.0, 0.0, 1.0 / (near - far), 0.0),
                DVec4::new(0.0, 0.0, near / (near - far), 1.0),
            )
        };
        projection * view
    }
}

/// The bytes of the `frame` uniform for a `width` × `height` image of the manifest's view.
pub fn frame_uniform(manifest: &Value, width: u32, height: u32) -> Result<Vec<u8>, String> {
    let structs = &manifest["shader"]["structs"];
    let size = structs["Frame"]["size"]
        .as_u64()
        .ok_or("manifest.json: shader.structs.Frame.size is missing")?;
    let mut w = Writer {
        structs,
        bytes: vec![0; size as usize],
    };
    let view = &manifest["view"];
    let extents = &manifest["extents"];
    let sx = number(&extents["plane_size"][0], "extents.plane_size")?;
    let sy = number(&extents["plane_size"][1], "extents.plane_size")?;
    let h_top = number(&extents["h_top"], "extents.h_top")?;
    let camera = Camera::new(&view["camera"])?;

    // A depth range that encloses the proxy from this eye: twice its farthest corner, plus 1.
    let far = [(0.0, 0.0), (sx, 0.0), (0.0, sy), (sx, sy)]
        .iter()
        .map(|&(x, y)| (DVec3::new(x, y, h_top) - camera.eye).length())
        .fold(0.0, f64::max)
        * 2.0
        + 1.0;
    let aspect = width as f64 / height as f64;
    let m = camera.view_projection(aspect, far * 1e-6, far);
    w.floats(
        w.offset("Frame", "view_proj")?,
        &m.as_mat4().to_cols_array(),
    );
    w.floats(w.offset("Frame", "eye")?, &v4(camera.eye, 1.0));
    w.floats(w.offset("Frame", "forward")?, &v4(camera.forward, 0.0));
    w.floats(w.offset("Frame", "right")?, &v4(camera.right, 0.0));
    w.floats(w.offset("Frame", "up")?, &v4(camera.up, 0.0));
    w.floats(
        w.offset("Frame", "ambient")?,
        &v4(vec3(&view["ambient"], "view.ambient")?, 0.0),
    );
    let bg = |i: usize| number(&view["background"][i], "view.background");
    w.floats(
        w.offset("Frame", "background")?,
        &[
            srgb_encode(bg(0)?) as f32,
            srgb_encode(bg(1)?) as f32,
            srgb_encode(bg(2)?) as f32,
            bg(3)? as f32,
        ],
    );
    let ortho = if camera.perspective { 0.0 } else { 1.0 };
    w.floats(
        w.offset("Frame", "view")?,
        &[width as f32, height as f32, camera.k as f32, ortho],
    );
    w.floats(
        w.offset("Frame", "proxy")?,
        &[sx as f32, sy as f32, h_top as f32, 0.0],
    );

    let lights = view["lights"].as_array().cloned().unwrap_or_default();
    let lights_at = w.offset("Frame", "lights")?;
    let light_size = structs["Light"]["size"]
        .as_u64()
        .ok_or("manifest.json: shader.structs.Light.size is missing")?
        as usize;
    let capacity = w.field("Frame", "lights", "size")? / light_size;
    if lights.len() > capacity {
        return Err(format!(
            "the view has {} lights, the shader takes {capacity}",
            lights.len()
        ));
    }
    for (i, light) in lights.iter().enumerate() {
        let at = lights_at + i * light_size;
        let radiance = vec3(&light["color"], "view.lights[].color")?
            * number(&light["intensity"], "view.lights[].intensity")?;
        let (kind, vector) = if light["type"] == "point" {
            (
                1.0,
                v4(vec3(&light["position"], "view.lights[].position")?, 1.0),
            )
        } else {
            (
                0.0,
                v4(vec3(&light["to_light"], "view.lights[].to_light")?, 0.0),
            )
        };
        w.floats(at + w.offset("Light", "kind")?, &[kind, 0.0, 0.0, 0.0]);
        w.floats(at + w.offset("Light", "vector")?, &vector);
        w.floats(at + w.offset("Light", "radiance")?, &v4(radiance, 0.0));
    }
    // Light count, shadows on, AOV mask (none: this viewer wants colour only), samples a pixel
    // side (the one-pass shader always takes the pixel centre).
    let shadows = view["render"]["shadows"].as_bool().unwrap_or(true);
    w.put(
        w.offset("Frame", "flags")?,
        &[lights.len() as u32, shadows as u32, 0, 1],
    );
    Ok(w.bytes)
}
