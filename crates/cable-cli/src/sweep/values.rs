//! `--set KEY=VALUES`: the values a sweep gives a key, the product of the
//! keys' values (the cases, in order) and `--shard I/N`.
//!
//! VALUES is a comma list of items; an item is a TOML value (`0.5`, `3`,
//! `true`, `"angles"`, an array `[0.0, 0.05]` or inline table, whose own
//! commas do not split; a bare word is a string), an integer range `a..b`
//! (both ends included: `1..200` is 200 values, as `seq 1 200`), or a float
//! range `a..b:step` (`a`, `a + step`, … up to `b` included, each rounded to
//! the decimals written).

/// A key and the values a sweep gives it, as text (TOML values).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Axis {
    /// The scenario's dotted key, e.g. `platform.forcing.seed`.
    pub key: String,
    /// Its values, each a TOML value or a bare word.
    pub values: Vec<String>,
}

/// The most values one `--set` may expand to, and the most cases a sweep
/// may have: beyond that it is a typo (`1..1e9`).
pub const MAX_CASES: usize = 1_000_000;

/// Parses `KEY=VALUES`.
pub fn parse_set(text: &str) -> Result<Axis, String> {
    let (key, values) = text
        .split_once('=')
        .ok_or_else(|| format!("--set {text}: expected KEY=VALUES, e.g. water.current=0.5,1.0"))?;
    let key = key.trim();
    let valid = !key.is_empty()
        && key.split('.').all(|part| {
            !part.is_empty()
                && part
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        });
    if !valid {
        return Err(format!(
            "--set {text}: `{key}` is not a dotted key of a scenario, e.g. platform.forcing.seed"
        ));
    }
    let values = parse_values(values).map_err(|e| format!("--set {text}: {e}"))?;
    Ok(Axis {
        key: key.to_owned(),
        values,
    })
}

