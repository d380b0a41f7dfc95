//! The files `cable` writes: their names, their columns, and how their
//! numbers are written.
//!
//! The writers (`cable run`, `cable static`, `cable modes`) and the reader of
//! a run's output (the pictures) both take the names and columns from here.
//!
//! Numbers are written with a shortest round-trip formatter into a reusable
//! [`Csv`] buffer, in exactly the bytes that `std`'s formatting gives:
//!
//! - [`Csv::num`]: the shortest form that reads back to the same double,
//!   plain decimals (as `Display` writes them: `240`, `0.00001`, `-0`) for
//!   magnitudes in `1e-5..1e16` and for zero, exponent form (as `{:e}` writes
//!   it: `1e-300`, `2.5e17`) outside;
//! - [`Csv::display`]: always as `Display` writes it (no exponent);
//! - [`Csv::time`]: a frame time on its grid ([`frame_decimals`], [`frame_time`]).

use std::fmt;
use std::io::{self, Write};

use cable_runtime::End;

/// `cable run`: every node at every frame, [`frames_header`].
pub const FRAMES_CSV: &str = "frames.csv";
/// `cable run`: the platform, the tip, the energies and tensions at every
/// frame, [`series_columns`].
pub const SERIES_CSV: &str = "series.csv";
/// `cable run --tensions`: the tension at every joint at every frame,
/// [`tensions_header`].
pub const TENSIONS_CSV: &str = "tensions.csv";
/// `cable run`: the scenario as run, the model, statistics, wall times, status.
pub const RUN_JSON: &str = "run.json";

/// `cable static`: the nodes of the equilibrium, [`SHAPE_COLUMNS`].
pub const SHAPE_CSV: &str = "shape.csv";
/// `cable static`: the joint forces, [`STATIC_TENSIONS_COLUMNS`] (the same
/// name as the run's [`TENSIONS_CSV`], in a directory of its own).
pub const STATIC_TENSIONS_CSV: &str = "tensions.csv";
/// `cable static`: residuals, iterations, forces, `q`.
pub const STATIC_JSON: &str = "static.json";
/// `cable static`: the shape seen from the side, the seabed and the touchdown marked.
pub const SHAPE_PNG: &str = "shape.png";

/// `cable modes`: one row a mode, [`MODES_COLUMNS`].
pub const MODES_CSV: &str = "modes.csv";
/// `cable modes`: the mode shapes in generalised coordinates, [`mode_shapes_header`].
pub const MODE_SHAPES_CSV: &str = "mode_shapes.csv";
/// `cable modes`: the static nodes and the modes' node displacements,
/// [`mode_nodes_header`].
pub const MODE_NODES_CSV: &str = "mode_nodes.csv";

/// The pictures of a run: the configurations overlaid.
pub const FRAMES_PNG: &str = "frames.png";
/// The pictures of a run: the time series.
pub const SERIES_PNG: &str = "series.png";
/// The pictures of a run: the motion, animated.
pub const ANIMATION_GIF: &str = "animation.gif";
/// The pictures of a run: one self-contained page.
pub const VIEWER_HTML: &str = "viewer.html";
/// The pictures of a run, by file name.
pub const PICTURES: [&str; 4] = [FRAMES_PNG, SERIES_PNG, ANIMATION_GIF, VIEWER_HTML];

/// The columns of [`SERIES_CSV`], by name.
pub mod series {
    /// Time, s.
    pub const T: &str = "t";
    /// The platform's heave, m, positive down.
    pub const Y: &str = "y";
    /// Its rate, m/s.
    pub const YD: &str = "yd";
    /// The end node, m.
    pub const TIP_X: &str = "tip_x";
    /// The end node, m, z up.
    pub const TIP_Z: &str = "tip_z";
    /// The end node, m (3D only).
    pub const TIP_Y: &str = "tip_y";
    /// The hang-off point `P_0`, m (3D, when its motion is prescribed).
    pub const HANG_OFF_X: &str = "hang_off_x";
    /// The hang-off point `P_0`, m.
    pub const HANG_OFF_Y: &str = "hang_off_y";
    /// The hang-off point `P_0`, m, z up.
    pub const HANG_OFF_Z: &str = "hang_off_z";
    /// Kinetic energy, J.
    pub const KINETIC: &str = "kinetic";
    /// Potential energy, J.
    pub const POTENTIAL: &str = "potential";
    /// Energy dissipated since the start, J.
    pub const DISSIPATED: &str = "dissipated";
    /// The tension at the hang-off, N.
    pub const TOP_TENSION: &str = "top_tension";
    /// The pull on the anchor of a fixed end, N.
    pub const ANCHOR_TENSION: &str = "anchor_tension";
}

