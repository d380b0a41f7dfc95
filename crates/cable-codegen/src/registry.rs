//! The one list of models the workspace generates ahead of time, and the
//! files made from it: the checked-in models and their `mod.rs` in
//! `cable-runtime`, and the CLI's compiled-in models with their dispatch.
//!
//! `cargo xtask gen --all` writes these files, `--all --check` and a test
//! fail when one is stale. Everything that lists models reads [`MODELS`].

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use crate::{EndKind, ModelSpec, generate_file, render_file};

/// Where a registered model is compiled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Home {
    /// A file in `crates/cable-runtime/src/generated/`, written by the xtask,
    /// so that the runtime's users have it without the generator.
    CheckedIn,
    /// A `cable_model!` call compiled into the `cable` binary.
    Cli,
}

/// A model generated ahead of time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Registered {
    /// The type's name.
    pub name: &'static str,
    /// Number of links `n`.
    pub links: usize,
    /// How the far end is held.
    pub end: EndKind,
    /// The dense terms unrolled too ([`ModelSpec::dense`]).
    pub dense: bool,
    /// Ocean physics ([`ModelSpec::ocean`]).
    pub ocean: bool,
    /// The seabed's contact ([`ModelSpec::seabed`]).
    pub seabed: bool,
    /// Where it is compiled.
    pub home: Home,
    /// 2, or 3 for the cable in space (either end, every term at run time).
    pub dimensions: u8,
}

const fn model(name: &'static str, links: usize, end: EndKind, home: Home) -> Registered {
    Registered {
        name,
        links,
        end,
        dense: matches!(home, Home::CheckedIn),
        ocean: false,
        seabed: false,
        home,
        dimensions: 2,
    }
}

const fn space(name: &'static str, links: usize, home: Home) -> Registered {
    Registered {
        dense: false,
        dimensions: 3,
        ..model(name, links, EndKind::Free, home)
    }
}

const fn ocean(name: &'static str, links: usize) -> Registered {
    Registered {
        ocean: true,
        ..model(name, links, EndKind::Free, Home::Cli)
    }
}

const fn seabed(name: &'static str, links: usize, end: EndKind) -> Registered {
    Registered {
        seabed: true,
        ..model(name, links, end, Home::Cli)
    }
}

use EndKind::{Fixed, Free};
use Home::{CheckedIn, Cli};

/// Every model generated ahead of time. The checked-in ones are the paper's
/// two runs with every term unrolled; the CLI's are common sizes with only
/// their O(n) parts unrolled (`dense = false`, about a second of rustc each).
pub const MODELS: &[Registered] = &[
    model("Cable60", 60, Free, CheckedIn),
    model("Cable80", 80, Fixed, CheckedIn),
    model("Free10", 10, Free, Cli),
    model("Free20", 20, Free, Cli),
    model("Free40", 40, Free, Cli),
    model("Free80", 80, Free, Cli),
    model("Free100", 100, Free, Cli),
    model("Free160", 160, Free, Cli),
    model("Free320", 320, Free, Cli),
    model("Fixed20", 20, Fixed, Cli),
    model("Fixed40", 40, Fixed, Cli),
    model("Fixed60", 60, Fixed, Cli),
    model("Fixed100", 100, Fixed, Cli),
    model("Fixed160", 160, Fixed, Cli),
    model("Fixed320", 320, Fixed, Cli),
    ocean("OceanFree50", 50),
    ocean("OceanFree100", 100),
    seabed("SeabedFixed60", 60, Fixed),
    space("Space80", 80, CheckedIn),
    space("Space10", 10, Cli),
    space("Space20", 20, Cli),
    space("Space40", 40, Cli),
    space("Space50", 50, Cli),
    space("Space60", 60, Cli),
    space("Space100", 100, Cli),
    space("Space160", 160, Cli),
    space("Space320", 320, Cli),
];

impl Registered {
    /// The spec the generator takes.
    pub fn spec(&self) -> ModelSpec {
        if self.dimensions == 3 {
            let mut spec = ModelSpec::spatial(self.links)
                .expect("registered models are within the generator's limits");
            spec.name = self.name.to_string();
            return spec;
        }
        let mut spec = ModelSpec::with_dense(self.links, self.end, self.dense)
            .expect("registered models are within the generator's limits")
            .with_ocean(self.ocean)
            .with_seabed(self.seabed);
        spec.name = self.name.to_string();
        spec
    }

