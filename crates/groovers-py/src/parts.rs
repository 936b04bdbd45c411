//! The parts of a scene that `groovers.scene`'s builders wrap: `Material`, `Profile`, `Path`,
//! `Camera`, `DirectionalLight` and `PointLight`, each the typed values it was made with.
//!
//! A part is not validated when it is made: its values are checked once, with the scene's
//! field paths, when a `Surface` or `Scene` is made of it (`scene.rs`'s `from_parts`). Each part
//! writes its scene v1 form once, as a [`Plain`] tree: that tree is its `to_dict()` (where a
//! NaN stays a NaN, as it was given) and the document the validator reads (where a NaN is not
//! plain data, so the caller's Python walk names its field instead).

use crate::plain::{from_py, not_plain, to_py};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use serde_json::{Map, Number, Value};
use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

/// A part's scene v1 form, numbers as given (possibly non-finite).
pub(crate) enum Plain {
    Null,
    Bool(bool),
    Float(f64),
    Str(String),
    List(Vec<Plain>),
    /// Keys in the order docs/scene-format.md gives them.
    Map(Vec<(&'static str, Plain)>),
    /// Plain data checked already (a path's `curve` or `perturb`).
    Json(Value),
    /// Data given for a `curve` or `perturb` that is not plain (a NaN in it, say): the
    /// validator refuses it, and the Python walk then names the field.
    Data(Py<PyAny>),
}

impl Plain {
    fn floats(xs: &[f64]) -> Plain {
        Plain::List(xs.iter().map(|&x| Plain::Float(x)).collect())
    }

    fn text(s: &str) -> Plain {
        Plain::Str(s.to_owned())
    }

    /// The tree as the validator's document, or a `TypeError` (not plain data) where a number
    /// is not finite or data is not plain. (It takes the tree, so that its strings and lists
    /// move into the document: a surface's paths are many.)
    pub(crate) fn into_value(self, py: Python<'_>) -> PyResult<Value> {
        Ok(match self {
            Plain::Null => Value::Null,
            Plain::Bool(b) => Value::Bool(b),
            Plain::Float(x) => Number::from_f64(x)
                .map(Value::Number)
                .ok_or_else(|| not_plain("a non-finite number"))?,
            Plain::Str(s) => Value::String(s),
            Plain::List(items) => Value::Array(
                items
                    .into_iter()
                    .map(|p| p.into_value(py))
                    .collect::<PyResult<_>>()?,
            ),
            Plain::Map(entries) => {
                let mut map = Map::with_capacity(entries.len());
                for (k, v) in entries {
                    map.insert(k.to_owned(), v.into_value(py)?);
                }
                Value::Object(map)
            }
            Plain::Json(v) => v,
            Plain::Data(obj) => from_py(obj.bind(py))?,
        })
    }

    /// The tree as new Python data (a NaN as a float NaN).
    pub(crate) fn to_py<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(match self {
            Plain::Null => py.None().into_bound(py),
            Plain::Bool(b) => pyo3::types::PyBool::new(py, *b).to_owned().into_any(),
            Plain::Float(x) => (*x).into_pyobject(py)?.into_any(),
            Plain::Str(s) => s.into_pyobject(py)?.into_any(),
            Plain::List(items) => {
                let list = PyList::empty(py);
                for item in items {
                    list.append(item.to_py(py)?)?;
                }
                list.into_any()
            }
            Plain::Map(entries) => {
                let dict = PyDict::new(py);
                for (k, v) in entries {
                    dict.set_item(*k, v.to_py(py)?)?;
                }
                dict.into_any()
            }
            Plain::Json(v) => to_py(py, v)?,
            // A copy, so that a caller's change to it cannot change the part.
            Plain::Data(obj) => py
                .import("copy")?
                .call_method1("deepcopy", (obj.bind(py),))?,
        })
    }

    /// Equal as scene data (`Data` as Python compares it).
    fn same(&self, other: &Plain, py: Python<'_>) -> PyResult<bool> {
        Ok(match (self, other) {
            (Plain::Null, Plain::Null) => true,
            (Plain::Bool(a), Plain::Bool(b)) => a == b,
            (Plain::Float(a), Plain::Float(b)) => a == b,
            (Plain::Str(a), Plain::Str(b)) => a == b,
            (Plain::List(a), Plain::List(b)) => {
                a.len() == b.len() && all_same(a.iter().zip(b), py)?
            }
            (Plain::Map(a), Plain::Map(b)) => {
                a.len() == b.len()
                    && a.iter().zip(b).all(|((ka, _), (kb, _))| ka == kb)
                    && all_same(a.iter().map(|e| &e.1).zip(b.iter().map(|e| &e.1)), py)?
            }
            (Plain::Json(a), Plain::Json(b)) => a == b,
            (Plain::Data(a), Plain::Data(b)) => a.bind(py).eq(b.bind(py))?,
            _ => false,
        })
    }

    /// Hashes what [`Plain::same`] compares, but for `Json` and `Data` (a path's `curve` and
    /// `perturb`, left out of the hash as dicts are unhashable), and with -0.0 as 0.0.
    fn hash_into(&self, h: &mut DefaultHasher) {
        match self {
            Plain::Null | Plain::Json(_) | Plain::Data(_) => 0u8.hash(h),
            Plain::Bool(b) => b.hash(h),
            Plain::Float(x) => (x + 0.0).to_bits().hash(h),
            Plain::Str(s) => s.hash(h),
            Plain::List(items) => {
                items.len().hash(h);
                items.iter().for_each(|p| p.hash_into(h));
            }
            Plain::Map(entries) => {
                for (k, v) in entries {
                    k.hash(h);
                    v.hash_into(h);
                }
            }
        }
    }
}

fn all_same<'a>(
    mut pairs: impl Iterator<Item = (&'a Plain, &'a Plain)>,
    py: Python<'_>,
) -> PyResult<bool> {
    pairs.try_fold(true, |acc, (a, b)| Ok(acc && a.same(b, py)?))
}