/// The columns of [`SERIES_CSV`] for a cable with the end `end`: the
/// anchor's tension last for a fixed end.
pub fn series_columns(end: End) -> &'static [&'static str] {
    use series::*;
    const COLUMNS: [&str; 10] = [
        T,
        Y,
        YD,
        TIP_X,
        TIP_Z,
        KINETIC,
        POTENTIAL,
        DISSIPATED,
        TOP_TENSION,
        ANCHOR_TENSION,
    ];
    match end {
        End::Free => &COLUMNS[..9],
        End::Fixed => &COLUMNS,
    }
}

/// The columns of [`SERIES_CSV`] for a 3D cable: `tip_y` after `tip_x`, and
/// the hang-off's `x, y, z` last when it follows a prescribed path (`moving`).
pub fn series_columns_3d(end: End, moving: bool) -> Vec<&'static str> {
    use series::*;
    let mut c = vec![
        T,
        Y,
        YD,
        TIP_X,
        TIP_Y,
        TIP_Z,
        KINETIC,
        POTENTIAL,
        DISSIPATED,
        TOP_TENSION,
    ];
    if end == End::Fixed {
        c.push(ANCHOR_TENSION);
    }
    if moving {
        c.extend([HANG_OFF_X, HANG_OFF_Y, HANG_OFF_Z]);
    }
    c
}

/// The columns `x{k}`, `y{k}`, `z{k}` of node `k` in a 3D [`FRAMES_CSV`].
pub fn node_columns_3d(k: usize) -> [String; 3] {
    [format!("x{k}"), format!("y{k}"), format!("z{k}")]
}

/// The header of a 3D [`FRAMES_CSV`] for `links` links: `t,x0,y0,z0,…,xn,yn,zn`.
pub fn frames_header_3d(links: usize) -> String {
    let mut h = String::from("t");
    for k in 0..=links {
        for c in node_columns_3d(k) {
            h.push(',');
            h.push_str(&c);
        }
    }
    h
}

/// The columns `x{k}`, `z{k}` of node `k` in [`FRAMES_CSV`].
pub fn node_columns(k: usize) -> [String; 2] {
    [format!("x{k}"), format!("z{k}")]
}

/// The header of [`FRAMES_CSV`] for `links` links: `t,x0,z0,…,xn,zn`.
pub fn frames_header(links: usize) -> String {
    let mut h = String::from("t");
    for k in 0..=links {
        let [x, z] = node_columns(k);
        h.push(',');
        h.push_str(&x);
        h.push(',');
        h.push_str(&z);
    }
    h
}

/// The header of [`TENSIONS_CSV`] for `links` links: `t,T1,…,Tn,T_end`.
pub fn tensions_header(links: usize) -> String {
    let mut h = String::from("t");
    for k in 1..=links {
        h.push_str(&format!(",T{k}"));
    }
    h.push_str(",T_end");
    h
}

/// The columns of [`SHAPE_CSV`].
pub const SHAPE_COLUMNS: [&str; 3] = ["node", "x", "z"];

/// The columns of [`STATIC_TENSIONS_CSV`].
pub const STATIC_TENSIONS_COLUMNS: [&str; 8] = [
    "joint",
    "x",
    "z",
    "fx",
    "fz",
    "tension",
    "axial",
    "direction",
];

