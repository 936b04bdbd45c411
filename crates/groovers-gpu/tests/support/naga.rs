//! naga checks shared by the shader tests of groovers-gpu and groovers-baselines (included by
//! `#[path]`): validate a WGSL source, and the byte size naga lays a struct out with.

/// Parses and validates `source` with every validation flag, or the error as naga prints it.
pub fn validate(source: &str) -> Result<(naga::Module, naga::valid::ModuleInfo), String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| e.emit_to_string(source))?;
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .map_err(|e| e.emit_to_string(source))?;
    Ok((module, info))
}

/// The byte size naga lays struct `name` of `source` out with.
pub fn struct_size(source: &str, name: &str) -> usize {
    let (module, _) = validate(source).unwrap_or_else(|e| panic!("{e}"));
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).unwrap();
    let (handle, _) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("struct {name} not in the shader"));
    layouter[handle].size as usize
}
