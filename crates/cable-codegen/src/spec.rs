//! What to generate: parsed from `cable_model!(n = 60, end = fixed, name = MyCable)`
//! with every token's span kept, then validated as a separate step.

use proc_macro2::{Span, TokenStream};
use syn::parse::{Parse, ParseStream, Parser};
use syn::punctuated::Punctuated;
use syn::{Expr, Ident, Lit, Token};

/// Largest `n` the generator accepts with the dense terms unrolled.
///
/// The dense terms (`I(q)`, `F(q, q̇)`) have O(n²) entries, so the emitted source
/// and rustc's time grow quadratically; past this size a build takes minutes.
pub const MAX_LINKS: usize = 400;

/// Largest `n` with `dense = false`: the emitted code is then O(n), but the
/// model still keeps the `n × n` table `α_max(i,j) l_i l_j` (32 MB at this size).
pub const MAX_LINKS_FAST: usize = 2000;

/// Past this many links the O(n) recursion is emitted as a loop over blocks
/// (see [`Unroll::Auto`]). Measured (BENCHMARKS.md, `--bench layouts`): at 80
/// links writing every link out is level with blocks, at 96 10–20 % slower.
pub const FULL_UNROLL_MAX: usize = 80;

/// Links per block of the recursion's loop by default.
pub const BLOCK_LINKS: usize = 16;

/// [`FULL_UNROLL_MAX`] for 3D models.
pub const FULL_UNROLL_MAX_3D: usize = 16;

/// [`BLOCK_LINKS`] for 3D models.
pub const BLOCK_LINKS_3D: usize = 4;

/// How the O(n) recursion of `accelerations` is laid out.
///
/// Written out link by link it is straight-line code of about 0.8 KB per link:
/// up to about 80 links that fits a 64 KB instruction cache and beats a loop,
/// but past it every call streams the code from L2 and the time per link grows.
/// A loop over blocks of links, each block written out, keeps the per-link
/// work the same (the same operations in the same order: bit-identical
/// results) in code of constant size.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Unroll {
    /// Link by link up to [`FULL_UNROLL_MAX`] links, else blocks of [`BLOCK_LINKS`].
    Auto,
    /// Every link's statements written out.
    Full,
    /// A loop over blocks of this many links, each block written out.
    Blocks(usize),
}

/// How the far end is held; mirrors `cable_runtime::End`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EndKind {
    /// A free terminal mass.
    Free,
    /// Held at the ground by a heavy terminal mass.
    Fixed,
}

impl EndKind {
    /// The lower-case name, as in macro arguments and the CLI.
    pub fn name(self) -> &'static str {
        match self {
            EndKind::Free => "free",
            EndKind::Fixed => "fixed",
        }
    }
}

/// A model to generate.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelSpec {
    /// Number of links `n`.
    pub links: usize,
    /// End kind.
    pub end: EndKind,
    /// Name of the generated struct.
    pub name: String,
    /// Unroll the O(n²) terms `I(q)` and `F(q, q̇)` too (the default). Without
    /// them the model takes those two from `DynamicCable`'s loops, and its
    /// source and compile time grow only linearly with `n`.
    pub dense: bool,
    /// Ocean physics beyond the paper: the links' added mass in `I(q)`, `F` and
    /// the recursion, and the drag law chosen at run time (Morison drag in a
    /// current, or the paper's). Without it (the default) the model is the
    /// paper's literal one and refuses parameters that need more.
    pub ocean: bool,
    /// The seabed's contact forces (docs/model3d.md, "Seabed") in the
    /// recursion, as generalised forces from one O(n) sweep; the model then
    /// takes the drag law at run time too. Given no seabed it runs without
    /// contact; without it (the default) the model refuses a seabed.
    pub seabed: bool,
    /// How the recursion is unrolled.
    pub unroll: Unroll,
    /// 2 for the planar model (docs/model.md), 3 for the cable in space
    /// (docs/model3d.md). A 3D model takes either end and every term at run
    /// time, so `end`, `dense` and `ocean` are planar-only.
    pub dimensions: u8,
}