/// The columns of [`MODES_CSV`].
pub const MODES_COLUMNS: [&str; 6] = ["mode", "omega", "period", "frequency", "main_dof", "share"];

/// The name of generalised coordinate `i` in the modes' files: `y`, `theta1`, ….
pub fn dof_name(i: usize) -> String {
    if i == 0 {
        "y".into()
    } else {
        format!("theta{i}")
    }
}

/// The header of [`MODE_SHAPES_CSV`] for `modes` modes: `dof,q,mode1,…`.
pub fn mode_shapes_header(modes: usize) -> String {
    let mut h = String::from("dof,q");
    for i in 1..=modes {
        h.push_str(&format!(",mode{i}"));
    }
    h
}

/// [`SHAPE_COLUMNS`] of a 3D scenario.
pub const SHAPE_COLUMNS_3D: [&str; 4] = ["node", "x", "y", "z"];

/// [`STATIC_TENSIONS_COLUMNS`] of a 3D scenario: `direction` is the force's
/// angle from the upward vertical.
pub const STATIC_TENSIONS_COLUMNS_3D: [&str; 10] = [
    "joint",
    "x",
    "y",
    "z",
    "fx",
    "fy",
    "fz",
    "tension",
    "axial",
    "direction",
];

/// [`mode_nodes_header`] of a 3D scenario: `node,x,y,z,dx1,dy1,dz1,…`.
pub fn mode_nodes_header_3d(modes: usize) -> String {
    let mut h = String::from("node,x,y,z");
    for i in 1..=modes {
        h.push_str(&format!(",dx{i},dy{i},dz{i}"));
    }
    h
}

/// The header of [`MODE_NODES_CSV`] for `modes` modes: `node,x,z,dx1,dz1,…`.
pub fn mode_nodes_header(modes: usize) -> String {
    let mut h = String::from("node,x,z");
    for i in 1..=modes {
        h.push_str(&format!(",dx{i},dz{i}"));
    }
    h
}

// --- Numbers -----------------------------------------------------------------

/// The fewest decimals (up to 9) in which the frame interval and the duration
/// are exact, so that frame `k` prints as `k·dt` and not as the double nearest
/// to the sum (`19.99`, not `19.990000000000002`); `None` for an interval with
/// no short decimal form (then the shortest round-trip form is printed).
pub fn frame_decimals(frame_dt: f64, duration: f64) -> Option<usize> {
    (0..=9).find(|&d| {
        let scale = 10f64.powi(d as i32);
        [frame_dt, duration].iter().all(|&v| {
            let scaled = v * scale;
            (scaled - scaled.round()).abs() <= 1e-6f64.max(scaled.abs() * 1e-12)
        })
    })
}

/// `t` in `decimals` decimals without trailing zeros (`0.2`, `19.99`, `0`),
/// or with `None` as `Display` writes it; see [`Csv::time`].
pub fn frame_time(t: f64, decimals: Option<usize>) -> String {
    let mut csv = Csv::new();
    csv.time(t, decimals);
    csv.into_string()
}

/// A value as [`Csv::num`] writes it, for `format!`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut csv = Csv::new();
        csv.num(self.0);
        f.write_str(csv.as_str())
    }
}

/// The shortest decimal that reads back to a finite double:
/// `±0.d₁d₂…dₙ × 10^point`, no leading or trailing zero digits (`len` 0 for zero).
struct Decimal {
    negative: bool,
    digits: [u8; 24],
    len: usize,
    point: i32,
}

