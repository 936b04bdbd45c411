//! Image encoding and atomic file writes (a failed write never leaves a half-written file).

use std::io::Write;
use std::path::Path;

/// Why an image could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// The pixel buffer does not match the size given.
    #[error("expected {expected} values for a {width}x{height}x{channels} image, got {got}")]
    Shape {
        /// Values expected.
        expected: usize,
        /// Values given.
        got: usize,
        /// Width.
        width: u32,
        /// Height.
        height: u32,
        /// Channels.
        channels: u32,
    },
    /// Encoding failed.
    #[error("could not encode the image: {0}")]
    Encode(#[from] image::ImageError),
    /// PNG encoding (with colour-space chunks) failed.
    #[error("could not encode the PNG: {0}")]
    Png(String),
    /// OpenEXR encoding (single channel) failed.
    #[error("could not encode the OpenEXR image: {0}")]
    Exr(String),
    /// Writing failed.
    #[error("could not write {path}: {source}")]
    Io {
        /// The destination.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
}

fn check_len(len: usize, width: u32, height: u32, channels: u32) -> Result<(), ImageError> {
    let expected = width as usize * height as usize * channels as usize;
    if len != expected {
        return Err(ImageError::Shape {
            expected,
            got: len,
            width,
            height,
            channels,
        });
    }
    Ok(())
}

/// Encodes 8-bit RGBA pixels (row 0 at the top) as PNG bytes.
pub fn encode_png_rgba8(pixels: &[u8], width: u32, height: u32) -> Result<Vec<u8>, ImageError> {
    check_len(pixels.len(), width, height, 4)?;
    let mut out = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut out);
    image::ImageEncoder::write_image(
        encoder,
        pixels,
        width,
        height,
        image::ExtendedColorType::Rgba8,
    )?;
    Ok(out)
}

/// Encodes 16-bit pixels with 1 (grayscale) or 3 (RGB) channels, row 0 at the top, as PNG bytes
/// (PNG stores them big-endian; `pixels` are plain `u16` values). Pillow cannot write 16-bit
/// RGB, hence this.
pub fn encode_png16(
    pixels: &[u16],
    width: u32,
    height: u32,
    channels: u32,
) -> Result<Vec<u8>, ImageError> {
    let kind = match channels {
        1 => image::ExtendedColorType::L16,
        3 => image::ExtendedColorType::Rgb16,
        _ => {
            return Err(ImageError::Shape {
                expected: 0,
                got: pixels.len(),
                width,
                height,
                channels,
            });
        }
    };
    check_len(pixels.len(), width, height, channels)?;
    let mut out = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut out);
    // The encoder takes native-endian u16 bytes and swaps them to PNG's big-endian order.
    image::ImageEncoder::write_image(encoder, bytemuck::cast_slice(pixels), width, height, kind)?;
    Ok(out)
}

/// Encodes float pixels with 1, 3 or 4 channels (1 → luminance stored as RGB) as OpenEXR.
pub fn encode_exr(
    pixels: &[f32],
    width: u32,
    height: u32,
    channels: u32,
) -> Result<Vec<u8>, ImageError> {
    check_len(pixels.len(), width, height, channels)?;
    let (data, kind): (Vec<f32>, _) = match channels {
        1 => (
            pixels.iter().flat_map(|&v| [v, v, v]).collect(),
            image::ExtendedColorType::Rgb32F,
        ),
        3 => (pixels.to_vec(), image::ExtendedColorType::Rgb32F),
        4 => (pixels.to_vec(), image::ExtendedColorType::Rgba32F),
        _ => {
            return Err(ImageError::Shape {
                expected: 0,
                got: pixels.len(),
                width,
                height,
                channels,
            });
        }
    };
    let mut out = std::io::Cursor::new(Vec::new());
    let encoder = image::codecs::openexr::OpenExrEncoder::new(&mut out);
    image::ImageEncoder::write_image(encoder, bytemuck::cast_slice(&data), width, height, kind)?;
    Ok(out.into_inner())
}

/// How a PNG's samples are to be read: the colour-space chunks [`encode_png_tagged`] writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColourSpace {
    /// Colour for display (sRGB): an `sRGB` chunk (perceptual intent) with the `gAMA` (1/2.2)
    /// and `cHRM` (BT.709 primaries, D65) fallback that the PNG specification recommends.
    Srgb,
    /// Data, not colour (normals, heights, occlusion, indices): `gAMA` 1.0 — the samples are
    /// linear, to be used as they are — and `cHRM` of the sRGB primaries; no `sRGB` chunk.
    Linear,
}