impl ModelSpec {
    /// A spec with the default name `Cable<n>`, validated.
    pub fn new(links: usize, end: EndKind) -> Result<Self, String> {
        Self::with_dense(links, end, true)
    }

    /// A spec with the dense terms unrolled or not, validated.
    pub fn with_dense(links: usize, end: EndKind, dense: bool) -> Result<Self, String> {
        check_links(links, dense)?;
        Ok(ModelSpec {
            links,
            end,
            name: format!("Cable{links}"),
            dense,
            ocean: false,
            seabed: false,
            unroll: Unroll::Auto,
            dimensions: 2,
        })
    }

    /// A 3D model of `links` links (docs/model3d.md), named `Space<n>`.
    pub fn spatial(links: usize) -> Result<Self, String> {
        check_links(links, false)?;
        Ok(ModelSpec {
            name: format!("Space{links}"),
            dense: false,
            dimensions: 3,
            ..Self::new(1, EndKind::Free)?
        }
        .with_links(links))
    }

    fn with_links(mut self, links: usize) -> Self {
        self.links = links;
        self
    }

    /// The same spec with ocean physics on or off.
    pub fn with_ocean(mut self, ocean: bool) -> Self {
        self.ocean = ocean;
        self
    }

    /// The same spec with the seabed's contact on or off.
    pub fn with_seabed(mut self, seabed: bool) -> Self {
        self.seabed = seabed;
        self
    }

    /// Parses and validates macro arguments, reporting every bad argument at its
    /// own token, all at once.
    pub fn parse(args: TokenStream) -> Result<Self, syn::Error> {
        let parsed = Punctuated::<Arg, Token![,]>::parse_terminated.parse2(args)?;
        validate(parsed.into_iter().collect())
    }

    /// The same spec with the recursion laid out as `unroll` says.
    pub fn with_unroll(mut self, unroll: Unroll) -> Self {
        self.unroll = unroll;
        self
    }

    /// Links per block of the recursion's loop, or `None` for no loop.
    pub fn recursion_block(&self) -> Option<usize> {
        match self.unroll {
            // A 3D link's steps are about twice the planar code: written out
            // at 80 links it ran 8.3 µs against 6.0 in blocks of 4 (which
            // are level with blocks of 1 and with DynamicCable3's loop).
            Unroll::Auto if self.dimensions == 3 && self.links > FULL_UNROLL_MAX_3D => {
                Some(BLOCK_LINKS_3D)
            }
            Unroll::Auto if self.links > FULL_UNROLL_MAX => Some(BLOCK_LINKS),
            Unroll::Auto | Unroll::Full => None,
            Unroll::Blocks(b) => Some(b),
        }
    }

    /// Dof, `n + 1`.
    pub fn dof(&self) -> usize {
        self.links + 1
    }
}

fn check_links(n: usize, dense: bool) -> Result<(), String> {
    if n == 0 {
        Err("`n` must be at least 1: a cable has one link or more".into())
    } else if dense && n > MAX_LINKS {
        Err(over_max(n, true))
    } else if n > MAX_LINKS_FAST {
        Err(over_max(n, false))
    } else {
        Ok(())
    }
}

fn over_max(n: impl std::fmt::Display, dense: bool) -> String {
    if dense {
        format!(
            "`n = {n}` is over the supported maximum of {MAX_LINKS}: the generated mass matrix \
             has (n+1)² entries, so source size and compile time grow quadratically; add \
             `dense = false` (up to {MAX_LINKS_FAST} links) or use \
             `cable_runtime::DynamicCable` for larger cables"
        )
    } else {
        format!(
            "`n = {n}` is over the supported maximum of {MAX_LINKS_FAST} with `dense = false`: \
             the model keeps an n × n coefficient table; use `cable_runtime::DynamicCable`"
        )
    }
}

/// One `key = value` argument, kept as tokens until validation.
struct Arg {
    key: Ident,
    value: Expr,
}