impl Decimal {
    /// From the formatter's text of a finite value (`-1.25e-7`, `0.001234`,
    /// `1234000.0`, `1.5e+300`, `-0.0`).
    fn parse(text: &str) -> Decimal {
        let bytes = text.as_bytes();
        let negative = bytes.first() == Some(&b'-');
        let mut d = Decimal {
            negative,
            digits: [0; 24],
            len: 0,
            point: 0,
        };
        let mut int_len = None;
        let mut i = usize::from(negative);
        while i < bytes.len() {
            match bytes[i] {
                b'.' => int_len = Some(d.len as i32),
                b'e' | b'E' => break,
                b => {
                    // Leading zeros carry no digit; each before the point shifts it.
                    // (An integer part of zeros, `0.001`, counts for nothing.)
                    if d.len == 0 && b == b'0' {
                        if int_len.is_some() {
                            d.point -= 1;
                        }
                    } else {
                        d.digits[d.len] = b;
                        d.len += 1;
                    }
                }
            }
            i += 1;
        }
        let int_len = int_len.unwrap_or(d.len as i32);
        let mut exponent = 0i32;
        if i < bytes.len() {
            let mut sign = 1;
            let mut j = i + 1;
            match bytes.get(j) {
                Some(b'-') => {
                    sign = -1;
                    j += 1;
                }
                Some(b'+') => j += 1,
                _ => {}
            }
            for &b in &bytes[j..] {
                exponent = exponent * 10 + i32::from(b - b'0');
            }
            exponent *= sign;
        }
        // `point` so far counts the zeros after the point before the first
        // digit (negative); the digits before the point move it up.
        d.point += int_len + exponent;
        while d.len > 0 && d.digits[d.len - 1] == b'0' {
            d.len -= 1;
        }
        if d.len == 0 {
            d.point = 0;
        }
        d
    }

    /// As `Display` writes it: plain decimals, never an exponent.
    fn plain(&self, out: &mut Vec<u8>) {
        if self.negative {
            out.push(b'-');
        }
        let digits = &self.digits[..self.len];
        let n = self.len as i32;
        let p = self.point;
        if self.len == 0 {
            out.push(b'0');
        } else if p <= 0 {
            out.extend_from_slice(b"0.");
            out.resize(out.len() + (-p) as usize, b'0');
            out.extend_from_slice(digits);
        } else if p < n {
            out.extend_from_slice(&digits[..p as usize]);
            out.push(b'.');
            out.extend_from_slice(&digits[p as usize..]);
        } else {
            out.extend_from_slice(digits);
            out.resize(out.len() + (p - n) as usize, b'0');
        }
    }

    /// As `{:e}` writes it: `d[.ddd]e[-]x`.
    fn exponential(&self, out: &mut Vec<u8>) {
        if self.negative {
            out.push(b'-');
        }
        if self.len == 0 {
            out.extend_from_slice(b"0e0");
            return;
        }
        out.push(self.digits[0]);
        if self.len > 1 {
            out.push(b'.');
            out.extend_from_slice(&self.digits[1..self.len]);
        }
        out.push(b'e');
        let e = self.point - 1;
        if e < 0 {
            out.push(b'-');
        }
        push_uint(out, e.unsigned_abs() as usize);
    }

    /// The decimals of the plain form (0 for an integer).
    fn decimals(&self) -> i32 {
        (self.len as i32 - self.point).max(0)
    }
}

/// Whether the shortest digits of the finite `v`, with `decimals` decimals
/// (negative: zeros before the point), may be one of two equally near: when
/// `v` is exactly the midpoint between them, with one decimal more, ending in
/// 5. The formatter then rounds to even and `std` does not always; such
/// values (dyadic, with few bits after the point, near 2^52 ulps) are left
/// to `std`.
fn is_tie(v: f64, decimals: i32) -> bool {
    let e = odd_exponent(v);
    e < 0 && decimals == -e - 1
}

/// `e` of `v = odd · 2^e` (`v` finite, not zero): `v` has exactly `−e`
/// decimals, the last a 5, when `e < 0`.
fn odd_exponent(v: f64) -> i32 {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (mantissa, exponent) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), biased - 1075)
    };
    if mantissa == 0 {
        return 0;
    }
    exponent + mantissa.trailing_zeros() as i32
}

fn push_uint(out: &mut Vec<u8>, mut v: usize) {
    let mut buf = [0u8; 20];
    let mut i = buf.len();
    loop {
        i -= 1;
        buf[i] = b'0' + (v % 10) as u8;
        v /= 10;
        if v == 0 {
            break;
        }
    }
    out.extend_from_slice(&buf[i..]);
}