/// A part: its scene v1 form.
pub(crate) trait Part {
    /// The part as docs/scene-format.md writes it.
    fn plain(&self, py: Python<'_>) -> Plain;
}

fn equal<T: Part>(a: &T, b: &T, py: Python<'_>) -> PyResult<bool> {
    a.plain(py).same(&b.plain(py), py)
}

fn hash<T: Part>(a: &T, py: Python<'_>) -> u64 {
    let mut h = DefaultHasher::new();
    a.plain(py).hash_into(&mut h);
    h.finish()
}

/// `obj` kept as plain data when it is, else as it is (for `curve` and `perturb`).
fn data(obj: Option<&Bound<'_, PyAny>>) -> Option<Plain> {
    obj.map(|o| match from_py(o) {
        Ok(v) => Plain::Json(v),
        Err(_) => Plain::Data(o.clone().unbind()),
    })
}

/// `obj` as (x, y) points where it is a list or tuple of lists or tuples of two plain floats
/// or ints, as points are usually given; otherwise a `TypeError`, for the caller to coerce it
/// in Python (which names what is wrong, or accepts numpy data and other iterables) and pass
/// the tuples it makes. Nothing is consumed where it fails: an iterator is refused unread.
fn plain_points(obj: &Bound<'_, PyAny>) -> PyResult<Vec<[f64; 2]>> {
    let refuse = || pyo3::exceptions::PyTypeError::new_err("points: not plain (x, y) numbers");
    let number = |x: Bound<'_, PyAny>| -> PyResult<f64> {
        if x.is_exact_instance_of::<pyo3::types::PyFloat>()
            || x.is_exact_instance_of::<pyo3::types::PyInt>()
        {
            x.extract::<f64>().map_err(|_| refuse())
        } else {
            Err(refuse())
        }
    };
    let pair = |p: Bound<'_, PyAny>| -> PyResult<[f64; 2]> {
        let items: Vec<Bound<'_, PyAny>> = if let Ok(t) = p.cast_exact::<PyTuple>() {
            t.iter().collect()
        } else if let Ok(l) = p.cast_exact::<PyList>() {
            l.iter().collect()
        } else {
            return Err(refuse());
        };
        let [x, y]: [Bound<'_, PyAny>; 2] = items.try_into().map_err(|_| refuse())?;
        Ok([number(x)?, number(y)?])
    };
    if let Ok(t) = obj.cast_exact::<PyTuple>() {
        t.iter().map(pair).collect()
    } else if let Ok(l) = obj.cast_exact::<PyList>() {
        l.iter().map(pair).collect()
    } else {
        Err(refuse())
    }
}