impl Parse for Arg {
    fn parse(input: ParseStream<'_>) -> syn::Result<Self> {
        let key: Ident = input.parse()?;
        input.parse::<Token![=]>()?;
        let value: Expr = input.parse()?;
        Ok(Arg { key, value })
    }
}

/// Collects several errors into one, like serde_derive's `Ctxt`.
#[derive(Default)]
struct Errors(Option<syn::Error>);

impl Errors {
    fn push(&mut self, e: syn::Error) {
        match &mut self.0 {
            Some(all) => all.combine(e),
            None => self.0 = Some(e),
        }
    }
    /// The value, or `None` with its error kept.
    fn keep<T>(&mut self, r: Result<T, syn::Error>) -> Option<T> {
        r.map_err(|e| self.push(e)).ok()
    }
}

/// One argument's state: not given, given and valid, or given and bad
/// (its error already recorded).
enum Slot<T> {
    Absent,
    Given(Option<T>),
}

impl<T> Slot<T> {
    /// Records `arg`'s value, or a duplicate-argument error at its key.
    fn set(
        &mut self,
        arg: &Arg,
        errors: &mut Errors,
        check: impl FnOnce(&Expr) -> Result<T, syn::Error>,
    ) {
        match self {
            Slot::Given(_) => errors.push(syn::Error::new(
                arg.key.span(),
                format!(
                    "duplicate argument `{}`: each argument may be given only once",
                    arg.key
                ),
            )),
            Slot::Absent => *self = Slot::Given(errors.keep(check(&arg.value))),
        }
    }
}

/// Checks every argument, in source order, so that all errors are reported
/// together, each at its own token.
fn validate(args: Vec<Arg>) -> Result<ModelSpec, syn::Error> {
    let mut errors = Errors::default();
    let mut n = Slot::Absent;
    let mut end = Slot::Absent;
    let mut name = Slot::Absent;
    let mut dense = Slot::Absent;
    let mut ocean = Slot::Absent;
    let mut seabed = Slot::Absent;
    let mut unroll = Slot::Absent;
    let mut dimensions = Slot::Absent;
    for arg in &args {
        match arg.key.to_string().as_str() {
            "n" => n.set(arg, &mut errors, links_value),
            "end" => end.set(arg, &mut errors, end_value),
            "name" => name.set(arg, &mut errors, name_value),
            "dense" => dense.set(arg, &mut errors, dense_value),
            "ocean" => ocean.set(arg, &mut errors, ocean_value),
            "seabed" => seabed.set(arg, &mut errors, seabed_value),
            "unroll" => unroll.set(arg, &mut errors, unroll_value),
            "dimensions" => dimensions.set(arg, &mut errors, dimensions_value),
            other => errors.push(unknown_key(&arg.key, other)),
        }
    }
    let links = match n {
        Slot::Absent => {
            errors.push(syn::Error::new(
                Span::call_site(),
                "missing argument `n`, the number of links: add e.g. `n = 60`",
            ));
            None
        }
        Slot::Given(links) => links,
    };
    let dimensions = match dimensions {
        Slot::Absent => Some(2),
        Slot::Given(d) => d,
    };
    if dimensions == Some(3) {
        // What only the planar generator varies: a 3D model takes both ends
        // and every term at run time, and has no dense terms.
        for arg in &args {
            let key = arg.key.to_string();
            if matches!(key.as_str(), "end" | "dense" | "ocean" | "seabed") {
                errors.push(syn::Error::new(
                    arg.key.span(),
                    format!(
                        "`{key}` applies to planar models only: a `dimensions = 3` model takes \
                         either end and every term (drag law, current, added mass, seabed) at \
                         run time; remove `{key}`"
                    ),
                ));
            }
        }
    }
    let dense = match dense {
        Slot::Absent => Some(dimensions != Some(3)),
        Slot::Given(dense) => dense,
    };
    // The maximum depends on `dense`, so it is checked once both are known.
    let links = match (links, dense) {
        (Some((n, span)), Some(dense)) => match check_links(n, dense) {
            Ok(()) => Some(n),
            Err(msg) => {
                errors.push(syn::Error::new(span, msg));
                None
            }
        },
        (links, _) => links.map(|(n, _)| n),
    };
    let end = match end {
        Slot::Absent => Some(EndKind::Free),
        Slot::Given(end) => end,
    };
    let name = match name {
        Slot::Absent if dimensions == Some(3) => links.map(|n| format!("Space{n}")),
        Slot::Absent => links.map(|n| format!("Cable{n}")),
        Slot::Given(name) => name,
    };
    let ocean = match ocean {
        Slot::Absent => Some(false),
        Slot::Given(ocean) => ocean,
    };
    let seabed = match seabed {
        Slot::Absent => Some(false),
        Slot::Given(seabed) => seabed,
    };
    let unroll = match unroll {
        Slot::Absent => Some(Unroll::Auto),
        Slot::Given(unroll) => unroll,
    };
    match (
        errors.0, links, end, name, dense, ocean, seabed, unroll, dimensions,
    ) {
        (Some(e), ..) => Err(e),
        (
            None,
            Some(links),
            Some(end),
            Some(name),
            Some(dense),
            Some(ocean),
            Some(seabed),
            Some(unroll),
            Some(dimensions),
        ) => Ok(ModelSpec {
            links,
            end,
            name,
            dense,
            ocean,
            seabed,
            unroll,
            dimensions,
        }),
        // Unreachable: every `None` above has recorded an error.
        _ => Err(syn::Error::new(
            Span::call_site(),
            "invalid `cable_model!` arguments",
        )),
    }
}