/// `text` split at its commas outside brackets, braces and quotes, so
/// that an array or inline table is one item (`[0.0, 0.05],[0.02, 0.0]`
/// is two slopes); `None` if a bracket or quote is left open or closed
/// unopened.
fn items(text: &str) -> Option<Vec<&str>> {
    let (mut out, mut start, mut depth) = (Vec::new(), 0, 0i32);
    let mut quote: Option<char> = None;
    let mut escaped = false;
    for (i, c) in text.char_indices() {
        if let Some(q) = quote {
            if escaped {
                escaped = false;
            } else if c == '\\' && q == '"' {
                escaped = true;
            } else if c == q {
                quote = None;
            }
            continue;
        }
        match c {
            '"' | '\'' => quote = Some(c),
            '[' | '{' => depth += 1,
            ']' | '}' => {
                depth -= 1;
                if depth < 0 {
                    return None;
                }
            }
            ',' if depth == 0 => {
                out.push(&text[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    (depth == 0 && quote.is_none()).then(|| {
        out.push(&text[start..]);
        out
    })
}

/// Parses VALUES (see the module's doc) into the values, in order.
pub fn parse_values(text: &str) -> Result<Vec<String>, String> {
    let mut out = Vec::new();
    let items = items(text)
        .ok_or_else(|| format!("`{text}`: its brackets, braces or quotes do not pair up"))?;
    for item in items {
        let item = item.trim();
        if item.is_empty() {
            return Err("an empty value (two commas, or a comma at an end)".into());
        }
        let literal = ['"', '\'', '[', '{'].iter().any(|&c| item.starts_with(c));
        match item.split_once("..") {
            // A quoted string may hold `..`, and an array or table is a value.
            Some((a, b)) if !literal => {
                range(a, b.strip_prefix('=').unwrap_or(b), &mut out)?;
            }
            _ => out.push(item.to_owned()),
        }
        if out.len() > MAX_CASES {
            return Err(format!("more than {MAX_CASES} values"));
        }
    }
    Ok(out)
}

/// `a..b` (integers) or `a..b:step` (numbers), both ends included.
fn range(a: &str, b: &str, out: &mut Vec<String>) -> Result<(), String> {
    let (b, step) = match b.split_once(':') {
        Some((b, step)) => (b, Some(step)),
        None => (b, None),
    };
    let Some(step_text) = step else {
        let (Ok(lo), Ok(hi)) = (a.parse::<i64>(), b.parse::<i64>()) else {
            return Err(format!(
                "`{a}..{b}`: a range of integers is `a..b` (both ends included); \
                 one of numbers needs a step, `a..b:step`"
            ));
        };
        if lo > hi {
            return Err(format!(
                "`{a}..{b}`: the range is empty (its start is past its end)"
            ));
        }
        if (hi - lo) as u64 >= MAX_CASES as u64 {
            return Err(format!("`{a}..{b}`: more than {MAX_CASES} values"));
        }
        out.extend((lo..=hi).map(|v| v.to_string()));
        return Ok(());
    };
    let number = |s: &str| {
        s.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("`{s}` in `{a}..{b}:{step_text}` is not a number"))
    };
    let (lo, hi, step) = (number(a)?, number(b)?, number(step_text)?);
    if step <= 0.0 {
        return Err(format!("`{a}..{b}:{step_text}`: the step must be positive"));
    }
    if lo > hi {
        return Err(format!(
            "`{a}..{b}:{step_text}`: the range is empty (its start is past its end)"
        ));
    }
    let count = ((hi - lo) / step + 1e-9).floor() + 1.0;
    if count > MAX_CASES as f64 {
        return Err(format!(
            "`{a}..{b}:{step_text}`: more than {MAX_CASES} values"
        ));
    }
    // Each value `a + k·step` rounded to the decimals written, so that
    // `0..0.3:0.1` gives 0.3 and not 0.30000000000000004.
    let decimals = [a, b, step_text]
        .iter()
        .map(|s| s.trim().split_once('.').map_or(0, |(_, f)| f.len()))
        .max()
        .unwrap_or(0)
        .min(15);
    for k in 0..count as usize {
        let v = lo + k as f64 * step;
        let text = format!("{v:.decimals$}");
        // A float stays a float in TOML (`1.0`, not `1`).
        let v: f64 = text
            .parse()
            .map_err(|_| format!("`{text}` is not a number"))?;
        out.push(if v.fract() == 0.0 && v.abs() < 1e15 {
            format!("{v:.1}")
        } else {
            format!("{v}")
        });
    }
    Ok(())
}

/// Every combination of the axes' values, the first axis slowest (as nested
/// loops in the order given): case `k`'s `(key, value)` pairs.
pub fn product(axes: &[Axis]) -> Result<Vec<Vec<(String, String)>>, String> {
    let mut count: usize = 1;
    for axis in axes {
        count = count
            .checked_mul(axis.values.len())
            .filter(|&c| c <= MAX_CASES)
            .ok_or_else(|| format!("more than {MAX_CASES} cases"))?;
    }
    let mut cases = Vec::with_capacity(count);
    for k in 0..count {
        let mut rest = k;
        let mut case = vec![(String::new(), String::new()); axes.len()];
        for (j, axis) in axes.iter().enumerate().rev() {
            let n = axis.values.len();
            case[j] = (axis.key.clone(), axis.values[rest % n].clone());
            rest /= n;
        }
        cases.push(case);
    }
    Ok(cases)
}

/// `--shard I/N`: this process runs the cases `k` with `k mod N = I`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// `I`, `0 ≤ I < N`.
    pub index: usize,
    /// `N ≥ 1`.
    pub count: usize,
}

impl Shard {
    /// The whole sweep.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Parses `I/N`.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let parsed = text
            .split_once('/')
            .and_then(|(i, n)| Some((i.trim().parse().ok()?, n.trim().parse().ok()?)));
        match parsed {
            Some((index, count)) if count >= 1 && index < count => Ok(Shard { index, count }),
            Some((index, count)) => Err(format!(
                "--shard {text}: I/N needs 0 <= I < N (got I = {index}, N = {count}); \
                 in a Slurm job array, --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT \
                 with --array=0-(N-1)"
            )),
            None => Err(format!("--shard {text}: expected I/N, e.g. 0/4")),
        }
    }

    /// Whether case `k` is this shard's.
    pub fn runs(&self, k: usize) -> bool {
        k % self.count == self.index
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_include_both_ends() {
        assert_eq!(parse_values("1..3").unwrap(), ["1", "2", "3"]);
        assert_eq!(parse_values("1..=3,7").unwrap(), ["1", "2", "3", "7"]);
        assert_eq!(parse_values("-1..1").unwrap(), ["-1", "0", "1"]);
        assert_eq!(parse_values("1..200").unwrap().len(), 200);
        assert_eq!(
            parse_values("0..0.3:0.1").unwrap(),
            ["0.0", "0.1", "0.2", "0.3"]
        );
        assert_eq!(parse_values("0.5,1.0").unwrap(), ["0.5", "1.0"]);
        assert_eq!(parse_values("\"a..b\"").unwrap(), ["\"a..b\""]);
    }

    /// An array's or inline table's commas, and a quoted string's, do not
    /// split: `seabed.slope` and `initial.anchor` can be swept.
    #[test]
    fn arrays_and_tables_are_single_values() {
        assert_eq!(
            parse_values("[0.0, 0.05],[0.02,0.0]").unwrap(),
            ["[0.0, 0.05]", "[0.02,0.0]"]
        );
        assert_eq!(
            parse_values("{ kind = \"jonswap\", hs = 3.0 }, { kind = \"none\" }").unwrap(),
            ["{ kind = \"jonswap\", hs = 3.0 }", "{ kind = \"none\" }"]
        );
        assert_eq!(
            parse_values("[[1, 2], [3]],\"a, b\",'c,d'").unwrap(),
            ["[[1, 2], [3]]", "\"a, b\"", "'c,d'"]
        );
        assert_eq!(parse_values("[0..1]").unwrap(), ["[0..1]"]);
        for open in ["[0.0, 0.05", "0.0]", "\"a, b", "{ a = 1"] {
            assert!(
                parse_values(open).unwrap_err().contains("do not pair up"),
                "{open}"
            );
        }
    }

    #[test]
    fn bad_values_say_why() {
        assert!(parse_values("3..1").unwrap_err().contains("empty"));
        assert!(parse_values("0.5..1").unwrap_err().contains("step"));
        assert!(parse_values("0..1:0").unwrap_err().contains("positive"));
        assert!(parse_values("1,,2").unwrap_err().contains("empty value"));
        assert!(
            parse_values("0..100000000")
                .unwrap_err()
                .contains("more than")
        );
        assert!(parse_set("=1").unwrap_err().contains("dotted key"));
        assert!(
            parse_set("water.current")
                .unwrap_err()
                .contains("KEY=VALUES")
        );
    }

    #[test]
    fn the_product_runs_the_last_key_fastest() {
        let axes = [
            parse_set("a=1..2").unwrap(),
            parse_set("b.c=x,y,z").unwrap(),
        ];
        let cases = product(&axes).unwrap();
        let flat: Vec<String> = cases
            .iter()
            .map(|c| format!("{}{}", c[0].1, c[1].1))
            .collect();
        assert_eq!(flat, ["1x", "1y", "1z", "2x", "2y", "2z"]);
        assert_eq!(cases[4][1], ("b.c".to_string(), "y".to_string()));
    }

    #[test]
    fn shards_partition_the_cases() {
        let shards: Vec<Shard> = (0..3)
            .map(|i| Shard::parse(&format!("{i}/3")).unwrap())
            .collect();
        for k in 0..20 {
            assert_eq!(shards.iter().filter(|s| s.runs(k)).count(), 1);
        }
        assert!(Shard::parse("3/3").is_err());
        assert!(Shard::parse("0/0").is_err());
        assert!(Shard::parse("x").is_err());
    }
}
