//! `wgpu-viewer DIR -o out.png [--width W] [--height H]`: renders a folder written by
//! `groovers export` with plain wgpu, as an engine would, and writes the colour image as PNG.
//!
//! The steps, one module each: read the manifest and check every file's checksum
//! ([`export_dir`]), fill the frame uniform from the scene's view at the byte offsets the
//! manifest gives ([`frame`]), create the textures and the pipeline from the manifest's
//! interface and draw ([`render`]). See README.md beside this folder and docs/export.md.

mod export_dir;
mod frame;
mod render;

use std::path::PathBuf;
use std::process::ExitCode;

/// The command line.
struct Args {
    dir: PathBuf,
    output: PathBuf,
    /// Image size; the scene's `render.width` / `render.height` where not given.
    width: Option<u32>,
    height: Option<u32>,
}

const USAGE: &str = "usage: wgpu-viewer DIR -o OUT.png [--width W] [--height H]";

fn parse_args() -> Result<Args, String> {
    let mut dir = None;
    let mut output = None;
    let (mut width, mut height) = (None, None);
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = |name: &str| args.next().ok_or(format!("{name} needs a value"));
        match arg.as_str() {
            "-o" | "--output" => output = Some(PathBuf::from(value("-o")?)),
            "--width" => width = Some(pixels(&value("--width")?, "--width")?),
            "--height" => height = Some(pixels(&value("--height")?, "--height")?),
            "-h" | "--help" => return Err(USAGE.into()),
            _ if arg.starts_with('-') => return Err(format!("unknown option {arg}")),
            _ if dir.is_none() => dir = Some(PathBuf::from(arg)),
            _ => return Err(format!("unexpected argument {arg}")),
        }
    }
    Ok(Args {
        dir: dir.ok_or("give the export folder DIR")?,
        output: output.ok_or("give -o OUT.png")?,
        width,
        height,
    })
}

fn pixels(text: &str, name: &str) -> Result<u32, String> {
    match text.parse::<u32>() {
        Ok(n) if (1..=16384).contains(&n) => Ok(n),
        _ => Err(format!(
            "{name}: expected a whole number of pixels from 1 to 16384, got {text:?}"
        )),
    }
}

fn run(args: &Args) -> Result<(), String> {
    let export = export_dir::Export::load(&args.dir)?;
    let render = &export.manifest["view"]["render"];
    let size = |given: Option<u32>, key: &str| {
        given
            .or_else(|| render[key].as_u64().map(|n| n as u32))
            .ok_or(format!("manifest.json: view.render.{key} is missing"))
    };
    let (width, height) = (size(args.width, "width")?, size(args.height, "height")?);
    let uniform = frame::frame_uniform(&export.manifest, width, height)?;
    let rgba = render::render(&export, &uniform, width, height)?;
    write_png(&args.output, width, height, &rgba)
}

fn write_png(path: &PathBuf, width: u32, height: u32, rgba: &[u8]) -> Result<(), String> {
    let fail = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
    let file = std::fs::File::create(path).map_err(|e| fail(&e))?;
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    // The shader wrote sRGB-encoded values: say so, so viewers show them as groovers does.
    encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    let mut writer = encoder.write_header().map_err(|e| fail(&e))?;
    writer.write_image_data(rgba).map_err(|e| fail(&e))?;
    writer.finish().map_err(|e| fail(&e))
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("wgpu-viewer: {e}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(()) => {
            println!("wrote {}", args.output.display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("wgpu-viewer: {e}");
            ExitCode::FAILURE
        }
    }
}
