//! The shipped scenarios: the paper's three motions, compiled in so that the tool works from
//! any directory (`scenarios/*.toml` in the repository are the same files).

use super::{Scenario, ScenarioError};
use crate::model::words::word_enum;

word_enum! {
    /// A scenario shipped with sinsrot, by the name that `sinsrot run`, `--motion` and the
    /// `motion` column of summary rows give it.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Shipped: "shipped scenarios" {
        /// Static, at 20°N 110°E, 500 m (`scenarios/static.toml`).
        Static => "static",
        /// Land motion: 10 m/s straight and level, heading north (`scenarios/land.toml`).
        Land => "land",
        /// Air motion: the manoeuvre sequence of `scenarios/air.toml`.
        Air => "air",
    }
}

impl Shipped {
    /// The scenario file's text.
    pub fn toml(self) -> &'static str {
        match self {
            Shipped::Static => include_str!("../../../../scenarios/static.toml"),
            Shipped::Land => include_str!("../../../../scenarios/land.toml"),
            Shipped::Air => include_str!("../../../../scenarios/air.toml"),
        }
    }

    /// The scenario, read and validated as any file is (the shipped files are valid: the
    /// tests read every one).
    pub fn scenario(self) -> Result<Scenario, ScenarioError> {
        Scenario::from_toml_str(self.toml())
    }
}

impl Scenario {
    /// A shipped scenario by name: `static`, `land` or `air` (see [`Shipped`]). An unknown
    /// name is an error that names the key `motion` (the column a shipped scenario's name
    /// fills) and lists the names.
    pub fn shipped(name: &str) -> Result<Scenario, ScenarioError> {
        let which: Shipped = name
            .parse()
            .map_err(|e| ScenarioError::unknown_word("motion", &e))?;
        which.scenario()
    }
}
