//! MODEL.md's table as expressions: every entry of `I`, `C`, `K`, `F`, `G` and the
//! paper drag `T`, over named symbols. Indices are 1-based like the paper's
//! (`0` is `y`, `i` is `θ_i`); rendering and lowering both start from here.

use std::fmt;

/// A coefficient derived from the parameters, computed once in the model's `new`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Coef {
    /// `M + m_c + Σ_k m_k`.
    I00,
    /// `α_i l_i`.
    AlphaL(usize),
    /// `(m_i/3 + μ_i) l_i²`.
    Diag(usize),
    /// `α_max(i,j) l_i l_j`.
    AlphaLL(usize, usize),
    /// `α^w_i g l_i`.
    GravityL(usize),
    /// `γ_i l_i²/4`.
    Drag(usize),
    /// `c_m`.
    Cm,
    /// `k_m`.
    Km,
    /// Joint damper `c_i`.
    C(usize),
    /// Joint spring `k_i`.
    K(usize),
}

/// An expression over the state and the coefficients.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// A parameter-derived coefficient.
    Coef(Coef),
    /// `sin θ_i`.
    Sin(usize),
    /// `cos θ_i`.
    Cos(usize),
    /// `sin(θ_i − θ_j)`, expanded on lowering to `s_i c_j − c_i s_j`.
    SinDiff(usize, usize),
    /// `cos(θ_i − θ_j)`, expanded on lowering to `c_i c_j + s_i s_j`.
    CosDiff(usize, usize),
    /// `θ̇_j²`.
    RateSq(usize),
    /// `θ̇_i |θ̇_i|`.
    RateAbs(usize),
    /// A product.
    Mul(Vec<Expr>),
    /// A sum.
    Add(Vec<Expr>),
    /// A negation.
    Neg(Box<Expr>),
}

impl Expr {
    fn neg(self) -> Expr {
        Expr::Neg(Box::new(self))
    }
}

/// One entry of a term: `name[row][col] = expr`, or `name[row] = expr` for vectors.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Row (0 = `y`).
    pub row: usize,
    /// Column, for matrices.
    pub col: Option<usize>,
    /// The value.
    pub expr: Expr,
}

/// A term of Eq. 9 with its non-zero entries (matrices: upper triangle, symmetric).
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// MODEL.md's letter: `I`, `C`, `K`, `F`, `G`, `T`.
    pub symbol: &'static str,
    /// What it is.
    pub title: &'static str,
    /// Its entries, row by row.
    pub entries: Vec<Entry>,
}

fn entry(row: usize, col: usize, expr: Expr) -> Entry {
    Entry {
        row,
        col: Some(col),
        expr,
    }
}

fn component(row: usize, expr: Expr) -> Entry {
    Entry {
        row,
        col: None,
        expr,
    }
}

/// `I(q)`: MODEL.md's table, upper triangle.
pub fn mass_matrix(n: usize) -> Term {
    let mut entries = vec![entry(0, 0, Expr::Coef(Coef::I00))];
    for i in 1..=n {
        entries.push(entry(
            0,
            i,
            Expr::Mul(vec![Expr::Coef(Coef::AlphaL(i)), Expr::Sin(i)]).neg(),
        ));
    }
    for i in 1..=n {
        entries.push(entry(i, i, Expr::Coef(Coef::Diag(i))));
        for j in i + 1..=n {
            entries.push(entry(
                i,
                j,
                Expr::Mul(vec![Expr::Coef(Coef::AlphaLL(i, j)), Expr::CosDiff(i, j)]),
            ));
        }
    }
    Term {
        symbol: "I",
        title: "inertia matrix I(q)",
        entries,
    }
}

/// The tridiagonal pattern of `C` and `K`.
fn joint_matrix(n: usize, platform: Coef, joint: fn(usize) -> Coef) -> Vec<Entry> {
    let mut entries = vec![entry(0, 0, Expr::Coef(platform))];
    for i in 1..=n {
        let diag = if i < n {
            Expr::Add(vec![Expr::Coef(joint(i)), Expr::Coef(joint(i + 1))])
        } else {
            Expr::Coef(joint(i))
        };
        entries.push(entry(i, i, diag));
        if i < n {
            entries.push(entry(i, i + 1, Expr::Coef(joint(i + 1)).neg()));
        }
    }
    entries
}

/// `C`: platform damper and joint dampers.
pub fn damping(n: usize) -> Term {
    Term {
        symbol: "C",
        title: "damping matrix C",
        entries: joint_matrix(n, Coef::Cm, Coef::C),
    }
}

/// `K`: platform spring and joint springs.
pub fn stiffness(n: usize) -> Term {
    Term {
        symbol: "K",
        title: "stiffness matrix K",
        entries: joint_matrix(n, Coef::Km, Coef::K),
    }
}

/// `F(q, q̇)`: `F_0 = −Σ α_k l_k cos θ_k θ̇_k²`, `F_i = Σ_{j≠i} α_max l_i l_j sin(θ_i − θ_j) θ̇_j²`.
pub fn coriolis(n: usize) -> Term {
    let f0 = Expr::Add(
        (1..=n)
            .map(|k| {
                Expr::Mul(vec![
                    Expr::Coef(Coef::AlphaL(k)),
                    Expr::Cos(k),
                    Expr::RateSq(k),
                ])
            })
            .collect(),
    )
    .neg();
    let mut entries = vec![component(0, f0)];
    for i in 1..=n {
        let terms: Vec<Expr> = (1..=n)
            .filter(|&j| j != i)
            .map(|j| {
                Expr::Mul(vec![
                    Expr::Coef(Coef::AlphaLL(i, j)),
                    Expr::SinDiff(i, j),
                    Expr::RateSq(j),
                ])
            })
            .collect();
        if !terms.is_empty() {
            entries.push(component(i, Expr::Add(terms)));
        }
    }
    Term {
        symbol: "F",
        title: "centrifugal vector F(q, q̇)",
        entries,
    }
}

