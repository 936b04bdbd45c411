//! Property-based fuzz targets (proptest) for the scene parser and the bake (issue 14).
//!
//! - The parser, given arbitrary JSON documents, mutations of a valid scene and arbitrary
//!   text, returns a scene or a `SceneError` and never panics; an error on a mutated scene
//!   names a field of the scene.
//! - The bake, given random valid surfaces (random polylines, profiles, caps, closed paths,
//!   grids), never panics, lists only existing segments in existing cells, and stays within
//!   the bounds `limits::check_bake` promised before it ran.

use groovers_core::{BakedSurface, limits, parse_scene_json, parse_scene_value};
use proptest::prelude::*;
use serde_json::{Value, json};

fn valid_scene() -> Value {
    json!({
        "groovers_scene": 1,
        "camera": {"eye": [0.5, -0.6, 0.8], "target": [0.5, 0.5, 0.0], "up": [0, 0, 1],
                   "projection": "perspective", "fov_y_deg": 40},
        "lights": [{"type": "directional", "to_light": [0.3, -0.4, 0.85]},
                   {"type": "point", "position": [0.2, 0.2, 1.0], "intensity": 1.5}],
        "ambient": [0.08, 0.08, 0.08],
        "background": [0.05, 0.05, 0.05, 1.0],
        "mesh": {"type": "plane", "size": [1, 1]},
        "surface": {
            "base_material": "stone",
            "materials": {"stone": {"diffuse": [0.6, 0.55, 0.5]},
                          "groove": {"diffuse": [0.2, 0.18, 0.16], "shininess": 64}},
            "profiles": {"v": {"points": [[-0.02, 0], [0, -0.015], [0.02, 0]]},
                         "sq": {"points": [[-0.03, 0], [-0.03, -0.02], [0.03, -0.02], [0.03, 0]],
                                "facet_materials": ["groove", null, "stone"]}},
            "paths": [{"points": [[0.1, 0.2], [0.9, 0.8]], "profile": "v", "material": "groove"},
                      {"points": [[0.2, 0.2], [0.4, 0.2], [0.3, 0.4]], "profile": "sq",
                       "closed": true, "cap": "butt"}],
            "grid": "auto"
        },
        "render": {"width": 64, "height": 48, "shadows": true, "antialias": "none"}
    })
}

fn any_json() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        any::<i64>().prop_map(|n| json!(n)),
        any::<f64>()
            .prop_filter("JSON numbers are finite", |x| x.is_finite())
            .prop_map(|x| json!(x)),
        "[a-z_]{0,8}".prop_map(Value::String),
    ];
    leaf.prop_recursive(6, 64, 8, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::vec(("[a-z_]{1,12}", inner), 0..6)
                .prop_map(|kv| Value::Object(kv.into_iter().collect())),
        ]
    })
}

/// Every place in `v`, as a list of steps (object keys or array indices).
fn places(v: &Value, here: Vec<Value>, out: &mut Vec<Vec<Value>>) {
    out.push(here.clone());
    match v {
        Value::Object(m) => {
            for (k, child) in m {
                let mut p = here.clone();
                p.push(json!(k));
                places(child, p, out);
            }
        }
        Value::Array(a) => {
            for (i, child) in a.iter().enumerate() {
                let mut p = here.clone();
                p.push(json!(i));
                places(child, p, out);
            }
        }
        _ => {}
    }
}

fn at<'a>(v: &'a mut Value, steps: &[Value]) -> &'a mut Value {
    steps.iter().fold(v, |node, step| match step {
        Value::String(k) => &mut node[k.as_str()],
        other => &mut node[other.as_u64().unwrap() as usize],
    })
}

const TOP_KEYS: [&str; 8] = [
    "groovers_scene",
    "camera",
    "lights",
    "ambient",
    "background",
    "mesh",
    "surface",
    "render",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_json_never_panics(doc in any_json()) {
        let _ = parse_scene_value(&doc);
    }

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        let _ = parse_scene_json(&text);
        let _ = parse_scene_json(&format!("{{\"groovers_scene\": 1, {text}}}"));
    }

    #[test]
    fn mutated_scenes_fail_naming_a_field(
        picks in prop::collection::vec((any::<prop::sample::Index>(), any_json(), 0..3u8), 1..4)
    ) {
        let mut doc = valid_scene();
        for (index, value, action) in picks {
            let mut all = Vec::new();
            places(&doc, Vec::new(), &mut all);
            let steps = index.get(&all[1..]).clone();
            let (last, parent_steps) = steps.split_last().unwrap();
            let parent = at(&mut doc, parent_steps);
            match (action, parent, last) {
                (0, Value::Object(m), Value::String(k)) => {
                    m.shift_remove(k.as_str());
                }
                (1, Value::Object(m), _) => {
                    m.insert("zz_unknown".into(), value);
                }
                (_, parent, _) => *at(parent, std::slice::from_ref(last)) = value,
            }
        }
        if let Err(e) = parse_scene_value(&doc) {
            let head = e.path.split(['.', '[']).next().unwrap_or("");
            // An unknown key added at the top is named itself.
            prop_assert!(head.is_empty() || head == "zz_unknown" || TOP_KEYS.contains(&head), "{e}");
        }
    }

}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn random_surfaces_bake_within_their_limits(
        paths in prop::collection::vec(
            (prop::collection::vec((0.0..1.0f64, 0.0..1.0f64), 2..6), any::<bool>(), any::<bool>(), 0..2usize),
            0..6),
        grid in prop_oneof![Just(json!("auto")), (1..40u32, 1..40u32).prop_map(|(a, b)| json!([a, b]))],
        width in 0.005..0.2f64,
    ) {
        let mut doc = valid_scene();
        doc["surface"]["grid"] = grid;
        doc["surface"]["profiles"]["v"]["points"] = json!([[-width, 0], [0, -width], [width, 0]]);
        doc["surface"]["paths"] = Value::Array(paths.iter().map(|(points, closed, butt, profile)| {
            let profile = ["v", "sq"][*profile];
            json!({
            "points": points.iter().map(|&(x, y)| [x, y]).collect::<Vec<_>>(),
            "profile": profile,
            "closed": *closed && points.len() >= 3,
            "cap": if *butt { "butt" } else { "round" },
        })}).collect());
        // Random polylines may be invalid (too short, self-crossing): those are refused by name.
        let Ok(scene) = parse_scene_value(&doc) else { return Ok(()) };
        let size = limits::check_bake(&scene.surface, &scene.mesh).unwrap();
        let baked = BakedSurface::bake(&scene.surface, &scene.mesh).unwrap();
        let cells = baked.grid.cell_count();
        prop_assert_eq!(baked.lists.offsets.len(), cells + 1);
        prop_assert!(baked.lists.items.iter().all(|&k| (k as usize) < baked.segments.len()));
        prop_assert!(size.entries >= baked.lists.items.len() as u64);
        // The data texture is padded to whole rows of DATA_TEXTURE_WIDTH texels.
        let width = u64::from(groovers_core::bake::pack::DATA_TEXTURE_WIDTH);
        prop_assert!(size.texels.div_ceil(width) * width >= baked.textures.data_texels.len() as u64);
        prop_assert_eq!(baked.textures.grid_texels.len(), cells);
    }
}