fn pairs(points: &[[f64; 2]]) -> Plain {
    Plain::List(points.iter().map(|p| Plain::floats(p)).collect())
}

fn tuples<'py>(py: Python<'py>, points: &[[f64; 2]]) -> PyResult<Bound<'py, PyTuple>> {
    PyTuple::new(py, points.iter().map(|p| (p[0], p[1])))
}

/// A Blinn-Phong material, in linear RGB (`groovers.Material` holds one).
#[pyclass(frozen, module = "groovers._native")]
pub struct Material {
    diffuse: [f64; 3],
    specular: [f64; 3],
    shininess: f64,
}

impl Part for Material {
    fn plain(&self, _py: Python<'_>) -> Plain {
        Plain::Map(vec![
            ("diffuse", Plain::floats(&self.diffuse)),
            ("specular", Plain::floats(&self.specular)),
            ("shininess", Plain::Float(self.shininess)),
        ])
    }
}

#[pymethods]
impl Material {
    /// The material of these values (checked when a Surface is made of it).
    #[new]
    fn new(diffuse: [f64; 3], specular: [f64; 3], shininess: f64) -> Self {
        Self {
            diffuse,
            specular,
            shininess,
        }
    }

    /// Diffuse reflectance.
    #[getter]
    fn diffuse(&self) -> (f64, f64, f64) {
        self.diffuse.into()
    }

    /// Specular reflectance.
    #[getter]
    fn specular(&self) -> (f64, f64, f64) {
        self.specular.into()
    }

    /// Blinn-Phong exponent.
    #[getter]
    fn shininess(&self) -> f64 {
        self.shininess
    }

    /// The scene v1 form.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.plain(py).to_py(py)
    }

    fn __eq__(&self, other: &Self, py: Python<'_>) -> PyResult<bool> {
        equal(self, other, py)
    }

    fn __hash__(&self, py: Python<'_>) -> u64 {
        hash(self, py)
    }
}

/// A feature's cross-section (`groovers.Profile` holds one).
#[pyclass(frozen, module = "groovers._native")]
pub struct Profile {
    points: Vec<[f64; 2]>,
    facet_materials: Option<Vec<Option<String>>>,
}

impl Part for Profile {
    fn plain(&self, _py: Python<'_>) -> Plain {
        let mut entries = vec![("points", pairs(&self.points))];
        // Written only where one is named: all None is the same as none given.
        if let Some(facets) = &self.facet_materials
            && facets.iter().any(Option::is_some)
        {
            let names = facets
                .iter()
                .map(|m| m.as_deref().map_or(Plain::Null, Plain::text))
                .collect();
            entries.push(("facet_materials", Plain::List(names)));
        }
        Plain::Map(entries)
    }
}

#[pymethods]
impl Profile {
    /// The profile of these values (checked when a Surface is made of it); `points` a list
    /// or tuple of (x, y) lists or tuples of floats or ints, else a `TypeError`.
    #[new]
    #[pyo3(signature = (points, facet_materials = None))]
    fn new(
        points: &Bound<'_, PyAny>,
        facet_materials: Option<Vec<Option<String>>>,
    ) -> PyResult<Self> {
        Ok(Self {
            points: plain_points(points)?,
            facet_materials,
        })
    }

