//! docs/model.md's table as expressions: every entry of `I`, `C`, `K`, `F`, `G` and the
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
    /// `½`.
    Half,
    /// `l_i`.
    L(usize),
    /// `m^a_i`, the added mass of link `i`.
    Added(usize),
    /// `B_k = Σ_{i≥k} m^a_i`.
    AddedFrom(usize),
    /// `I_00 + B_1/2`: the constant part of `I_00` with added mass.
    AddedI00,
    /// `(A_k/2 + m^a_k/3) l_k²` with `A_k = B_{k+1}`: the constant part of the
    /// added mass in `I_kk`.
    AddedDiag(usize),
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
    /// `cos 2θ_i = c_i² − s_i²`.
    Cos2(usize),
    /// `sin 2θ_i = 2 s_i c_i`.
    Sin2(usize),
    /// `cos(θ_i + θ_j) = c_i c_j − s_i s_j`.
    CosSum(usize, usize),
    /// `sin(θ_i + θ_j) = s_i c_j + c_i s_j`.
    SinSum(usize, usize),
    /// `P_k = Σ_{k<i≤n} m^a_i cos 2θ_i`, built as a chain from the tip.
    SuffixCos2 {
        /// `k`, below `n`.
        k: usize,
        /// `n`.
        n: usize,
    },
    /// `R_k = Σ_{k<i≤n} m^a_i sin 2θ_i`.
    SuffixSin2 {
        /// `k`, below `n`.
        k: usize,
        /// `n`.
        n: usize,
    },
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
    /// docs/model.md's letter: `I`, `C`, `K`, `F`, `G`, `T`.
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

