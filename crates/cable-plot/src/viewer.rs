//! `viewer.html`: one self-contained page that plays every frame on a canvas.
//!
//! The data is embedded as JSON in a `<script type="application/json">`
//! element: the times, and every node of every frame in whole millimetres (a
//! third of the text of full precision, and far below a pixel).

use std::fmt::Write as _;

use crate::data::{End, RunData};

const TEMPLATE: &str = include_str!("viewer.html");

/// The page for `run`, with `interval` seconds between the overlaid frames.
pub fn render(run: &RunData, interval: f64) -> String {
    let data = data_json(run, interval);
    let title = html_escape(&run.name);
    let mut page = String::with_capacity(TEMPLATE.len() + data.len() + title.len());
    let (head, rest) = TEMPLATE
        .split_once("__DATA__")
        .expect("the template has a data slot");
    page.push_str(&head.replace("__TITLE__", &title));
    page.push_str(&data);
    page.push_str(rest);
    page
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
fn number(out: &mut String, v: f64) {
    if v.is_finite() {
        let _ = write!(out, "{v}");
    } else {
        out.push('0');
    }
}

fn data_json(run: &RunData, interval: f64) -> String {
    let mut s = String::with_capacity(run.positions.len() * 7 + run.rows() * 12 + 256);
    let b = run.bounds(0..run.rows());
    let end = match run.end {
        End::Free => "free",
        End::Fixed => "fixed",
    };
    let _ = write!(
        s,
        "{{\"name\":{},\"end\":\"{end}\",\"links\":{},\"frame_dt\":",
        json_string(&run.name),
        run.nodes - 1
    );
    number(&mut s, run.frame_dt());
    s.push_str(",\"interval\":");
    number(&mut s, interval);
    s.push_str(",\"bounds\":[");
    for (k, v) in [b.0, b.1, b.2, b.3].into_iter().enumerate() {
        if k > 0 {
            s.push(',');
        }
        number(&mut s, v);
    }
    s.push_str("],\"t\":[");
    for (k, &t) in run.t.iter().enumerate() {
        if k > 0 {
            s.push(',');
        }
        number(&mut s, t);
    }
    s.push_str("],\"xz\":[");
    for i in 0..run.rows() {
        if i > 0 {
            s.push(',');
        }
        s.push('[');
        for (k, &v) in run.frame(i).iter().enumerate() {
            if k > 0 {
                s.push(',');
            }
            let _ = write!(s, "{}", (v * 1000.0).round() as i64);
        }
        s.push(']');
    }
    s.push_str("]}");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let json = data_json(&run, 2.0);
        assert!(!json.contains('<'));
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(v["name"], "a</script><b>");
        assert_eq!(v["xz"][0], serde_json::json!([0, 0, 1235, -500]));
        assert_eq!(v["t"].to_string(), "[0,0.5]");
        let page = render(&run, 2.0);
        assert!(page.contains("<title>a&lt;/script&gt;&lt;b&gt;: cable viewer</title>"));
        assert_eq!(page.matches("</script>").count(), 2);
    }
}
