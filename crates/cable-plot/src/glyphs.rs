//! The time written on each frame of `animation.gif`, drawn from glyphs
//! rasterised once.

use plotters::style::FontDesc;

use crate::chart::message;
use crate::style;

/// A pixel of a glyph: offset from the pen position, and weight (of 256;
/// 256 sets the pixel black).
type GlyphPixel = (i32, i32, u64);

/// The time written on each frame, drawn from glyphs rasterised once.
///
/// Plotters rasterises every glyph of every string it draws; here each
/// character's pixels (plotters' own, at the pen position plotters uses) are
/// kept and blended in as plotters' bitmap backend blends black into a
/// pixel, so a label comes out the same, pixel for pixel, for a fraction of
/// the work.
pub struct Label {
    font: FontDesc<'static>,
    /// The widths of the texts laid out so far (the labels of successive
    /// frames share most of their beginnings).
    widths: std::collections::HashMap<String, i32>,
    /// Each character drawn so far and its pixels.
    glyphs: Vec<(char, Vec<GlyphPixel>)>,
}

impl Label {
    pub fn new() -> Label {
        Label {
            font: style::bold(17.0),
            widths: std::collections::HashMap::new(),
            glyphs: Vec::new(),
        }
    }

    /// The width of `text` in pixels, as plotters lays it out.
    pub fn width(&mut self, text: &str) -> Result<i32, String> {
        if let Some(&w) = self.widths.get(text) {
            return Ok(w);
        }
        let (w, _) = self.font.box_size(text).map_err(message)?;
        self.widths.insert(text.to_string(), w as i32);
        Ok(w as i32)
    }

    fn glyph(&mut self, c: char) -> Result<&[GlyphPixel], String> {
        let i = match self.glyphs.iter().position(|(g, _)| *g == c) {
            Some(i) => i,
            None => {
                let mut pixels = Vec::new();
                self.font
                    .draw(c.encode_utf8(&mut [0; 4]), (0, 0), |x, y, a| {
                        // As the bitmap backend's `draw_pixel` takes alpha.
                        let alpha = f64::from(a);
                        if alpha >= 1.0 - 1.0 / 256.0 {
                            pixels.push((x, y, 256));
                        } else if alpha > 0.0 {
                            pixels.push((x, y, (alpha * 256.0).floor() as u64));
                        }
                        Ok::<(), ()>(())
                    })
                    .map_err(message)?
                    .map_err(|()| "glyph".to_string())?;
                self.glyphs.push((c, pixels));
                self.glyphs.len() - 1
            }
        };
        Ok(&self.glyphs[i].1)
    }

    /// Draws `text` (`width` pixels wide) in black, centred on column
    /// `centre` with its top at row `top`, as plotters draws a `Text` with
    /// this font anchored at its top centre.
    pub fn draw(
        &mut self,
        rgb: &mut [u8],
        (w, h): (u32, u32),
        text: &str,
        width: i32,
        (centre, top): (i32, i32),
    ) -> Result<(), String> {
        let left = centre - width / 2;
        // Pen positions first: plotters advances the pen by the laid-out
        // width of the text so far (the label's characters are not kerned).
        let mut pens = Vec::with_capacity(text.len());
        for (i, _) in text.char_indices() {
            pens.push(if i == 0 { 0 } else { self.width(&text[..i])? });
        }
        for (c, pen) in text.chars().zip(pens) {
            for &(x, y, a) in self.glyph(c)? {
                let (x, y) = (left + pen + x, top + y);
                if x >= 0 && x < w as i32 && y >= 0 && y < h as i32 {
                    let at = 3 * (y as usize * w as usize + x as usize);
                    for v in &mut rgb[at..at + 3] {
                        *v = if a == 256 {
                            0
                        } else {
                            *v - (u64::from(*v) * a / 256) as u8
                        };
                    }
                }
            }
        }
        Ok(())
    }
}