fn unknown_key(key: &Ident, other: &str) -> syn::Error {
    let hint = match other {
        "links" | "len" | "length" | "num_links" | "segments" => {
            "; the number of links is `n`, e.g. `n = 60`"
        }
        "fixed" | "free" => "; the end kind is `end`, e.g. `end = fixed`",
        "added_mass" | "morison" | "current" | "hydro" => {
            "; added mass and Morison drag come with `ocean = true`"
        }
        "bed" | "bottom" | "contact" | "ground" => {
            "; the seabed's contact comes with `seabed = true`"
        }
        "dim" | "dims" | "dimension" | "space" | "three_d" => "; a 3D model is `dimensions = 3`",
        _ => "",
    };
    syn::Error::new(
        key.span(),
        format!(
            "unknown argument `{other}`: expected `n`, `end`, `name`, `dense`, `ocean`, \
             `seabed`, `unroll` or `dimensions`{hint}"
        ),
    )
}

/// `n`: a positive integer literal (its maximum is checked with `dense`).
fn links_value(value: &Expr) -> Result<(usize, Span), syn::Error> {
    let negative = |span| {
        syn::Error::new_spanned(
            span,
            "`n` must be a positive integer: a cable has one link or more",
        )
    };
    match value {
        Expr::Lit(lit) => match &lit.lit {
            Lit::Int(int) => {
                let n: usize = int.base10_parse().map_err(|_| {
                    syn::Error::new(int.span(), over_max(int.base10_digits(), true))
                })?;
                if n == 0 {
                    return Err(syn::Error::new(
                        int.span(),
                        "`n` must be at least 1: a cable has one link or more",
                    ));
                }
                Ok((n, int.span()))
            }
            _ => Err(syn::Error::new_spanned(
                value,
                "`n` must be an integer literal, the number of links, e.g. `n = 60`",
            )),
        },
        Expr::Unary(u) if matches!(u.op, syn::UnOp::Neg(_)) => Err(negative(value)),
        _ => Err(syn::Error::new_spanned(
            value,
            "`n` must be an integer literal, the number of links, e.g. `n = 60`",
        )),
    }
}

fn end_value(value: &Expr) -> Result<EndKind, syn::Error> {
    let err = || {
        syn::Error::new_spanned(
            value,
            "`end` must be `free` (a terminal mass) or `fixed` (anchored to the ground)",
        )
    };
    match value {
        Expr::Path(p) => match p.path.get_ident().map(|i| i.to_string()).as_deref() {
            Some("free") => Ok(EndKind::Free),
            Some("fixed") => Ok(EndKind::Fixed),
            _ => Err(err()),
        },
        _ => Err(err()),
    }
}