    /// The polyline's (x, y) points.
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        tuples(py, &self.points)
    }

    /// One material name (or None) per edge, or None.
    #[getter]
    fn facet_materials<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyTuple>>> {
        self.facet_materials
            .as_ref()
            .map(|f| PyTuple::new(py, f))
            .transpose()
    }

    /// The scene v1 form.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.plain(py).to_py(py)
    }

    fn __eq__(&self, other: &Self, py: Python<'_>) -> PyResult<bool> {
        equal(self, other, py)
    }

    fn __hash__(&self, py: Python<'_>) -> u64 {
        hash(self, py)
    }
}

/// A feature: a centreline (points, SVG `d` or `curve`) swept with a named profile
/// (`groovers.Path` holds one).
#[pyclass(frozen, module = "groovers._native")]
pub struct Path {
    points: Option<Vec<[f64; 2]>>,
    profile: String,
    material: Option<String>,
    closed: bool,
    cap: String,
    d: Option<String>,
    tolerance: Option<f64>,
    perturb: Option<Plain>,
    curve: Option<Plain>,
}

impl Path {
    /// The scene v1 form, with `base_material` written as the material where the path has
    /// none of its own (the core's default), as a surface writes its paths.
    pub(crate) fn plain_on(&self, py: Python<'_>, base_material: Option<&str>) -> Plain {
        let mut entries = Vec::with_capacity(9);
        if let Some(points) = &self.points {
            entries.push(("points", pairs(points)));
        }
        if let Some(d) = &self.d {
            entries.push(("d", Plain::text(d)));
        }
        if let Some(curve) = &self.curve {
            entries.push(("curve", curve.shallow(py)));
        }
        if let Some(t) = self.tolerance {
            entries.push(("tolerance", Plain::Float(t)));
        }
        entries.push(("profile", Plain::text(&self.profile)));
        if let Some(m) = self.material.as_deref().or(base_material) {
            entries.push(("material", Plain::text(m)));
        }
        entries.push(("closed", Plain::Bool(self.closed)));
        entries.push(("cap", Plain::text(&self.cap)));
        if let Some(perturb) = &self.perturb {
            entries.push(("perturb", perturb.shallow(py)));
        }
        Plain::Map(entries)
    }

    /// The path of a canonical path from the core (`surface_to_json`'s, valid).
    pub(crate) fn from_canonical(v: &Value) -> Self {
        let text = |k: &str| v.get(k).and_then(Value::as_str).map(str::to_owned);
        let points = v.get("points").and_then(Value::as_array).map(|ps| {
            ps.iter()
                .map(|p| {
                    let c = |i: usize| p.get(i).and_then(Value::as_f64).unwrap_or(f64::NAN);
                    [c(0), c(1)]
                })
                .collect()
        });
        Self {
            points,
            profile: text("profile").unwrap_or_default(),
            material: text("material"),
            closed: v.get("closed").and_then(Value::as_bool).unwrap_or(false),
            cap: text("cap").unwrap_or_default(),
            d: text("d"),
            tolerance: v.get("tolerance").and_then(Value::as_f64),
            perturb: v.get("perturb").cloned().map(Plain::Json),
            curve: v.get("curve").cloned().map(Plain::Json),
        }
    }
}

impl Plain {
    /// A copy of a `Json` or `Data` leaf (the only kinds a path keeps).
    fn shallow(&self, py: Python<'_>) -> Plain {
        match self {
            Plain::Json(v) => Plain::Json(v.clone()),
            Plain::Data(o) => Plain::Data(o.clone_ref(py)),
            _ => Plain::Null,
        }
    }
}

impl Part for Path {
    fn plain(&self, py: Python<'_>) -> Plain {
        self.plain_on(py, None)
    }
}

