//! Fonts, colours and the small helpers the pictures share.

use std::sync::Once;

use plotters::style::{FontDesc, FontFamily, FontStyle, RGBColor};

/// The font family every picture uses (DejaVu Sans, embedded).
pub const FONT: &str = "sans-serif";

/// The PNG pictures are drawn this many times larger and averaged down, for
/// smooth lines (the bitmap backend does not antialias them).
pub const SUPERSAMPLE: u32 = 2;

/// Registers the embedded DejaVu Sans with plotters (once per process).
pub fn register_fonts() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // Both are valid TrueType files shipped by the `dejavu` crate, so
        // registering cannot fail; if it did, text would be missing, not wrong.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
        let _ = plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold());
    });
}

/// The bold face at `size` pixels. (`FontDesc::style` keeps the old face's
/// glyphs in plotters 0.3.7, so the face is chosen here, when it is loaded.)
pub fn bold(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FONT), size, FontStyle::Bold)
}

/// The regular face at `size` pixels.
pub fn regular(size: f64) -> FontDesc<'static> {
    FontDesc::new(FontFamily::Name(FONT), size, FontStyle::Normal)
}

/// The colours used. Those of the animation are on the GIF palette's 6×6×6
/// cube (multiples of 51), so they are encoded exactly.
pub mod colour {
    use plotters::style::RGBColor;

    /// Light grid lines.
    pub const GRID: RGBColor = RGBColor(225, 225, 225);
    /// The cable in the animation.
    pub const CABLE: RGBColor = RGBColor(0, 51, 153);
    /// The path of the tip so far, in the animation.
    pub const TRAIL: RGBColor = RGBColor(153, 153, 204);
    /// The platform (a dark box at the hang-off).
    pub const PLATFORM: RGBColor = RGBColor(51, 51, 51);
    /// The free terminal mass.
    pub const MASS: RGBColor = RGBColor(204, 0, 0);
    /// The anchor of a fixed end.
    pub const ANCHOR: RGBColor = RGBColor(153, 102, 0);
    /// The ground under the seabed's line, a sandy band.
    pub const SEABED: RGBColor = RGBColor(255, 204, 153);
    /// The seabed's line (its trace, or the outline and grid of its patch).
    pub const SEABED_LINE: RGBColor = RGBColor(153, 102, 51);
    /// The touchdown point: the first node on the seabed.
    pub const TOUCHDOWN: RGBColor = RGBColor(204, 0, 153);
    /// Lines of the time-series panels, in order.
    pub const LINES: [RGBColor; 6] = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(60, 60, 60),
    ];
}

/// Viridis from its dark end, as far as `VIRIDIS_TOP`: the last, pale yellow,
/// part is hard to see on white.
pub fn time_colour(fraction: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    const VIRIDIS_TOP: f64 = 0.88;
    let u = fraction.clamp(0.0, 1.0) * VIRIDIS_TOP * (STOPS.len() - 1) as f64;
    let i = (u.floor() as usize).min(STOPS.len() - 2);
    let f = u - i as f64;
    let mix = |a: u8, b: u8| (f64::from(a) + f * (f64::from(b) - f64::from(a))).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// A tick label: at most three decimals, no trailing zeros, no `-0`.
pub fn tick(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// Seconds as a short label: `2 s`, `0.5 s`.
pub fn seconds(v: f64) -> String {
    format!("{} s", tick(v))
}

/// `(min, max)` grown by `fraction` of its span on each side (and to at least
/// `min_span`), so that nothing is drawn on the frame.
pub fn padded(lo: f64, hi: f64, fraction: f64, min_span: f64) -> (f64, f64) {
    let span = (hi - lo).max(min_span);
    let mid = 0.5 * (lo + hi);
    let half = 0.5 * span * (1.0 + 2.0 * fraction);
    (mid - half, mid + half)
}

/// The ranges grown so that one metre is as many pixels across as up, in a
/// plotting area of `pixels` (width, height).
pub fn equal_aspect(x: (f64, f64), z: (f64, f64), pixels: (u32, u32)) -> ((f64, f64), (f64, f64)) {
    let (w, h) = (f64::from(pixels.0.max(1)), f64::from(pixels.1.max(1)));
    let per_pixel = ((x.1 - x.0) / w).max((z.1 - z.0) / h);
    let grow = |r: (f64, f64), n: f64| {
        let mid = 0.5 * (r.0 + r.1);
        (mid - 0.5 * per_pixel * n, mid + 0.5 * per_pixel * n)
    };
    (grow(x, w), grow(z, h))
}

/// A unit for values up to `max_abs`: (divisor, prefix) for J, kJ, MJ, ...
pub fn si_scale(max_abs: f64) -> (f64, &'static str) {
    if max_abs >= 1e7 {
        (1e6, "M")
    } else if max_abs >= 1e4 {
        (1e3, "k")
    } else {
        (1.0, "")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_short() {
        assert_eq!(tick(100.0), "100");
        assert_eq!(tick(-0.0001), "0");
        assert_eq!(tick(2.5), "2.5");
        assert_eq!(tick(-12.125), "-12.125");
        assert_eq!(seconds(2.0), "2 s");
    }

    #[test]
    fn equal_aspect_grows_the_short_side() {
        let (x, z) = equal_aspect((0.0, 100.0), (-10.0, 0.0), (200, 100));
        assert_eq!(x, (0.0, 100.0));
        assert_eq!(z, (-30.0, 20.0));
        let (x, z) = equal_aspect((0.0, 10.0), (-100.0, 0.0), (200, 100));
        assert_eq!(x, (-95.0, 105.0));
        assert_eq!(z, (-100.0, 0.0));
    }

    #[test]
    fn time_colours_run_dark_to_light() {
        let (a, b) = (time_colour(0.0), time_colour(1.0));
        assert_eq!(a, RGBColor(68, 1, 84));
        let lum = |c: RGBColor| u32::from(c.0) + u32::from(c.1) + u32::from(c.2);
        assert!(lum(b) > lum(a) + 200);
    }
}