/// A boolean literal, or `message` at the value.
fn bool_value(value: &Expr, message: &str) -> Result<bool, syn::Error> {
    match value {
        Expr::Lit(syn::ExprLit {
            lit: Lit::Bool(b), ..
        }) => Ok(b.value),
        _ => Err(syn::Error::new_spanned(value, message)),
    }
}

fn dense_value(value: &Expr) -> Result<bool, syn::Error> {
    bool_value(
        value,
        "`dense` must be `true` (unroll I(q) and F too, the default) or `false` \
         (unroll only the O(n) parts, for large n)",
    )
}

fn ocean_value(value: &Expr) -> Result<bool, syn::Error> {
    bool_value(
        value,
        "`ocean` must be `true` (added mass, Morison drag and current) or `false` \
         (the paper's literal model, the default)",
    )
}

fn seabed_value(value: &Expr) -> Result<bool, syn::Error> {
    bool_value(
        value,
        "`seabed` must be `true` (the seabed's contact and friction, given at run time) or \
         `false` (no seabed, the default)",
    )
}

fn dimensions_value(value: &Expr) -> Result<u8, syn::Error> {
    match value {
        Expr::Lit(syn::ExprLit {
            lit: Lit::Int(i), ..
        }) => match i.base10_parse::<u8>() {
            Ok(d @ (2 | 3)) => Ok(d),
            _ => Err(syn::Error::new(
                i.span(),
                format!("`dimensions` must be 2 or 3, got {}", i.base10_digits()),
            )),
        },
        other => Err(syn::Error::new_spanned(
            other,
            "`dimensions` must be 2 (the planar model) or 3 (the cable in space)",
        )),
    }
}

/// `unroll`: `full`, or a positive integer, the links per block of the loop.
fn unroll_value(value: &Expr) -> Result<Unroll, syn::Error> {
    let err = || {
        syn::Error::new_spanned(
            value,
            format!(
                "`unroll` must be `full` (every link written out) or the links per block of \
                 the recursion's loop, a positive integer such as `unroll = {BLOCK_LINKS}`; \
                 without it the recursion is unrolled fully up to {FULL_UNROLL_MAX} links \
                 and in blocks of {BLOCK_LINKS} above"
            ),
        )
    };
    match value {
        Expr::Path(p) if p.path.is_ident("full") => Ok(Unroll::Full),
        Expr::Lit(syn::ExprLit {
            lit: Lit::Int(int), ..
        }) => match int.base10_parse::<usize>() {
            Ok(b) if b >= 1 => Ok(Unroll::Blocks(b)),
            _ => Err(err()),
        },
        _ => Err(err()),
    }
}

fn name_value(value: &Expr) -> Result<String, syn::Error> {
    match value {
        Expr::Path(p) if p.path.get_ident().is_some() => Ok(p
            .path
            .get_ident()
            .map(|i| i.to_string())
            .unwrap_or_default()),
        _ => Err(syn::Error::new_spanned(
            value,
            "`name` must be a type name, e.g. `name = MyCable`",
        )),
    }
}

/// The type name bad arguments were meant to produce, if it can be told:
/// an explicit `name = X`, else `Cable<n>` for an integer `n`.
pub(crate) fn name_hint(args: TokenStream) -> Option<String> {
    let args = Punctuated::<Arg, Token![,]>::parse_terminated
        .parse2(args)
        .ok()?;
    let value = |key: &str| args.iter().find(|a| a.key == key).map(|a| &a.value);
    if let Some(name) = value("name") {
        return name_value(name).ok();
    }
    match value("n") {
        Some(Expr::Lit(syn::ExprLit {
            lit: Lit::Int(int), ..
        })) => int.base10_parse::<u64>().ok().map(|n| format!("Cable{n}")),
        _ => None,
    }
}
