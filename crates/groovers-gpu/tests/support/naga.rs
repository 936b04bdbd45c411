//! naga checks shared by the shader tests of groovers-gpu and groovers-baselines (included by
//! `#[path]`): validate a WGSL source, and the byte size naga lays a struct out with.

/// Parses and validates `source` with every validation flag, or the error as naga prints it
/// (the check the export runs on its module).
pub use groovers_gpu::export::interface::validate;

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