/// 8- or 16-bit samples for [`encode_png_tagged`] (16-bit as plain `u16` values).
#[derive(Debug, Clone, Copy)]
pub enum PngSamples<'a> {
    /// 8 bits a sample.
    U8(&'a [u8]),
    /// 16 bits a sample.
    U16(&'a [u16]),
}

/// Encodes 1 (grayscale), 3 (RGB) or 4 (RGBA) channels of 8- or 16-bit samples, row 0 at the
/// top, as PNG bytes with the colour-space chunks of `space` (the `png` crate directly: the
/// `image` crate's encoder writes none).
pub fn encode_png_tagged(
    samples: PngSamples<'_>,
    width: u32,
    height: u32,
    channels: u32,
    space: ColourSpace,
) -> Result<Vec<u8>, ImageError> {
    let (len, depth, bytes): (usize, _, Vec<u8>) = match samples {
        PngSamples::U8(v) => (v.len(), png::BitDepth::Eight, v.to_vec()),
        // PNG stores 16-bit samples big-endian.
        PngSamples::U16(v) => (
            v.len(),
            png::BitDepth::Sixteen,
            v.iter().flat_map(|x| x.to_be_bytes()).collect(),
        ),
    };
    let color = match channels {
        1 => png::ColorType::Grayscale,
        3 => png::ColorType::Rgb,
        4 => png::ColorType::Rgba,
        _ => {
            return Err(ImageError::Shape {
                expected: 0,
                got: len,
                width,
                height,
                channels,
            });
        }
    };
    check_len(len, width, height, channels)?;
    let encode = |e: png::EncodingError| ImageError::Png(e.to_string());
    let mut out = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut out, width, height);
        encoder.set_color(color);
        encoder.set_depth(depth);
        let bt709 = png::SourceChromaticities::new(
            (0.3127, 0.329),
            (0.64, 0.33),
            (0.30, 0.60),
            (0.15, 0.06),
        );
        encoder.set_source_chromaticities(bt709);
        match space {
            ColourSpace::Srgb => {
                // 1/2.2 as the specification writes it (45455 / 100000).
                encoder.set_source_gamma(png::ScaledFloat::from_scaled(45455));
                encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
            }
            ColourSpace::Linear => encoder.set_source_gamma(png::ScaledFloat::new(1.0)),
        }
        let mut writer = encoder.write_header().map_err(encode)?;
        writer.write_image_data(&bytes).map_err(encode)?;
        writer.finish().map_err(encode)?;
    }
    Ok(out)
}

/// Encodes one channel of floats as an OpenEXR file with a single channel "Y" (32-bit float,
/// ZIP compression), row 0 at the top: what readers take as a grayscale image, a third of the
/// RGB copy's size (the `exr` crate directly: the `image` crate's encoder writes RGB(A) only).
pub fn encode_exr_y(pixels: &[f32], width: u32, height: u32) -> Result<Vec<u8>, ImageError> {
    use exr::prelude::*;
    check_len(pixels.len(), width, height, 1)?;
    let size = (width as usize, height as usize);
    let channel = AnyChannel::new("Y", FlatSamples::F32(pixels.to_vec()));
    let layer = Layer::new(
        size,
        LayerAttributes::default(),
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(smallvec::smallvec![channel]),
    );
    let mut out = std::io::Cursor::new(Vec::new());
    Image::from_layer(layer)
        .write()
        .to_buffered(&mut out)
        .map_err(|e| ImageError::Exr(e.to_string()))?;
    Ok(out.into_inner())
}