#[pymethods]
impl Path {
    /// The path of these values (checked when a Surface is made of it); `points` None or a
    /// list or tuple of (x, y) lists or tuples of floats or ints, else a `TypeError`.
    #[new]
    #[pyo3(signature = (points, profile, material, closed, cap, d, tolerance, perturb, curve))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        points: Option<&Bound<'_, PyAny>>,
        profile: String,
        material: Option<String>,
        closed: bool,
        cap: String,
        d: Option<String>,
        tolerance: Option<f64>,
        perturb: Option<Bound<'_, PyAny>>,
        curve: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        Ok(Self {
            points: points.map(plain_points).transpose()?,
            profile,
            material,
            closed,
            cap,
            d,
            tolerance,
            perturb: data(perturb.as_ref()),
            curve: data(curve.as_ref()),
        })
    }

    /// The centreline's (u, v) points, or None.
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyTuple>>> {
        self.points.as_ref().map(|p| tuples(py, p)).transpose()
    }

    /// The profile's name.
    #[getter]
    fn profile(&self) -> &str {
        &self.profile
    }

    /// The material's name, or None (the surface's base material).
    #[getter]
    fn material(&self) -> Option<&str> {
        self.material.as_deref()
    }

    /// Whether the last point joins the first.
    #[getter]
    fn closed(&self) -> bool {
        self.closed
    }

    /// "round" or "butt".
    #[getter]
    fn cap(&self) -> &str {
        &self.cap
    }

    /// SVG path data, or None.
    #[getter]
    fn d(&self) -> Option<&str> {
        self.d.as_deref()
    }

    /// The flattening tolerance, or None.
    #[getter]
    fn tolerance(&self) -> Option<f64> {
        self.tolerance
    }

    /// The perturbation, as new plain data, or None.
    #[getter]
    fn perturb<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.perturb.as_ref().map(|p| p.to_py(py)).transpose()
    }

    /// The curve, as new plain data, or None.
    #[getter]
    fn curve<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.curve.as_ref().map(|c| c.to_py(py)).transpose()
    }

    /// The scene v1 form, `base_material` written as the material where the path has none.
    #[pyo3(signature = (base_material = None))]
    fn to_dict<'py>(
        &self,
        py: Python<'py>,
        base_material: Option<&str>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.plain_on(py, base_material).to_py(py)
    }

    fn __eq__(&self, other: &Self, py: Python<'_>) -> PyResult<bool> {
        equal(self, other, py)
    }

    fn __hash__(&self, py: Python<'_>) -> u64 {
        hash(self, py)
    }
}

/// A camera (`groovers.Camera` holds one).
#[pyclass(frozen, module = "groovers._native")]
pub struct Camera {
    eye: [f64; 3],
    target: [f64; 3],
    up: [f64; 3],
    projection: String,
    fov_y_deg: f64,
    ortho_height: Option<f64>,
}

impl Part for Camera {
    fn plain(&self, _py: Python<'_>) -> Plain {
        use groovers_core::scene::defaults::CAMERA_FOV_Y_DEG;
        let mut entries = vec![
            ("eye", Plain::floats(&self.eye)),
            ("target", Plain::floats(&self.target)),
            ("up", Plain::floats(&self.up)),
            ("projection", Plain::text(&self.projection)),
        ];
        // An orthographic camera writes its field of view only where it was set to something
        // else than the default (it does not use it).
        if self.projection != "orthographic" || self.fov_y_deg != CAMERA_FOV_Y_DEG {
            entries.push(("fov_y_deg", Plain::Float(self.fov_y_deg)));
        }
        if let Some(h) = self.ortho_height {
            entries.push(("ortho_height", Plain::Float(h)));
        }
        Plain::Map(entries)
    }
}

#[pymethods]
impl Camera {
    /// The camera of these values (checked when a Scene is made of it).
    #[new]
    fn new(
        eye: [f64; 3],
        target: [f64; 3],
        up: [f64; 3],
        projection: String,
        fov_y_deg: f64,
        ortho_height: Option<f64>,
    ) -> Self {
        Self {
            eye,
            target,
            up,
            projection,
            fov_y_deg,
            ortho_height,
        }
    }

    /// Where the camera is.
    #[getter]
    fn eye(&self) -> (f64, f64, f64) {
        self.eye.into()
    }

