//! Navigation computer configuration: the fidelity mode, the vertical channel of the
//! mechanization ([`crate::nav::mechanization`]), how the computer is initialised and the initial
//! navigation errors.

pub(crate) mod align;
pub mod errors;
pub mod mechanization;
pub mod navcomputer;

use crate::model::words::word_enum;

word_enum! {
    /// How the sensors' measurements reach the navigation computer.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum FidelityMode: "fidelity modes" {
        /// The paper's model: body increments = ideal + sensor errors carried into b through the
        /// true geometry (eq. 7 and 10, exact matrices).
        Equivalent => "equivalent",
        /// Each sensor measures its own layer's true motion along its own axis; the computer
        /// rebuilds increments from the encoder angle and the assumed geometry.
        Physical => "physical",
    }
}

word_enum! {
    /// Vertical channel of the mechanization.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum VerticalChannel: "vertical channels" {
        /// Pure inertial (diverges with a time constant of about √(R/2g) ≈ 9.5 min).
        Free => "free",
        /// Height and vertical velocity held at truth.
        Fixed => "fixed",
        /// Damped by a perfect height reference (second-order loop, see the mechanization).
        Damped => "damped",
    }
}

word_enum! {
    /// How the physical-mode computer starts the frame it navigates (the sensor frame g).
    /// The equivalent mode navigates the body frame and starts it at the body's truth either
    /// way.
    #[derive(Clone, Copy, Debug, PartialEq, Eq)]
    pub enum Initialisation: "initialisations" {
        /// What an initial alignment establishes: the true attitude of g,
        /// C_g^n(0) = C_b^n(0)·C_g^b(true geometry, true θ(0)), and the true velocity and
        /// position. Geometry errors then act only through what the computer does afterwards.
        Aligned => "aligned",
        /// The true body attitude taken through the assumed geometry,
        /// C_g^n(0) = C_b^n(0)·Ĉ_g^b(θ̂(0)): an uncalibrated computer starts g misaligned by
        /// the geometry error.
        Body => "body",
        /// The computer aligns itself from its own sensors, standing at the start point for
        /// `alignment.duration_s` before the run (`[alignment]`, `docs/alignment.md`): both
        /// modes, g in the physical mode and b in the equivalent mode.
        SelfAlign => "self-align",
    }
}

/// Initial navigation errors (navigation minus truth at t = 0).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct InitialErrors {
    /// Roll, pitch, heading errors, rad.
    pub attitude_rad: [f64; 3],
    /// East, north, up velocity errors, m/s.
    pub velocity_mps: [f64; 3],
    /// North, east, up position errors, m.
    pub position_m: [f64; 3],
}

/// Navigation computer settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NavConfig {
    /// Fidelity mode.
    pub mode: FidelityMode,
    /// Vertical channel.
    pub vertical: VerticalChannel,
    /// How the physical-mode computer is initialised.
    pub init: Initialisation,
    /// Initial errors, applied on top of either initialisation.
    pub initial_errors: InitialErrors,
    /// The self-alignment before the run, with `init` = [`Initialisation::SelfAlign`]
    /// (`None` there means the defaults).
    pub alignment: Option<align::SelfAlignment>,
}

impl Default for NavConfig {
    fn default() -> Self {
        Self {
            mode: FidelityMode::Equivalent,
            vertical: VerticalChannel::Fixed,
            init: Initialisation::Aligned,
            initial_errors: InitialErrors::default(),
            alignment: None,
        }
    }
}
