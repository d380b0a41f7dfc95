//! PNG encoding of an RGB buffer, and writing a file whole.

use std::fs;
use std::io::Write;
use std::path::Path;

use crate::PlotError;

/// Encodes `rgb` (`width × height` pixels, 3 bytes each) as a PNG file.
pub fn encode_png(
    file: &'static str,
    rgb: &[u8],
    width: u32,
    height: u32,
) -> Result<Vec<u8>, PlotError> {
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Balanced);
    let draw = PlotError::draw(file);
    let mut writer = encoder.write_header().map_err(|e| draw(&e))?;
    writer.write_image_data(rgb).map_err(|e| draw(&e))?;
    writer.finish().map_err(|e| draw(&e))?;
    Ok(out)
}

/// Averages each `s × s` block of `rgb` (`width × height` pixels) into one
/// pixel: drawing at `s` times the size and averaging down smooths the edges
/// of lines and shapes, which the bitmap backend draws without antialiasing.
pub fn downsample(rgb: &[u8], width: u32, height: u32, s: u32) -> Vec<u8> {
    let (w, h, s) = (width as usize, height as usize, s as usize);
    let (ow, oh) = (w / s, h / s);
    let mut out = vec![0u8; ow * oh * 3];
    let mut sums = vec![0u32; ow * 3];
    let area = (s * s) as u32;
    for oy in 0..oh {
        sums.iter_mut().for_each(|v| *v = 0);
        for y in oy * s..(oy + 1) * s {
            let line = &rgb[y * w * 3..(y * w + ow * s) * 3];
            for (ox, block) in line.chunks_exact(3 * s).enumerate() {
                for p in block.chunks_exact(3) {
                    sums[3 * ox] += u32::from(p[0]);
                    sums[3 * ox + 1] += u32::from(p[1]);
                    sums[3 * ox + 2] += u32::from(p[2]);
                }
            }
        }
        let row = &mut out[oy * ow * 3..(oy + 1) * ow * 3];
        for (o, &v) in row.iter_mut().zip(&sums) {
            *o = ((v + area / 2) / area) as u8;
        }
    }
    out
}

/// Writes `bytes` to a hidden sibling of `path` and renames it into place, so
/// that `path` is never seen half-written. The sibling is removed on failure.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), PlotError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "picture".into());
    let aside = path.with_file_name(format!(".{name}.partial-{}", std::process::id()));
    let output_error = |cause| PlotError::Output {
        path: path.display().to_string(),
        cause,
    };
    let written = (|| {
        let mut file = fs::File::create(&aside)?;
        file.write_all(bytes)?;
        drop(file);
        fs::rename(&aside, path)
    })();
    if let Err(cause) = written {
        let _ = fs::remove_file(&aside);
        return Err(output_error(cause));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn downsampling_averages_blocks() {
        // 4 × 2 pixels: a black and a white 2 × 2 block.
        let mut rgb = vec![0u8; 4 * 2 * 3];
        for y in 0..2 {
            for x in 2..4 {
                rgb[(y * 4 + x) * 3..(y * 4 + x) * 3 + 3].copy_from_slice(&[255, 255, 255]);
            }
        }
        rgb[0] = 100; // one red-ish pixel of four in the first block
        assert_eq!(downsample(&rgb, 4, 2, 2), vec![25, 0, 0, 255, 255, 255]);
    }
}