/// A CSV text being built, reused row after row: fields separated by commas,
/// rows ended by line breaks, numbers written by a shortest round-trip
/// formatter in the bytes `std`'s formatting gives (see the [module](self)).
#[derive(Default)]
pub struct Csv {
    text: Vec<u8>,
    /// Whether the next field starts a row (no comma before it).
    row_start: bool,
    digits: zmij::Buffer,
}

impl fmt::Debug for Csv {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Csv")
            .field("text", &self.as_str())
            .finish_non_exhaustive()
    }
}

impl Csv {
    /// An empty text.
    pub fn new() -> Csv {
        Csv {
            text: Vec::new(),
            row_start: true,
            digits: zmij::Buffer::new(),
        }
    }

    /// The text so far.
    pub fn as_str(&self) -> &str {
        std::str::from_utf8(&self.text).expect("the text is ASCII and the fields given")
    }

    /// The text so far, as bytes.
    pub fn as_bytes(&self) -> &[u8] {
        &self.text
    }

    /// The text, taken.
    pub fn into_string(self) -> String {
        String::from_utf8(self.text).expect("the text is ASCII and the fields given")
    }

    /// Empties the text (keeping its room).
    pub fn clear(&mut self) {
        self.text.clear();
        self.row_start = true;
    }

    /// Writes the text to `out` and empties it.
    pub fn write_to(&mut self, out: &mut impl Write) -> io::Result<()> {
        out.write_all(&self.text)?;
        self.clear();
        Ok(())
    }

    fn separate(&mut self) {
        if !self.row_start {
            self.text.push(b',');
        }
        self.row_start = false;
    }

    /// Ends the row.
    pub fn end_row(&mut self) {
        self.text.push(b'\n');
        self.row_start = true;
    }

    /// A row of `columns`, the header.
    pub fn header(&mut self, columns: &[&str]) {
        for c in columns {
            self.field(c);
        }
        self.end_row();
    }

    /// A text field, as it is.
    pub fn field(&mut self, text: &str) {
        self.separate();
        self.text.extend_from_slice(text.as_bytes());
    }

    /// An integer field.
    pub fn int(&mut self, v: usize) {
        self.separate();
        push_uint(&mut self.text, v);
    }

    fn decimal(&mut self, v: f64) -> Decimal {
        Decimal::parse(self.digits.format_finite(v))
    }

    fn non_finite(&mut self, v: f64) {
        self.text.extend_from_slice(if v.is_nan() {
            b"NaN"
        } else if v > 0.0 {
            b"inf"
        } else {
            b"-inf"
        });
    }

    /// `v` as `Display` writes it into the text, without a comma.
    fn push_plain(&mut self, v: f64) {
        if !v.is_finite() {
            return self.non_finite(v);
        }
        let a = v.abs();
        if a == 0.0 {
            let zero: &[u8] = if v.is_sign_negative() { b"-0" } else { b"0" };
            return self.text.extend_from_slice(zero);
        }
        if (1e-5..1e16).contains(&a) {
            // The formatter writes these in plain decimals (its exponents
            // -5..=15), as `Display` does but for `.0` on integers.
            let e = odd_exponent(v);
            let text = self.digits.format_finite(v).as_bytes();
            let text = text.strip_suffix(b".0").unwrap_or(text);
            // Below 1e16 the digits have at most 21 decimals: no tie unless
            // `v` has at most 22.
            if (-22..0).contains(&e) {
                let decimals = text
                    .iter()
                    .position(|&b| b == b'.')
                    .map_or(0, |dot| text.len() - dot - 1);
                if decimals as i32 == -e - 1 {
                    let _ = write!(self.text, "{v}");
                    return;
                }
            }
            return self.text.extend_from_slice(text);
        }
        let dec = self.decimal(v);
        if is_tie(v, dec.decimals()) {
            let _ = write!(self.text, "{v}");
        } else {
            dec.plain(&mut self.text);
        }
    }