    /// The checked-in file's path from the workspace root.
    pub fn checked_in_path(&self) -> String {
        let spec = self.spec();
        format!("{GENERATED_DIR}/{}", file_name(&spec))
    }

    /// The `cable_model!` call that compiles it.
    fn macro_call(&self) -> TokenStream {
        let n = proc_macro2::Literal::usize_unsuffixed(self.links);
        let name = Ident::new(self.name, Span::call_site());
        let end = (self.end == Fixed).then(|| quote! { end = fixed, });
        let dense = (!self.dense).then(|| quote! { dense = false, });
        let ocean = self.ocean.then(|| quote! { ocean = true, });
        let seabed = self.seabed.then(|| quote! { seabed = true, });
        if self.dimensions == 3 {
            return quote! { cable_model!(n = #n, dimensions = 3, name = #name); };
        }
        quote! { cable_model!(n = #n, #end #dense #ocean #seabed name = #name); }
    }
}

/// Where the checked-in models live, from the workspace root.
pub const GENERATED_DIR: &str = "crates/cable-runtime/src/generated";

/// The CLI's list of compiled-in models, from the workspace root.
pub const CLI_MODELS: &str = "crates/cable-models/src/compiled.rs";

/// A checked-in model's file name: `cable<n>_<end>[_ocean][_seabed].rs`.
pub fn file_name(spec: &ModelSpec) -> String {
    if spec.dimensions == 3 {
        return format!("space{}.rs", spec.links);
    }
    format!(
        "cable{}_{}{}{}.rs",
        spec.links,
        spec.end.name(),
        if spec.ocean { "_ocean" } else { "" },
        if spec.seabed { "_seabed" } else { "" }
    )
}

/// A file the registry makes: its path from the workspace root, the text it
/// must hold, and the command that writes it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GeneratedFile {
    /// Path from the workspace root.
    pub path: String,
    /// The whole text.
    pub text: String,
    /// The command that regenerates it.
    pub command: String,
}

/// Every file made from [`MODELS`]: each checked-in model, the `mod.rs` that
/// lists them, and the CLI's compiled-in models.
pub fn files() -> Result<Vec<GeneratedFile>, syn::Error> {
    let mut out = Vec::new();
    for m in MODELS.iter().filter(|m| m.home == CheckedIn) {
        let spec = m.spec();
        out.push(GeneratedFile {
            path: m.checked_in_path(),
            text: generate_file(&spec)?,
            command: crate::gen_command(&spec),
        });
    }
    out.push(GeneratedFile {
        path: format!("{GENERATED_DIR}/mod.rs"),
        text: generated_mod()?,
        command: ALL.into(),
    });
    out.push(GeneratedFile {
        path: CLI_MODELS.into(),
        text: cli_models()?,
        command: ALL.into(),
    });
    Ok(out)
}

const ALL: &str = "cargo xtask gen --all";

fn header(what: &str) -> String {
    format!("// @generated by `{ALL}` from cable-codegen's registry, do not edit.\n//! {what}\n")
}

/// `generated/mod.rs`: one module per checked-in model, its type re-exported.
fn generated_mod() -> Result<String, syn::Error> {
    let mut items = TokenStream::new();
    for m in MODELS.iter().filter(|m| m.home == CheckedIn) {
        let module = Ident::new(
            file_name(&m.spec()).trim_end_matches(".rs"),
            Span::call_site(),
        );
        let name = Ident::new(m.name, Span::call_site());
        items.extend(quote! {
            #[rustfmt::skip]
            mod #module;
            pub use #module::#name;
        });
    }
    Ok(header(
        "Models generated ahead of time and checked in, so that nothing here needs the\n\
         //! generator at run time. They are formatted by prettyplease; `rustfmt::skip`\n\
         //! keeps `cargo fmt` off them.\n",
    ) + &render_file(items)?)
}

/// The CLI's compiled-in models: the `cable_model!` calls, a summary for
/// messages, and the dispatch from parameters to a model.
fn cli_models() -> Result<String, syn::Error> {
    let calls: TokenStream = MODELS
        .iter()
        .filter(|m| m.home == Cli)
        .map(Registered::macro_call)
        .collect();
    let checked_in: Vec<Ident> = MODELS
        .iter()
        .filter(|m| m.home == CheckedIn)
        .map(|m| Ident::new(m.name, Span::call_site()))
        .collect();
    let arms = MODELS.iter().filter(|m| m.dimensions == 2).map(|m| {
        let n = proc_macro2::Literal::usize_unsuffixed(m.links);
        let end = match m.end {
            Free => quote! { End::Free },
            Fixed => quote! { End::Fixed },
        };
        let (ocean, seabed) = (m.ocean, m.seabed);
        let name = Ident::new(m.name, Span::call_site());
        let text = m.name;
        quote! { (#n, #end, #ocean, #seabed) => generated::<#name>(p, #text), }
    });
    let arms_3d = MODELS.iter().filter(|m| m.dimensions == 3).map(|m| {
        let n = proc_macro2::Literal::usize_unsuffixed(m.links);
        let name = Ident::new(m.name, Span::call_site());
        let text = m.name;
        quote! { #n => spatial(#name::new(p), #text), }
    });
    let summary = summary();
    let summary_3d = sizes_3d();
    let items = quote! {
        use cable_macros::cable_model;
        use cable_runtime::generated::{#(#checked_in),*};
        use cable_runtime::{CableParams, End};

        use super::{Chosen, Chosen3, generated, spatial};

        #calls

        /// The sizes with a compiled-in model, for messages.
        pub const COMPILED: &str = #summary;

        /// The compiled-in generated model for these parameters, if there is
        /// one: an ocean model for parameters that need ocean physics, a
        /// seabed model for parameters with a seabed, a paper model otherwise.
        pub fn compiled(p: &CableParams) -> Option<Chosen> {
            Some(match (p.n(), p.end, p.needs_ocean().is_some(), p.seabed.is_some()) {
                #(#arms)*
                _ => return None,
            })
        }

        /// The sizes with a compiled-in 3D model, for messages.
        pub const COMPILED_3D: &str = #summary_3d;

        /// The compiled-in generated 3D model for these parameters, if there is one.
        pub fn compiled_3d(p: &CableParams) -> Option<Chosen3> {
            Some(match p.n() {
                #(#arms_3d)*
                _ => return None,
            })
        }
    };
    Ok(
        header("The models compiled into `cable`: every entry of the registry.\n")
            + &render_file(items)?,
    )
}

/// The sorted sizes of the registered models that `keep` selects, `10, 20, …`.
fn sizes(keep: impl Fn(&Registered) -> bool) -> String {
    let mut n: Vec<usize> = MODELS.iter().filter(|m| keep(m)).map(|m| m.links).collect();
    n.sort_unstable();
    n.iter()
        .map(usize::to_string)
        .collect::<Vec<_>>()
        .join(", ")
}

/// `10, 20, …`: the 3D models' sizes.
fn sizes_3d() -> String {
    sizes(|m| m.dimensions == 3)
}

/// `free: 10, 20, …; fixed: …; ocean physics, free: …`.
fn summary() -> String {
    let mut parts = Vec::new();
    for (end, ocean, seabed, label) in [
        (Free, false, false, "free"),
        (Fixed, false, false, "fixed"),
        (Free, true, false, "ocean physics, free"),
        (Fixed, true, false, "ocean physics, fixed"),
        (Free, false, true, "seabed, free"),
        (Fixed, false, true, "seabed, fixed"),
    ] {
        let s =
            sizes(|m| m.end == end && m.ocean == ocean && m.seabed == seabed && m.dimensions == 2);
        if !s.is_empty() {
            parts.push(format!("{label}: {s}"));
        }
    }
    parts.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_shapes_are_unique() {
        for (i, a) in MODELS.iter().enumerate() {
            for b in &MODELS[i + 1..] {
                assert_ne!(a.name, b.name);
                assert!(
                    (a.links, a.end, a.ocean, a.seabed, a.dimensions)
                        != (b.links, b.end, b.ocean, b.seabed, b.dimensions),
                    "{} and {} are the same model",
                    a.name,
                    b.name
                );
            }
        }
    }

    #[test]
    fn the_summary_lists_every_size() {
        assert_eq!(
            summary(),
            "free: 10, 20, 40, 60, 80, 100, 160, 320; fixed: 20, 40, 60, 80, 100, 160, 320; \
             ocean physics, free: 50, 100; seabed, fixed: 60"
        );
    }

    #[test]
    fn macro_calls_spell_the_arguments() {
        let m = ocean("OceanFree50", 50);
        assert_eq!(
            m.macro_call().to_string(),
            "cable_model ! (n = 50 , dense = false , ocean = true , name = OceanFree50) ;"
        );
    }
}