/// `I(q)`: docs/model.md's table, upper triangle; with `ocean`, plus the links'
/// added mass `Σ_i m^a_i J_i J_iᵀ + diag(m^a_i l_i²/12)` (`J_i` the Jacobian of
/// `v_Gi·n_i`), summed in closed form through `B_k`, `P_k` and `R_k` so that each
/// entry stays O(1). The terminal's isotropic added mass is inside `m_c`.
pub fn mass_matrix(n: usize, ocean: bool) -> Term {
    let c = |c: Coef| Expr::Coef(c);
    let half = || c(Coef::Half);
    // P_k and R_k vanish at the tip.
    let p = |k: usize| (k < n).then_some(Expr::SuffixCos2 { k, n });
    let r = |k: usize| (k < n).then_some(Expr::SuffixSin2 { k, n });
    let i00 = if ocean {
        Expr::Add(vec![
            c(Coef::AddedI00),
            Expr::Mul(vec![half(), Expr::SuffixCos2 { k: 0, n }]).neg(),
        ])
    } else {
        c(Coef::I00)
    };
    let mut entries = vec![entry(0, 0, i00)];
    for i in 1..=n {
        let paper = Expr::Mul(vec![c(Coef::AlphaL(i)), Expr::Sin(i)]).neg();
        let e = if ocean {
            let mut inner = vec![Expr::Mul(vec![c(Coef::AddedFrom(i)), Expr::Sin(i)])];
            if let (Some(p), Some(r)) = (p(i), r(i)) {
                inner.push(Expr::Mul(vec![r, Expr::Cos(i)]));
                inner.push(Expr::Mul(vec![p, Expr::Sin(i)]).neg());
            }
            let added = Expr::Mul(vec![half(), c(Coef::L(i)), Expr::Add(inner)]).neg();
            Expr::Add(vec![paper, added])
        } else {
            paper
        };
        entries.push(entry(0, i, e));
    }
    for i in 1..=n {
        let diag = if ocean {
            let mut terms = vec![c(Coef::Diag(i)), c(Coef::AddedDiag(i))];
            if let (Some(p), Some(r)) = (p(i), r(i)) {
                terms.push(Expr::Mul(vec![
                    half(),
                    c(Coef::L(i)),
                    c(Coef::L(i)),
                    Expr::Add(vec![
                        Expr::Mul(vec![p, Expr::Cos2(i)]),
                        Expr::Mul(vec![r, Expr::Sin2(i)]),
                    ]),
                ]));
            }
            Expr::Add(terms)
        } else {
            c(Coef::Diag(i))
        };
        entries.push(entry(i, i, diag));
        for j in i + 1..=n {
            let paper = Expr::Mul(vec![c(Coef::AlphaLL(i, j)), Expr::CosDiff(i, j)]);
            let e = if ocean {
                let mut inner = vec![Expr::Mul(vec![c(Coef::AddedFrom(j)), Expr::CosDiff(i, j)])];
                if let (Some(p), Some(r)) = (p(j), r(j)) {
                    inner.push(Expr::Mul(vec![p, Expr::CosSum(i, j)]));
                    inner.push(Expr::Mul(vec![r, Expr::SinSum(i, j)]));
                }
                let added = Expr::Mul(vec![half(), c(Coef::L(i)), c(Coef::L(j)), Expr::Add(inner)]);
                Expr::Add(vec![paper, added])
            } else {
                paper
            };
            entries.push(entry(i, j, e));
        }
    }
    Term {
        symbol: "I",
        title: if ocean {
            "inertia matrix I(q), with added mass"
        } else {
            "inertia matrix I(q)"
        },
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

/// Every term of Eq. 9, in docs/model.md's order.
pub fn terms(n: usize, ocean: bool) -> Vec<Term> {
    vec![
        mass_matrix(n, ocean),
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
            Coef::Half => write!(f, "½"),
            Coef::L(i) => write!(f, "l{i}"),
            Coef::Added(i) => write!(f, "m^a{i}"),
            Coef::AddedFrom(i) => write!(f, "B{i}"),
            Coef::AddedI00 => write!(f, "(M + m_c + Σ_k mk + B1/2)"),
            Coef::AddedDiag(i) => write!(f, "(B{}/2 + m^a{i}/3)·l{i}²", i + 1),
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
            Expr::Cos2(i) => write!(f, "cos(2θ{i})"),
            Expr::Sin2(i) => write!(f, "sin(2θ{i})"),
            Expr::CosSum(i, j) => write!(f, "cos(θ{i} + θ{j})"),
            Expr::SinSum(i, j) => write!(f, "sin(θ{i} + θ{j})"),
            Expr::SuffixCos2 { k, .. } => write!(f, "P{k}"),
            Expr::SuffixSin2 { k, .. } => write!(f, "R{k}"),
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

/// The equations entry by entry in docs/model.md's notation, for review and snapshots.
pub fn render_equations(spec: &crate::ModelSpec) -> String {
    use std::fmt::Write;
    if spec.dimensions == 3 {
        return crate::symbolic3::render_equations(spec);
    }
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
    if spec.ocean {
        let _ = writeln!(
            out,
            "# ocean: m^a_i added mass of link i (normal to it), m_c includes the terminal's; \
             Bk = Σ_(i≥k) m^a_i, Pk = Σ_(i>k) m^a_i·cos(2θi), Rk = Σ_(i>k) m^a_i·sin(2θi)"
        );
    }
    for term in terms(n, spec.ocean) {
        let _ = writeln!(out, "\n## {}", term.title);
        for e in &term.entries {
            let _ = match e.col {
                Some(c) => writeln!(out, "{}[{}][{c}] = {}", term.symbol, e.row, e.expr),
                None => writeln!(out, "{}[{}] = {}", term.symbol, e.row, e.expr),
            };
        }
    }
    if spec.ocean {
        let _ = writeln!(
            out,
            "\nF += F^a(q, q̇), the added mass's velocity terms, O(n) (cable_runtime::physics::hydro): \
             with v_Gi the centre's velocity, n_i = (cos θi, −sin θi), e_i = (sin θi, cos θi), \
             vn = v_Gi·n_i, vt = v_Gi·e_i, c_Gi the centre's centripetal acceleration, \
             g_i = m^a_i·((c_Gi·n_i − θ̇i·vt)·n_i − θ̇i·vn·e_i), \
             F^a[0] = Σ_i g_i,D and F^a[k] = lk·n_k·(g_k/2 + Σ_(i>k) g_i) + m^a_k·vn_k·vt_k."
        );
        let _ = writeln!(
            out,
            "T is the drag chosen at run time: the paper's above, or Morison drag at each link \
             centre on its velocity relative to the current, normal ½·ρw·C_dn·d·l·|vn|·vn and \
             tangential ½·ρw·C_dt·π·d·l·|vt|·vt, mapped by virtual work."
        );
    }
    if spec.seabed {
        let _ = writeln!(
            out,
            "\nT += T^b(q, q̇), the seabed's contact and friction at nodes P1..P{n} when the \
             parameters have a seabed, O(n) (cable_runtime::physics::contact): with F_j the \
             force on node P_j in (x, D) and n_k = (cos θk, −sin θk), \
             T^b[0] = Σ_j F_j,D and T^b[k] = lk·n_k·Σ_(j≥k) F_j."
        );
    }
    let _ = writeln!(
        out,
        "\nT[0] = F_wave(t). I, C and K are symmetric: only the upper triangle is listed. Every entry not listed is 0."
    );
    out
}
