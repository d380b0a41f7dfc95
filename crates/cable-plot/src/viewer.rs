//! `viewer.html`: one self-contained page that plays every frame on a canvas.
//!
//! The data is embedded as JSON in a `<script type="application/json">`
//! element: the times, and every node of every frame in whole millimetres (a
//! third of the text of full precision, and far below a pixel), `xz` for a
//! planar run, `xyz` for a 3D one. The page draws a 3D run through its own
//! orthographic projection, [`Projection::oblique`](crate::Projection::oblique)
//! at the azimuth and elevation it starts at (`view`), then wherever
//! dragging the mouse turns it. With a seabed, the data has its `depth` and
//! `slope` (and whether it is `near` enough the cable to be drawn in a 3D
//! view) and the touchdown node of every frame (`-1` for none).

use std::io::Write;

use crate::data::{End, RunData};
use crate::projection::OBLIQUE_VIEW;

const TEMPLATE: &str = include_str!("viewer.html");

/// The page for `run`, with `interval` seconds between the overlaid frames.
#[cfg(test)]
pub fn render(run: &RunData, interval: f64) -> String {
    let mut page = Vec::new();
    write(run, interval, &mut page).expect("writing to memory");
    String::from_utf8(page).expect("the page is UTF-8")
}

/// Writes the page for `run` to `out` (a few megabytes: written as it is
/// made rather than held whole).
pub fn write(run: &RunData, interval: f64, out: &mut dyn Write) -> std::io::Result<()> {
    let title = html_escape(&run.name);
    let (head, rest) = TEMPLATE
        .split_once("__DATA__")
        .expect("the template has a data slot");
    out.write_all(head.replace("__TITLE__", &title).as_bytes())?;
    data_json(run, interval, out)?;
    out.write_all(rest.as_bytes())
}