    /// The point it looks at.
    #[getter]
    fn target(&self) -> (f64, f64, f64) {
        self.target.into()
    }

    /// The world direction the image's up leans towards.
    #[getter]
    fn up(&self) -> (f64, f64, f64) {
        self.up.into()
    }

    /// "perspective" or "orthographic".
    #[getter]
    fn projection(&self) -> &str {
        &self.projection
    }

    /// The vertical field of view, in degrees.
    #[getter]
    fn fov_y_deg(&self) -> f64 {
        self.fov_y_deg
    }

    /// The orthographic view's height, or None.
    #[getter]
    fn ortho_height(&self) -> Option<f64> {
        self.ortho_height
    }

    /// The scene v1 form.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.plain(py).to_py(py)
    }

    fn __eq__(&self, other: &Self, py: Python<'_>) -> PyResult<bool> {
        equal(self, other, py)
    }

    fn __hash__(&self, py: Python<'_>) -> u64 {
        hash(self, py)
    }
}

/// A light part: `$name` in `groovers._native`, of scene v1 light type `$kind`, placed by
/// `$place` (a world-space vector), with a colour and intensity.
macro_rules! light {
    ($name:ident, $kind:literal, $place:ident, $what:literal, $place_doc:literal) => {
        #[doc = concat!("A ", $what, " (`groovers.", stringify!($name), "` holds one).")]
        #[pyclass(frozen, module = "groovers._native")]
        pub struct $name {
            $place: [f64; 3],
            color: [f64; 3],
            intensity: f64,
        }

        impl Part for $name {
            fn plain(&self, _py: Python<'_>) -> Plain {
                Plain::Map(vec![
                    ("type", Plain::text($kind)),
                    (stringify!($place), Plain::floats(&self.$place)),
                    ("color", Plain::floats(&self.color)),
                    ("intensity", Plain::Float(self.intensity)),
                ])
            }
        }

        #[pymethods]
        impl $name {
            /// The light of these values (checked when a Scene is made of it).
            #[new]
            fn new($place: [f64; 3], color: [f64; 3], intensity: f64) -> Self {
                Self {
                    $place,
                    color,
                    intensity,
                }
            }

            #[doc = $place_doc]
            #[getter]
            fn $place(&self) -> (f64, f64, f64) {
                self.$place.into()
            }

            /// Linear RGB.
            #[getter]
            fn color(&self) -> (f64, f64, f64) {
                self.color.into()
            }

            /// The colour's multiplier.
            #[getter]
            fn intensity(&self) -> f64 {
                self.intensity
            }

            /// The scene v1 form.
            fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
                self.plain(py).to_py(py)
            }

            fn __eq__(&self, other: &Self, py: Python<'_>) -> PyResult<bool> {
                equal(self, other, py)
            }

            fn __hash__(&self, py: Python<'_>) -> u64 {
                hash(self, py)
            }
        }
    };
}

light!(
    DirectionalLight,
    "directional",
    to_light,
    "light at infinity",
    "The direction from the surface towards the light."
);
light!(
    PointLight,
    "point",
    position,
    "point light",
    "Its world-space position."
);

/// A light part of either kind, as `Scene.from_parts` takes it.
pub(crate) fn light_plain(light: &Bound<'_, PyAny>) -> PyResult<Plain> {
    if let Ok(l) = light.cast::<DirectionalLight>() {
        return Ok(l.get().plain(light.py()));
    }
    if let Ok(l) = light.cast::<PointLight>() {
        return Ok(l.get().plain(light.py()));
    }
    Err(pyo3::exceptions::PyTypeError::new_err(format!(
        "lights: expected a native DirectionalLight or PointLight, got {}",
        light.get_type().name()?
    )))
}

/// Registers the part classes.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Material>()?;
    m.add_class::<Profile>()?;
    m.add_class::<Path>()?;
    m.add_class::<Camera>()?;
    m.add_class::<DirectionalLight>()?;
    m.add_class::<PointLight>()?;
    Ok(())
}