/// `G(q)`: `G_i = α^w_i g l_i sin θ_i` (`G_0 = 0`).
pub fn gravity(n: usize) -> Term {
    Term {
        symbol: "G",
        title: "gravity vector G(q), wet weights",
        entries: (1..=n)
            .map(|i| {
                component(
                    i,
                    Expr::Mul(vec![Expr::Coef(Coef::GravityL(i)), Expr::Sin(i)]),
                )
            })
            .collect(),
    }
}

/// Paper drag (Eq. 10): `T_i = −γ_i (l_i²/4) θ̇_i |θ̇_i|`.
pub fn drag(n: usize) -> Term {
    Term {
        symbol: "T",
        title: "paper drag T (Eq. 10)",
        entries: (1..=n)
            .map(|i| {
                component(
                    i,
                    Expr::Mul(vec![Expr::Coef(Coef::Drag(i)), Expr::RateAbs(i)]).neg(),
                )
            })
            .collect(),
    }
}

/// Every term of Eq. 9, in MODEL.md's order.
pub fn terms(n: usize) -> Vec<Term> {
    vec![
        mass_matrix(n),
        damping(n),
        stiffness(n),
        coriolis(n),
        gravity(n),
        drag(n),
    ]
}

impl fmt::Display for Coef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Coef::I00 => write!(f, "M + m_c + Σ_k m_k"),
            Coef::AlphaL(i) => write!(f, "α{i}·l{i}"),
            Coef::Diag(i) => write!(f, "(m{i}/3 + μ{i})·l{i}²"),
            Coef::AlphaLL(i, j) => write!(f, "α{}·l{i}·l{j}", i.max(j)),
            Coef::GravityL(i) => write!(f, "α^w{i}·g·l{i}"),
            Coef::Drag(i) => write!(f, "γ{i}·l{i}²/4"),
            Coef::Cm => write!(f, "c_m"),
            Coef::Km => write!(f, "k_m"),
            Coef::C(i) => write!(f, "c{i}"),
            Coef::K(i) => write!(f, "k{i}"),
        }
    }
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Expr::Coef(c) => write!(f, "{c}"),
            Expr::Sin(i) => write!(f, "sin(θ{i})"),
            Expr::Cos(i) => write!(f, "cos(θ{i})"),
            Expr::SinDiff(i, j) => write!(f, "sin(θ{i} − θ{j})"),
            Expr::CosDiff(i, j) => write!(f, "cos(θ{i} − θ{j})"),
            Expr::RateSq(i) => write!(f, "θ̇{i}²"),
            Expr::RateAbs(i) => write!(f, "θ̇{i}·|θ̇{i}|"),
            Expr::Mul(fs) => {
                for (k, x) in fs.iter().enumerate() {
                    if k > 0 {
                        f.write_str("·")?;
                    }
                    match x {
                        Expr::Add(_) => write!(f, "({x})")?,
                        _ => write!(f, "{x}")?,
                    }
                }
                Ok(())
            }
            Expr::Add(ts) => {
                for (k, x) in ts.iter().enumerate() {
                    match (k, x) {
                        (0, _) => write!(f, "{x}")?,
                        (_, Expr::Neg(inner)) => write!(f, " − {inner}")?,
                        _ => write!(f, " + {x}")?,
                    }
                }
                Ok(())
            }
            Expr::Neg(x) => match **x {
                Expr::Add(_) => write!(f, "−({x})"),
                _ => write!(f, "−{x}"),
            },
        }
    }
}

/// The equations entry by entry in MODEL.md's notation, for review and snapshots.
pub fn render_equations(spec: &crate::ModelSpec) -> String {
    use std::fmt::Write;
    let n = spec.links;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# {}: {} links, {} end, {} degrees of freedom q = [y, θ1..θ{n}]",
        spec.name,
        n,
        spec.end.name(),
        n + 1
    );
    let _ = writeln!(out, "# I(q) q̈ + C q̇ + K q + F(q, q̇) + G(q) = T");
    let _ = writeln!(
        out,
        "# μk = m_c + Σ_(j>k) mj,  αk = mk/2 + μk,  α^w: the same with wet masses"
    );
    match spec.end {
        crate::EndKind::Free => {
            let _ = writeln!(out, "# free end: terminal mass m_c at node P{n}");
        }
        crate::EndKind::Fixed => {
            let _ = writeln!(
                out,
                "# fixed end: node P{n} held at the ground by a terminal mass m_c ≫ Σm with w_c = 0"
            );
        }
    }
    for term in terms(n) {
        let _ = writeln!(out, "\n## {}", term.title);
        for e in &term.entries {
            let _ = match e.col {
                Some(c) => writeln!(out, "{}[{}][{c}] = {}", term.symbol, e.row, e.expr),
                None => writeln!(out, "{}[{}] = {}", term.symbol, e.row, e.expr),
            };
        }
    }
    let _ = writeln!(
        out,
        "\nT[0] = F_wave(t). I, C and K are symmetric: only the upper triangle is listed. Every entry not listed is 0."
    );
    out
}
