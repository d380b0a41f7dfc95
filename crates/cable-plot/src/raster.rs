//! PNG encoding of an RGB buffer, and resampling it.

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
    // fdeflate with the `Sub` filter on every line: a tenth of the time of
    // `Balanced` (zlib, the filter chosen line by line) for files about three
    // times as large, a few hundred kilobytes.
    encoder.set_compression(png::Compression::Fast);
    encoder.set_filter(png::Filter::Sub);
    let draw = PlotError::draw(file);
    let mut writer = encoder.write_header().map_err(|e| draw(&e))?;
    writer.write_image_data(rgb).map_err(|e| draw(&e))?;
    writer.finish().map_err(|e| draw(&e))?;
    Ok(out)
}

/// `buffer` made `len` bytes long, its last `white` bytes 255 (white), the
/// others left as they were (they are drawn over whole).
pub fn sized(buffer: &mut Vec<u8>, len: usize, white: usize) -> &mut [u8] {
    buffer.resize(len, 255);
    buffer[len - white..].fill(255);
    buffer
}

/// Doubles (`s` times) the `width × height` picture held in the last bytes of
/// `rgb` into all of it: each pixel becomes an `s × s` block. Each line is
/// copied out before the lines it becomes are written, and those never reach
/// a line not yet copied. The picture (the axes and grid of a chart) is
/// mostly white: the lines are filled white, and only the other pixels, found
/// eight at a time, are written.
pub fn upsample_in_place(rgb: &mut [u8], width: u32, height: u32, s: u32) {
    let (w, h, s) = (width as usize, height as usize, s as usize);
    let small = w * h * 3;
    assert_eq!(rgb.len(), small * s * s, "room for the large picture");
    let tail = rgb.len() - small;
    let mut line = vec![0u8; w * 3];
    let big_line = w * s * 3;
    for y in 0..h {
        line.copy_from_slice(&rgb[tail + y * w * 3..tail + (y + 1) * w * 3]);
        let first = y * s * big_line;
        let out = &mut rgb[first..first + s * big_line];
        out.fill(255);
        for (chunk, pixels) in line.chunks(24).enumerate() {
            let white = |b: &[u8]| u64::from_le_bytes(b.try_into().expect("8 bytes")) == u64::MAX;
            if pixels.len() == 24 && pixels.chunks_exact(8).all(white) {
                continue;
            }
            for (i, p) in pixels.chunks_exact(3).enumerate() {
                if p == [255; 3] {
                    continue;
                }
                let x = (chunk * 8 + i) * s * 3;
                for row in 0..s {
                    for q in out[row * big_line + x..row * big_line + x + 3 * s].chunks_exact_mut(3)
                    {
                        q.copy_from_slice(p);
                    }
                }
            }
        }
    }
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

/// [`downsample`], written over the start of `rgb` itself (a new buffer of
/// megabytes costs its page faults): the smaller picture.
pub fn shrink(rgb: &mut [u8], width: u32, height: u32, s: u32) -> &[u8] {
    if s == 2 {
        let len = halve(rgb, width as usize, height as usize);
        return &rgb[..len];
    }
    let small = downsample(rgb, width, height, s);
    rgb[..small.len()].copy_from_slice(&small);
    &rgb[..small.len()]
}

/// [`downsample`] by 2, the factor the pictures use, in place: each pair of
/// lines is added first (a loop the compiler vectorises), then pairs of
/// pixels, into line `y / 2`, which starts at or before line `y` (the first
/// line of the pair has been read by then). Returns the length of the result.
fn halve(rgb: &mut [u8], w: usize, h: usize) -> usize {
    let (ow, oh) = (w / 2, h / 2);
    let mut sums = vec![0u16; ow * 2 * 3];
    for oy in 0..oh {
        let top = 2 * oy * w * 3;
        let bottom = (2 * oy + 1) * w * 3;
        let (first, second) = rgb[top..bottom + ow * 6].split_at(bottom - top);
        for ((s, &a), &b) in sums.iter_mut().zip(&first[..ow * 6]).zip(second) {
            *s = u16::from(a) + u16::from(b);
        }
        let row = &mut rgb[oy * ow * 3..(oy + 1) * ow * 3];
        for (o, p) in row.chunks_exact_mut(3).zip(sums.chunks_exact(6)) {
            o[0] = ((p[0] + p[3] + 2) >> 2) as u8;
            o[1] = ((p[1] + p[4] + 2) >> 2) as u8;
            o[2] = ((p[2] + p[5] + 2) >> 2) as u8;
        }
    }
    ow * oh * 3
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
        assert_eq!(downsample(&rgb, 4, 2, 1), rgb);
    }

    #[test]
    fn upsampling_in_place_doubles_each_pixel_and_shrinks_back() {
        let (w, h) = (13u32, 3u32);
        // White but for a few pixels, one of them almost white.
        let mut small = vec![255u8; (w * h * 3) as usize];
        for (i, v) in [(0, 7), (4, 254), (17, 0), (29, 128), (38 * 3 + 2, 1)] {
            small[i] = v;
        }
        small[60..66].copy_from_slice(&[1, 2, 3, 4, 5, 6]);
        for s in [1u32, 2, 3] {
            let mut rgb = vec![0u8; small.len() * (s * s) as usize];
            let tail = rgb.len() - small.len();
            rgb[tail..].copy_from_slice(&small);
            upsample_in_place(&mut rgb, w, h, s);
            for y in 0..h * s {
                for x in 0..w * s {
                    let big = ((y * w * s + x) * 3) as usize;
                    let from = (((y / s) * w + x / s) * 3) as usize;
                    assert_eq!(rgb[big..big + 3], small[from..from + 3], "s {s}: {x},{y}");
                }
            }
            assert_eq!(shrink(&mut rgb, w * s, h * s, s), &small[..]);
        }
    }

    #[test]
    fn halving_in_place_is_the_general_average() {
        // 7 × 5 pixels of noise: the odd last column and line are dropped.
        let mut seed = 12345u32;
        let rgb: Vec<u8> = (0..7 * 5 * 3)
            .map(|_| {
                seed = seed.wrapping_mul(1_103_515_245).wrapping_add(12345);
                (seed >> 16) as u8
            })
            .collect();
        let mut halved = rgb.clone();
        let len = halve(&mut halved, 7, 5);
        assert_eq!(len, 3 * 2 * 3);
        assert_eq!(shrink(&mut rgb.clone(), 7, 5, 2), &halved[..len]);
        assert_eq!(&halved[..len], downsample(&rgb, 7, 5, 2));
        assert_eq!(shrink(&mut rgb.clone(), 7, 5, 3), downsample(&rgb, 7, 5, 3));
        let at = |x: usize, y: usize, c: usize| u32::from(rgb[(y * 7 + x) * 3 + c]);
        for (i, &v) in halved[..len].iter().enumerate() {
            let (c, x, y) = (i % 3, (i / 3) % 3, i / 9);
            let sum = at(2 * x, 2 * y, c)
                + at(2 * x + 1, 2 * y, c)
                + at(2 * x, 2 * y + 1, c)
                + at(2 * x + 1, 2 * y + 1, c);
            assert_eq!(u32::from(v), (sum + 2) / 4, "pixel {x},{y} channel {c}");
        }
    }
}