    /// A number field as `Display` writes `v`: the shortest round-trip
    /// digits, plain decimals (`240`, `-0`, `0.00001`, `1e-300` in full).
    pub fn display(&mut self, v: f64) {
        self.separate();
        self.push_plain(v);
    }

    /// A number field in the shortest form that reads back to the same
    /// double: as `Display` for zero, non-finite values and magnitudes in
    /// `1e-5..1e16`, otherwise in exponent form as `{:e}` writes it (`1e-300`,
    /// `2.5e17`).
    pub fn num(&mut self, v: f64) {
        self.separate();
        let a = v.abs();
        if a == 0.0 || !a.is_finite() || (1e-5..1e16).contains(&a) {
            self.push_plain(v);
        } else {
            let dec = self.decimal(v);
            if is_tie(v, dec.len as i32 - dec.point) {
                let _ = write!(self.text, "{v:e}");
            } else {
                dec.exponential(&mut self.text);
            }
        }
    }

    /// A frame time field: `t` rounded to `decimals` decimals, without
    /// trailing zeros (`0.2`, `19.99`, `0`; never `-0`), as
    /// `format!("{t:.decimals$}")` trimmed; with `None`, as `Display` writes it.
    pub fn time(&mut self, t: f64, decimals: Option<usize>) {
        self.separate();
        let Some(d) = decimals else {
            return self.push_plain(t);
        };
        // Below 1e6 a double is closer than 1e-10 to its shortest decimal,
        // so one with at most `d ≤ 9` decimals is `t` rounded to `d`.
        if d <= 9 && t.abs() < 1e6 {
            let dec = self.decimal(t);
            if dec.decimals() <= d as i32 {
                if dec.len == 0 {
                    self.text.push(b'0');
                } else {
                    dec.plain(&mut self.text);
                }
                return;
            }
        }
        let mut s = format!("{t:.d$}");
        if s.contains('.') {
            let kept = s.trim_end_matches('0').trim_end_matches('.').len();
            s.truncate(kept);
        }
        self.text
            .extend_from_slice(if s == "-0" { b"0" } else { s.as_bytes() });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What `cable` wrote before this module: `Display`, `{:e}` outside
    /// `1e-5..1e16`.
    fn old_num(v: f64) -> String {
        let a = v.abs();
        if a == 0.0 || !a.is_finite() || (1e-5..1e16).contains(&a) {
            format!("{v}")
        } else {
            format!("{v:e}")
        }
    }

    fn old_frame_time(t: f64, decimals: Option<usize>) -> String {
        match decimals {
            Some(d) => {
                let mut s = format!("{t:.d$}");
                if s.contains('.') {
                    let kept = s.trim_end_matches('0').trim_end_matches('.').len();
                    s.truncate(kept);
                }
                if s == "-0" { "0".into() } else { s }
            }
            None => t.to_string(),
        }
    }

    /// xorshift64*: the same values on every run.
    struct Bits(u64);

    impl Bits {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
        }
        fn unit(&mut self) -> f64 {
            (self.next() >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn check(csv: &mut Csv, v: f64) {
        csv.clear();
        csv.num(v);
        assert_eq!(
            csv.as_str(),
            old_num(v),
            "num of {v:?} ({:#x})",
            v.to_bits()
        );
        csv.clear();
        csv.display(v);
        assert_eq!(csv.as_str(), format!("{v}"), "display of {v:?}");
    }

    /// Powers of ten, the range's bounds and their neighbours, integers,
    /// zeros, subnormals, extremes and non-finite values.
    fn edge_values() -> Vec<f64> {
        let mut v = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            240.0,
            0.1,
            0.2,
            0.3,
            1.0 / 3.0,
            2.0 / 3.0,
            1e-5,
            1e16,
            9.999999999999999e-6,
            9.999999999999998e15,
            f64::MIN_POSITIVE,
            f64::MIN_POSITIVE / 2.0,
            f64::from_bits(1),
            f64::from_bits(2),
            f64::from_bits(0x000f_ffff_ffff_ffff),
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            -1.4695761589768224e-14,
            -14.686720549674089,
            2.5e17,
            1e-300,
            123456789012345680.0,
            9007199254740993.0,
            4503599627370496.5,
            0.30000000000000004,
            19.990000000000002,
            5e-324,
            1.7976931348623157e308,
            2.2250738585072014e-308,
            2.225073858507201e-308,
            // Midpoints of two shortest forms (`std` rounds them up).
            // 950000000000000.25, between …0.2 and …0.3.
            f64::from_bits(0x430b_0028_e44b_0002),
            8.0 + 2f64.powi(-16),
        ];
        for e in -325..=308 {
            let p: f64 = format!("1e{e}").parse().unwrap();
            for x in [p, 2.0 * p, 5.0 * p, 9.5 * p, 1.5 * p] {
                for b in [
                    x.to_bits().wrapping_sub(2),
                    x.to_bits().wrapping_sub(1),
                    x.to_bits(),
                    x.to_bits() + 1,
                    x.to_bits() + 2,
                ] {
                    let y = f64::from_bits(b);
                    v.push(y);
                    v.push(-y);
                }
            }
        }
        for i in -2000i64..=2000 {
            v.push(i as f64);
            v.push(i as f64 * 1e12);
            v.push(i as f64 / 8.0);
        }
        for k in 0..=63 {
            v.push(2f64.powi(k));
            v.push(2f64.powi(-k));
            v.push(2f64.powi(k * 16));
            v.push(2f64.powi(-k * 16));
        }
        v
    }

    #[test]
    fn numbers_are_the_bytes_std_writes_at_the_edges() {
        let mut csv = Csv::new();
        for v in edge_values() {
            check(&mut csv, v);
        }
        for (x, text) in [
            (0.0, "0"),
            (-0.0, "-0"),
            (240.0, "240"),
            (-14.686720549674089, "-14.686720549674089"),
            (-1.4695761589768224e-14, "-1.4695761589768224e-14"),
            (1e-300, "1e-300"),
            (2.5e17, "2.5e17"),
            (1e-5, "0.00001"),
            (1e16, "1e16"),
            (1e15, "1000000000000000"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            assert_eq!(Num(x).to_string(), text);
        }
    }

    #[test]
    fn numbers_are_the_bytes_std_writes_for_random_values() {
        let mut csv = Csv::new();
        let mut bits = Bits(0x9e37_79b9_7f4a_7c15);
        for i in 0..400_000 {
            // Any bit pattern: every exponent, subnormals, NaNs.
            check(&mut csv, f64::from_bits(bits.next()));
            // Values of a cable's size, and of every size.
            let u = bits.unit() - 0.5;
            check(&mut csv, u * 1000.0);
            let e = (bits.next() % 700) as i32 - 350;
            check(&mut csv, u * 10f64.powi(e));
            // Short decimals, whose neighbours need many digits.
            let short = (bits.next() % 100_000) as f64 / 10f64.powi(i % 12);
            check(&mut csv, short);
            check(&mut csv, f64::from_bits(short.to_bits() + 1));
            // Subnormals.
            check(&mut csv, f64::from_bits(bits.next() >> 12));
            // Dyadic values, some the midpoint of two shortest forms.
            let odd = (bits.next() >> (11 + bits.next() % 50)) | 1;
            check(
                &mut csv,
                odd as f64 * 2f64.powi(-((bits.next() % 64) as i32)),
            );
        }
    }

    #[test]
    fn rows_are_separated_and_ended() {
        let mut csv = Csv::new();
        csv.header(&["t", "x"]);
        csv.time(0.5, Some(1));
        csv.num(-0.0);
        csv.int(12);
        csv.field("theta1");
        csv.display(1e-7);
        csv.end_row();
        assert_eq!(csv.as_str(), "t,x\n0.5,-0,12,theta1,0.0000001\n");
        let mut out = Vec::new();
        csv.write_to(&mut out).unwrap();
        assert!(csv.as_str().is_empty());
        csv.num(1.0);
        csv.end_row();
        assert_eq!(csv.as_str(), "1\n");
    }

    #[test]
    fn frame_times_print_on_their_grid() {
        assert_eq!(frame_decimals(0.005, 30.0), Some(3));
        assert_eq!(frame_decimals(0.01, 60.0), Some(2));
        assert_eq!(frame_decimals(0.5, 15.0), Some(1));
        assert_eq!(frame_decimals(2.0, 10.0), Some(0));
        // The duration needs more decimals than the interval.
        assert_eq!(frame_decimals(0.1, 12.25), Some(2));
        assert_eq!(frame_decimals(1.0 / 3.0, 10.0), None);
        // The frame time the sum gives, printed on the grid.
        let t = 1999.0 * 0.01;
        assert_eq!(t.to_string(), "19.990000000000002");
        assert_eq!(frame_time(t, frame_decimals(0.01, 20.0)), "19.99");
        assert_eq!(frame_time(0.0, Some(3)), "0");
        assert_eq!(frame_time(-0.0, Some(3)), "0");
        assert_eq!(frame_time(-1e-12, Some(3)), "0");
        assert_eq!(frame_time(40.0 * 0.005, Some(3)), "0.2");
        assert_eq!(frame_time(10.0, Some(2)), "10");
        assert_eq!(frame_time(10.0, Some(0)), "10");
        assert_eq!(frame_time(0.005, Some(3)), "0.005");
        assert_eq!(frame_time(1.0 / 3.0, None), (1.0f64 / 3.0).to_string());
    }

    #[test]
    fn frame_times_are_the_bytes_std_writes() {
        let mut bits = Bits(0x2545_f491_4f6c_dd1d);
        let check = |t: f64, d: Option<usize>| {
            assert_eq!(frame_time(t, d), old_frame_time(t, d), "{t:?} in {d:?}");
        };
        for dt in [
            0.005, 0.01, 0.02, 0.05, 0.1, 0.25, 0.5, 1.0, 2.0, 1e-4, 1e-9, 0.003,
        ] {
            for duration in [1.0, 10.0, 30.0, 60.0, 12.25, 1000.0] {
                let d = frame_decimals(dt, duration);
                let frames = ((duration / dt).round() as usize).min(20_000);
                // As the schedule makes them, and as a running sum.
                let mut sum = 0.0;
                for k in 0..=frames {
                    check(k as f64 * dt, d);
                    check(sum, d);
                    sum += dt;
                }
            }
        }
        for _ in 0..200_000 {
            let u = bits.unit();
            let places = (bits.next() % 12) as usize;
            let d = Some(places);
            check(u * 100.0, d);
            check(-u, d);
            check(u * 1e7, d);
            check((u * 1e4).round() / 1e3, d);
            check(f64::from_bits(bits.next()), d);
            check(f64::from_bits(bits.next()), None);
            // Ties of the decimal grid, and their neighbours.
            let tie = ((bits.next() % 10_000) as f64 + 0.5) / 10f64.powi(places as i32);
            for b in [tie.to_bits() - 1, tie.to_bits(), tie.to_bits() + 1] {
                check(f64::from_bits(b), d);
            }
        }
        for t in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 5e-324, 1e300] {
            for d in [None, Some(0), Some(3), Some(9)] {
                check(t, d);
            }
        }
    }

    #[test]
    fn headers_name_every_column() {
        assert_eq!(frames_header(2), "t,x0,z0,x1,z1,x2,z2");
        assert_eq!(tensions_header(3), "t,T1,T2,T3,T_end");
        assert_eq!(
            series_columns(End::Free).join(","),
            "t,y,yd,tip_x,tip_z,kinetic,potential,dissipated,top_tension"
        );
        assert_eq!(
            series_columns(End::Fixed).last(),
            Some(&series::ANCHOR_TENSION)
        );
        assert_eq!(mode_shapes_header(2), "dof,q,mode1,mode2");
        assert_eq!(mode_nodes_header(2), "node,x,z,dx1,dz1,dx2,dz2");
        assert_eq!(dof_name(0), "y");
        assert_eq!(dof_name(3), "theta3");
    }
}
