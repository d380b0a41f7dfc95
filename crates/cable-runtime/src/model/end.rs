//! How the far end of the cable is held.

use std::fmt;

/// How the far end of the cable is held.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum End {
    /// A free terminal mass `m_c` hangs at node `P_n`.
    Free,
    /// The end is held at the ground by a terminal mass so heavy it does not move
    /// (docs/model.md: `m_c = 8e8 kg`, upthrust equal to its weight).
    Fixed,
}

impl End {
    /// The lower-case name used in macro arguments, files and the CLI.
    pub fn name(self) -> &'static str {
        match self {
            End::Free => "free",
            End::Fixed => "fixed",
        }
    }
}

impl fmt::Display for End {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for End {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "free" => Ok(End::Free),
            "fixed" => Ok(End::Fixed),
            other => Err(format!("unknown end `{other}`: expected `free` or `fixed`")),
        }
    }
}