/// Writes `bytes` to `path` atomically: into a temporary file beside it (a hidden name unique
/// to this write), synced, then renamed over `path` (`tempfile`'s persist). On any failure the
/// temporary file is removed and `path` is untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ImageError> {
    let io_err = |source| ImageError::Io {
        path: path.display().to_string(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path.file_name().ok_or_else(|| {
        io_err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "the path names no file",
        ))
    })?;
    let prefix = format!(".{}.", name.to_string_lossy());
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(".tmp");
    // As for any new file, the umask decides the mode (tempfile's own default is 0o600).
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let mut file = builder.tempfile_in(dir).map_err(io_err)?;
    file.write_all(bytes).map_err(io_err)?;
    file.as_file().sync_all().map_err(io_err)?;
    // Dropping the temporary file on an error above removes it; a failed persist returns it,
    // and dropping that removes it too.
    file.persist(path).map_err(|e| io_err(e.error))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_round_trip_and_atomic_write() {
        let pixels: Vec<u8> = (0..2 * 3 * 4).map(|v| v as u8 * 10).collect();
        let png = encode_png_rgba8(&pixels, 2, 3).unwrap();
        let decoded = image::load_from_memory(&png).unwrap().to_rgba8();
        assert_eq!(decoded.as_raw(), &pixels);
        let dir = std::env::temp_dir().join(format!("groovers-io-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.png");
        write_atomic(&path, &png).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), png);
        // Overwrites, and with the mode any new file gets (not tempfile's 0o600).
        write_atomic(&path, &png[..8]).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), &png[..8]);
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
            let plain = dir.join("plain");
            std::fs::File::create(&plain).unwrap();
            assert_eq!(mode(&path), mode(&plain));
            std::fs::remove_file(&plain).unwrap();
        }
        let missing = dir.join("no/such/dir/b.png");
        assert!(write_atomic(&missing, &png).is_err());
        assert_eq!(
            std::fs::read_dir(&dir).unwrap().count(),
            1,
            "no temporary file left behind"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn png16_round_trip() {
        let gray: Vec<u16> = vec![0, 1, 256, 65535, 12345, 54321];
        let png = encode_png16(&gray, 3, 2, 1).unwrap();
        let decoded = image::load_from_memory(&png).unwrap();
        assert_eq!(decoded.color(), image::ColorType::L16);
        assert_eq!(decoded.to_luma16().as_raw(), &gray);
        let rgb: Vec<u16> = (0..2 * 2 * 3).map(|v| (v * 5000) as u16).collect();
        let png = encode_png16(&rgb, 2, 2, 3).unwrap();
        let decoded = image::load_from_memory(&png).unwrap();
        assert_eq!(decoded.color(), image::ColorType::Rgb16);
        assert_eq!(decoded.to_rgb16().as_raw(), &rgb);
        assert!(encode_png16(&rgb, 2, 2, 4).is_err());
        assert!(encode_png16(&rgb, 3, 2, 3).is_err());
    }

    #[test]
    fn exr_encodes() {
        let px = vec![0.5f32; 4 * 2];
        assert!(
            encode_exr(&px, 4, 2, 1)
                .unwrap()
                .starts_with(&[0x76, 0x2f, 0x31, 0x01])
        );
        assert!(encode_exr(&px, 2, 2, 3).is_err());
    }

    #[test]
    fn tagged_png_chunks_and_round_trip() {
        let chunk = |png: &[u8], name: &[u8; 4]| png.windows(4).any(|w| w == name);
        let gray: Vec<u16> = vec![0, 1, 256, 65535, 12345, 54321];
        let png = encode_png_tagged(PngSamples::U16(&gray), 3, 2, 1, ColourSpace::Linear).unwrap();
        assert!(chunk(&png, b"gAMA") && chunk(&png, b"cHRM") && !chunk(&png, b"sRGB"));
        assert_eq!(
            image::load_from_memory(&png).unwrap().to_luma16().as_raw(),
            &gray
        );
        let rgb: Vec<u8> = (0..12).map(|v| v as u8 * 20).collect();
        let png = encode_png_tagged(PngSamples::U8(&rgb), 2, 2, 3, ColourSpace::Srgb).unwrap();
        assert!(chunk(&png, b"sRGB") && chunk(&png, b"gAMA"));
        assert_eq!(
            image::load_from_memory(&png).unwrap().to_rgb8().as_raw(),
            &rgb
        );
        assert!(encode_png_tagged(PngSamples::U8(&rgb), 2, 2, 2, ColourSpace::Srgb).is_err());
        assert!(encode_png_tagged(PngSamples::U8(&rgb), 3, 2, 3, ColourSpace::Srgb).is_err());
    }

    #[test]
    fn single_channel_exr_round_trip() {
        let px: Vec<f32> = (0..6).map(|v| v as f32 * -0.25).collect();
        let bytes = encode_exr_y(&px, 3, 2).unwrap();
        assert!(bytes.starts_with(&[0x76, 0x2f, 0x31, 0x01]));
        use exr::prelude::*;
        let image = read()
            .no_deep_data()
            .largest_resolution_level()
            .all_channels()
            .first_valid_layer()
            .all_attributes()
            .from_buffered(std::io::Cursor::new(&bytes))
            .unwrap();
        let channels = &image.layer_data.channel_data.list;
        assert_eq!(channels.len(), 1);
        assert_eq!(channels[0].name, Text::from("Y"));
        assert_eq!(channels[0].sample_data, FlatSamples::F32(px.clone()));
        assert!(encode_exr_y(&px, 2, 2).is_err());
    }
}
