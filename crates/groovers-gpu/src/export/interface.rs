//! The binding interface of the exported module, read from the module itself with naga (so the
//! manifest can never disagree with the WGSL): every `@group @binding` global with its kind,
//! the stages that use it and its type laid out as WGSL lays it out.

use naga::proc::Layouter;
use naga::{AddressSpace, ArraySize, Handle, ImageClass, Module, ScalarKind, Type, TypeInner};
use serde_json::{Map, Value, json};

/// A module parsed, validated and laid out.
pub struct Reflected {
    module: Module,
    info: naga::valid::ModuleInfo,
    layouter: Layouter,
}

/// Parses and validates `source` with every validation flag (as the shader tests do), or the
/// error as naga prints it.
pub fn validate(source: &str) -> Result<(Module, naga::valid::ModuleInfo), String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .map_err(|e| e.emit_to_string(source))?;
    Ok((module, info))
}

impl Reflected {
    /// Parses and validates `source` ([`validate`]), or naga's message.
    pub fn new(source: &str) -> Result<Self, String> {
        let (module, info) = validate(source)?;
        let mut layouter = Layouter::default();
        layouter
            .update(module.to_ctx())
            .map_err(|e| format!("laying out the module's types: {e}"))?;
        Ok(Self {
            module,
            info,
            layouter,
        })
    }

    /// Every bound global in (group, binding) order: `group`, `binding`, `name`, `kind`
    /// ("uniform", "storage" or "texture"), `stages` (the entry points' stages that use it)
    /// and its type: a uniform's `struct`, a storage buffer's `element` and `stride`, a
    /// texture's `sample_type` and `dimension`.
    pub fn bindings(&self) -> Vec<Value> {
        let mut globals: Vec<_> = self
            .module
            .global_variables
            .iter()
            .filter_map(|(h, g)| g.binding.as_ref().map(|b| (b.group, b.binding, h, g)))
            .collect();
        globals.sort_by_key(|&(group, binding, _, _)| (group, binding));
        globals
            .into_iter()
            .map(|(group, binding, handle, g)| {
                let mut entry = Map::new();
                entry.insert("group".into(), json!(group));
                entry.insert("binding".into(), json!(binding));
                entry.insert("name".into(), json!(g.name.clone().unwrap_or_default()));
                entry.insert("stages".into(), json!(self.stages_using(handle)));
                match g.space {
                    AddressSpace::Uniform => {
                        entry.insert("kind".into(), json!("uniform"));
                        entry.insert("struct".into(), json!(self.type_name(g.ty)));
                        entry.insert("size".into(), json!(self.layouter[g.ty].size));
                    }
                    AddressSpace::Storage { access } => {
                        entry.insert("kind".into(), json!("storage"));
                        let writable = access.contains(naga::StorageAccess::STORE);
                        entry.insert(
                            "access".into(),
                            json!(if writable { "read_write" } else { "read" }),
                        );
                        if let TypeInner::Array { base, stride, .. } = self.module.types[g.ty].inner
                        {
                            entry.insert("element".into(), json!(self.type_name(base)));
                            entry.insert("stride".into(), json!(stride));
                        }
                    }
                    _ => {
                        entry.insert("kind".into(), json!("texture"));
                        if let TypeInner::Image { dim, class, .. } = self.module.types[g.ty].inner {
                            let sample = match class {
                                ImageClass::Sampled { kind, .. } => scalar_name(kind, 4),
                                _ => "other",
                            };
                            entry.insert("sample_type".into(), json!(sample));
                            entry.insert("dimension".into(), json!(dimension_name(dim)));
                        }
                    }
                }
                Value::Object(entry)
            })
            .collect()
    }

    /// Every struct a uniform binding holds, nested ones included: name → `size` and
    /// `fields` (each `name`, `type`, `offset`, `size`), in the order WGSL declares them.
    pub fn uniform_structs(&self) -> Map<String, Value> {
        let mut out = Map::new();
        for (_, g) in self.module.global_variables.iter() {
            if g.binding.is_some() && g.space == AddressSpace::Uniform {
                self.add_struct(g.ty, &mut out);
            }
        }
        out
    }

    /// The entry points: name → stage.
    pub fn entry_points(&self) -> Map<String, Value> {
        self.module
            .entry_points
            .iter()
            .map(|e| (e.name.clone(), json!(stage_name(e.stage))))
            .collect()
    }

