//! The linear model stepped along a truth stream (implementation follows).

use super::{Prediction, PredictionSample};
use crate::errors::N_QUANTITIES;
use crate::sim::SimConfig;
use crate::truth::{TruthInterval, TruthState};

/// The error-state model of one configuration, stepped interval by interval along the truth.
#[derive(Clone, Debug)]
pub struct Predictor {
    t: f64,
    done: Prediction,
}

impl Predictor {
    /// The model of `cfg` starting from the true state `start` (t = 0).
    pub fn new(_cfg: &SimConfig, start: &TruthState) -> Self {
        Self {
            t: start.t,
            done: Prediction::default(),
        }
    }

    /// Advances by one truth interval.
    pub fn step(&mut self, iv: &TruthInterval) {
        self.t = iv.end.t;
    }

    /// The prediction at the end of the last interval.
    pub fn sample(&mut self) -> PredictionSample {
        PredictionSample {
            t: self.t,
            mean: [0.0; N_QUANTITIES],
            sigma: [0.0; N_QUANTITIES],
        }
    }

    /// The statistics of the prediction over the run so far.
    pub fn finish(&mut self) -> Prediction {
        self.done
    }
}