/// A JSON string safe inside a `<script>` element.
fn json_string(s: &str) -> String {
    serde_json::Value::from(s)
        .to_string()
        .replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A finite number as JSON (shortest form that reads back).
fn number(out: &mut dyn Write, v: f64) -> std::io::Result<()> {
    if v.is_finite() {
        write!(out, "{v}")
    } else {
        out.write_all(b"0")
    }
}

/// `v` in decimal, as `write!(out, "{v}")` writes it but without the
/// formatting machinery (the page holds a number for every coordinate of
/// every frame), at the start of `out`: the number of bytes written.
fn integer(out: &mut [u8], v: i64) -> usize {
    const PAIRS: &[u8; 200] = b"0001020304050607080910111213141516171819\
        2021222324252627282930313233343536373839\
        4041424344454647484950515253545556575859\
        6061626364656667686970717273747576777879\
        8081828384858687888990919293949596979899";
    let sign = usize::from(v < 0);
    let mut n = v.unsigned_abs();
    let len = sign + (n.checked_ilog10().unwrap_or(0) + 1) as usize;
    out[0] = b'-';
    let mut i = len;
    while n >= 100 {
        let pair = 2 * (n % 100) as usize;
        n /= 100;
        i -= 2;
        out[i..i + 2].copy_from_slice(&PAIRS[pair..pair + 2]);
    }
    if n >= 10 {
        out[i - 2..i].copy_from_slice(&PAIRS[2 * n as usize..2 * n as usize + 2]);
    } else {
        out[i - 1] = b'0' + n as u8;
    }
    len
}

/// Metres as whole millimetres, rounded half away from zero (as
/// `f64::round`, without a call to it).
fn millimetres(v: f64) -> i64 {
    let mm = v * 1000.0;
    if mm.abs() >= 1e15 {
        return mm.round() as i64;
    }
    let whole = mm as i64;
    let rest = mm - whole as f64;
    // Without branches: which way a coordinate rounds is a coin toss.
    whole + i64::from(rest >= 0.5) - i64::from(rest <= -0.5)
}

/// Writes the data of the page to `out`: a JSON object.
fn data_json(run: &RunData, interval: f64, out: &mut dyn Write) -> std::io::Result<()> {
    let dimensions = run.dimensions();
    // x_min, x_max, (y_min, y_max,) z_min, z_max.
    // Down to the seabed where it is near the cable, as in frames.png.
    let b = run.bounds_3d(0..run.rows());
    let near = run.seabed.filter(|bed| bed.is_near_bounds(b));
    let b = near.map_or(b, |bed| bed.extend(b));
    let bounds: Vec<f64> = if dimensions == 3 {
        b.iter().flat_map(|&(lo, hi)| [lo, hi]).collect()
    } else {
        vec![b[0].0, b[0].1, b[2].0, b[2].1]
    };
    let end = match run.end {
        End::Free => "free",
        End::Fixed => "fixed",
    };
    write!(
        out,
        "{{\"name\":{},\"end\":\"{end}\",\"dimensions\":{dimensions},\"links\":{},\"frame_dt\":",
        json_string(&run.name),
        run.nodes - 1
    )?;
    number(out, run.frame_dt())?;
    out.write_all(b",\"interval\":")?;
    number(out, interval)?;
    if dimensions == 3 {
        out.write_all(b",\"view\":[")?;
        number(out, OBLIQUE_VIEW.0)?;
        out.write_all(b",")?;
        number(out, OBLIQUE_VIEW.1)?;
        out.write_all(b"]")?;
    }
    out.write_all(b",\"bounds\":[")?;
    for (k, &v) in bounds.iter().enumerate() {
        if k > 0 {
            out.write_all(b",")?;
        }
        number(out, v)?;
    }
    if let Some(bed) = &run.seabed {
        out.write_all(b"],\"seabed\":{\"depth\":")?;
        number(out, bed.depth)?;
        out.write_all(b",\"slope\":[")?;
        number(out, bed.slope[0])?;
        out.write_all(b",")?;
        number(out, bed.slope[1])?;
        write!(out, "],\"near\":{}}},\"touchdown\":[", near.is_some())?;
        let all: Vec<usize> = (0..run.rows()).collect();
        for (i, td) in run.touchdowns(&all).into_iter().enumerate() {
            if i > 0 {
                out.write_all(b",")?;
            }
            match td {
                Some(k) => write!(out, "{k}")?,
                None => out.write_all(b"-1")?,
            }
        }
    }
    out.write_all(b"],\"t\":[")?;
    for (k, &t) in run.t.iter().enumerate() {
        if k > 0 {
            out.write_all(b",")?;
        }
        number(out, t)?;
    }
    if dimensions == 3 {
        out.write_all(b"],\"xyz\":[")?;
    } else {
        out.write_all(b"],\"xz\":[")?;
    }
    // Most of the page: a row at a time into a small buffer (room for a
    // comma and the longest integer for each number, and the brackets).
    let mut line = vec![0u8; run.nodes * dimensions * 21 + 3];
    for i in 0..run.rows() {
        let mut n = 0;
        if i > 0 {
            line[n] = b',';
            n += 1;
        }
        line[n] = b'[';
        n += 1;
        for (k, &v) in run.frame(i).iter().enumerate() {
            if k > 0 {
                line[n] = b',';
                n += 1;
            }
            n += integer(&mut line[n..], millimetres(v));
        }
        line[n] = b']';
        out.write_all(&line[..n + 1])?;
    }
    out.write_all(b"]}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn millimetres_round_as_f64_round() {
        for v in [
            0.0,
            -0.0,
            0.0004,
            0.0005,
            -0.0005,
            0.0015,
            -0.0025,
            1.2345,
            -239.9999995,
            240.0,
            1e9,
            -1e14,
            0.1 + 0.2,
            2.5e-4,
            -2.5e-4,
        ] {
            assert_eq!(millimetres(v), (v * 1000.0).round() as i64, "{v}");
        }
        let mut x = 0.123_456_789_f64;
        for _ in 0..10_000 {
            x = (x * 9_301.0 + 0.492_83).fract() * 600.0 - 300.0;
            assert_eq!(millimetres(x), (x * 1000.0).round() as i64, "{x}");
            let half = (x * 1000.0).trunc() / 1000.0 + 0.0005;
            assert_eq!(millimetres(half), (half * 1000.0).round() as i64, "{half}");
        }
    }

    #[test]
    fn integers_are_written_as_by_format() {
        for v in [
            0,
            7,
            -7,
            9,
            10,
            -10,
            99,
            100,
            101,
            999,
            1000,
            1234,
            -98765,
            100_000,
            i64::MAX,
            i64::MIN,
        ] {
            let mut s = [b'x'; 22];
            let n = integer(&mut s, v);
            assert_eq!(&s[..n], v.to_string().as_bytes());
            assert_eq!(s[n], b'x', "{v}: nothing written after the number");
        }
    }

    #[test]
    fn the_data_is_json_and_cannot_close_the_script() {
        let run = RunData::parse(
            (
                "run.json",
                r#"{"name":"a</script><b>","scenario":{"end":{"kind":"free"}}}"#,
            ),
            (
                "frames.csv",
                "t,x0,z0,x1,z1\n0,0,0,1.2345,-0.5\n0.5,0,0,1,-1\n",
            ),
            ("series.csv", "t,y\n0,0\n"),
        )
        .unwrap();
        let mut json = Vec::new();
        data_json(&run, 2.0, &mut json).unwrap();
        let json = String::from_utf8(json).unwrap();
        assert!(!json.contains('<'));
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(v["name"], "a</script><b>");
        assert_eq!(v["xz"][0], serde_json::json!([0, 0, 1235, -500]));
        assert_eq!(v["t"].to_string(), "[0,0.5]");
        let page = render(&run, 2.0);
        assert!(page.contains("<title>a&lt;/script&gt;&lt;b&gt;: cable viewer</title>"));
        assert_eq!(page.matches("</script>").count(), 2);
    }

    #[test]
    fn a_3d_run_s_data_has_x_y_z_its_box_and_the_view_to_start_at() {
        let run = RunData::parse(
            (
                "run.json",
                r#"{"name":"h","dimensions":3,"scenario":{"end":{"kind":"fixed"}}}"#,
            ),
            (
                "frames.csv",
                "t,x0,y0,z0,x1,y1,z1\n0,0,0,0,1.2345,-2,-0.5\n0.5,0,0,0,1,3,-1\n",
            ),
            ("series.csv", "t,y\n0,0\n"),
        )
        .unwrap();
        let mut json = Vec::new();
        data_json(&run, 1.0, &mut json).unwrap();
        let v: serde_json::Value = serde_json::from_slice(&json).unwrap();
        assert_eq!(v["dimensions"], 3);
        assert_eq!(v["end"], "fixed");
        assert_eq!(v["xyz"][0], serde_json::json!([0, 0, 0, 1235, -2000, -500]));
        assert_eq!(v["xyz"][1], serde_json::json!([0, 0, 0, 1000, 3000, -1000]));
        assert!(v.get("xz").is_none());
        let numbers = |key: &str| -> Vec<f64> {
            v[key]
                .as_array()
                .unwrap()
                .iter()
                .map(|n| n.as_f64().unwrap())
                .collect()
        };
        assert_eq!(numbers("bounds"), [0.0, 1.2345, -2.0, 3.0, -1.0, 0.0]);
        assert_eq!(numbers("view"), [OBLIQUE_VIEW.0, OBLIQUE_VIEW.1]);
        // A planar run says so, and has no view to turn.
        let planar = RunData::parse(
            ("run.json", r#"{"scenario":{"end":{"kind":"free"}}}"#),
            ("frames.csv", "t,x0,z0,x1,z1\n0,0,0,1,-1\n"),
            ("series.csv", "t,y\n0,0\n"),
        )
        .unwrap();
        let mut json = Vec::new();
        data_json(&planar, 1.0, &mut json).unwrap();
        let v: serde_json::Value = serde_json::from_slice(&json).unwrap();
        assert_eq!(v["dimensions"], 2);
        assert!(v.get("view").is_none() && v.get("xyz").is_none());
        assert_eq!(v["bounds"].as_array().unwrap().len(), 4);
    }
}