    fn add_struct(&self, ty: Handle<Type>, out: &mut Map<String, Value>) {
        match &self.module.types[ty].inner {
            TypeInner::Struct { members, span } => {
                let mut fields = Vec::new();
                for m in members {
                    fields.push(json!({
                        "name": m.name.clone().unwrap_or_default(),
                        "type": self.type_name(m.ty),
                        "offset": m.offset,
                        "size": self.layouter[m.ty].size,
                    }));
                    self.add_struct(m.ty, out);
                }
                out.insert(self.type_name(ty), json!({"size": span, "fields": fields}));
            }
            TypeInner::Array { base, .. } => self.add_struct(*base, out),
            _ => {}
        }
    }

    fn stages_using(&self, global: Handle<naga::GlobalVariable>) -> Vec<&'static str> {
        let mut stages: Vec<&'static str> = self
            .module
            .entry_points
            .iter()
            .enumerate()
            .filter(|(i, _)| !self.info.get_entry_point(*i)[global].is_empty())
            .map(|(_, e)| stage_name(e.stage))
            .collect();
        stages.dedup();
        stages
    }

    /// `ty` as WGSL writes it (the few kinds a binding interface holds).
    fn type_name(&self, ty: Handle<Type>) -> String {
        let t = &self.module.types[ty];
        match &t.inner {
            TypeInner::Scalar(s) => scalar_name(s.kind, s.width).into(),
            TypeInner::Vector { size, scalar } => {
                format!(
                    "vec{}<{}>",
                    *size as u8,
                    scalar_name(scalar.kind, scalar.width)
                )
            }
            TypeInner::Matrix {
                columns,
                rows,
                scalar,
            } => format!(
                "mat{}x{}<{}>",
                *columns as u8,
                *rows as u8,
                scalar_name(scalar.kind, scalar.width)
            ),
            TypeInner::Array { base, size, .. } => match size {
                ArraySize::Constant(n) => format!("array<{}, {n}>", self.type_name(*base)),
                _ => format!("array<{}>", self.type_name(*base)),
            },
            _ => t.name.clone().unwrap_or_else(|| "?".into()),
        }
    }
}

fn scalar_name(kind: ScalarKind, width: u8) -> &'static str {
    match (kind, width) {
        (ScalarKind::Float, 4) => "f32",
        (ScalarKind::Uint, 4) => "u32",
        (ScalarKind::Sint, 4) => "i32",
        (ScalarKind::Bool, _) => "bool",
        _ => "other",
    }
}

fn dimension_name(dim: naga::ImageDimension) -> &'static str {
    match dim {
        naga::ImageDimension::D1 => "1d",
        naga::ImageDimension::D2 => "2d",
        naga::ImageDimension::D3 => "3d",
        naga::ImageDimension::Cube => "cube",
    }
}

fn stage_name(stage: naga::ShaderStage) -> &'static str {
    match stage {
        naga::ShaderStage::Vertex => "vertex",
        naga::ShaderStage::Fragment => "fragment",
        naga::ShaderStage::Compute => "compute",
        _ => "other",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_exported_module_binds_seven_resources_in_group_0() {
        let r = Reflected::new(&crate::export::module::module_source()).unwrap();
        let names: Vec<(u64, u64, String)> = r
            .bindings()
            .iter()
            .map(|b| {
                (
                    b["group"].as_u64().unwrap(),
                    b["binding"].as_u64().unwrap(),
                    b["name"].as_str().unwrap().to_string(),
                )
            })
            .collect();
        let expected = [
            "frame",
            "grid_tex",
            "data_tex",
            "out_position",
            "out_normal",
            "out_depth",
            "out_material",
        ];
        assert_eq!(
            names,
            expected
                .iter()
                .enumerate()
                .map(|(i, n)| (0, i as u64, n.to_string()))
                .collect::<Vec<_>>()
        );
    }

    #[test]
    fn the_frame_struct_has_the_host_uniform_size() {
        let r = Reflected::new(&crate::export::module::module_source()).unwrap();
        let structs = r.uniform_structs();
        assert_eq!(
            structs["Frame"]["size"].as_u64().unwrap() as usize,
            std::mem::size_of::<crate::uniforms::FrameUniform>()
        );
        assert_eq!(
            structs["Light"]["size"].as_u64().unwrap() as usize,
            std::mem::size_of::<crate::uniforms::LightUniform>()
        );
    }
}
