//! The plain keys of each section (a number, a per-axis array, a word, a flag) and the spec
//! field each one fills, listed once: the reader (`parse.rs`) and the writer (`write.rs`)
//! both walk these lists, so the two cannot disagree about a key's name, range, field or
//! place in the file. The irregular keys (name, seed, segments' required duration, steps,
//! schemes, the one-element encoder residual) stay with the reader and writer, which handle
//! them by hand at the same place in the order. The reference table (`keys.rs`) states each
//! range again for the page; a test below checks that it states these.

use super::ranges::*;
use super::{
    AccelSpec, AlignmentSpec, CalibrationSpec, GyroSpec, ImuSpec, NavSpec, SegmentSpec, StartSpec,
    TurntableSpec,
};
use crate::model::words::Word;

/// Names of the three axes, for messages about a per-axis array.
pub(crate) const AXES: &str = "[x, y, z]";

/// What is done with each plain key, in file order: read it into the field, or write the
/// field out.
pub(crate) trait Visit {
    /// A number in `r`.
    fn num(&mut self, key: &'static str, x: &mut f64, r: &Range);
    /// An optional number in `r` (absent = `None`).
    fn opt_num(&mut self, key: &'static str, x: &mut Option<f64>, r: &Range);
    /// Three numbers in `r`, whose elements messages call `names`.
    fn arr3(&mut self, key: &'static str, x: &mut [f64; 3], r: &Range, names: &str);
    /// A misalignment array of three pairs in `r`.
    fn pairs3(&mut self, key: &'static str, x: &mut [[f64; 2]; 3], r: &Range);
    /// One of the words of `T`.
    fn word<T: Word>(&mut self, key: &'static str, x: &mut T);
    /// `true` or `false`.
    fn boolean(&mut self, key: &'static str, x: &mut bool);
}

/// `[start]`.
pub(crate) fn start(v: &mut impl Visit, s: &mut StartSpec) {
    v.num("lat_deg", &mut s.lat_deg, &LAT);
    v.num("lon_deg", &mut s.lon_deg, &LON);
    v.num("height_m", &mut s.height_m, &HEIGHT);
    v.num("roll_deg", &mut s.roll_deg, &ROLL);
    v.num("pitch_deg", &mut s.pitch_deg, &PITCH);
    v.num("heading_deg", &mut s.heading_deg, &HEADING);
    v.num("speed_mps", &mut s.speed_mps, &SPEED);
}

/// A segment's keys after its (required) `duration_s`.
pub(crate) fn segment(v: &mut impl Visit, g: &mut SegmentSpec) {
    v.num("roll_rate_dps", &mut g.roll_rate_dps, &SEG_RATE);
    v.num("pitch_rate_dps", &mut g.pitch_rate_dps, &SEG_RATE);
    v.num("heading_rate_dps", &mut g.heading_rate_dps, &SEG_RATE);
    v.num("accel_mps2", &mut g.accel_mps2, &SEG_ACCEL);
    v.boolean("coordinated_turn", &mut g.coordinated_turn);
}

/// `[imu]`'s own keys (its sub-tables are [`gyro`] and [`accel`]).
pub(crate) fn imu(v: &mut impl Visit, m: &mut ImuSpec) {
    v.num("rate_hz", &mut m.rate_hz, &IMU_RATE);
    v.word("preset", &mut m.preset);
}

/// `[imu.gyro]`.
pub(crate) fn gyro(v: &mut impl Visit, g: &mut GyroSpec) {
    v.arr3("bias_dph", &mut g.bias_dph, &G_BIAS, AXES);
    v.arr3("turn_on_dph", &mut g.turn_on_dph, &G_SIGMA, AXES);
    v.arr3("markov_sigma_dph", &mut g.markov_sigma_dph, &G_SIGMA, AXES);
    v.arr3("markov_tau_s", &mut g.markov_tau_s, &TAU, AXES);
    v.arr3("arw_dpsh", &mut g.arw_dpsh, &G_ARW, AXES);
    v.arr3("bias_rw_dphpsh", &mut g.bias_rw_dphpsh, &G_RW, AXES);
    v.arr3("scale_factor_ppm", &mut g.scale_factor_ppm, &SCALE, AXES);
    v.pairs3("misalignment_arcsec", &mut g.misalignment_arcsec, &MISALIGN);
}

/// `[imu.accel]`.
pub(crate) fn accel(v: &mut impl Visit, a: &mut AccelSpec) {
    v.arr3("bias_ug", &mut a.bias_ug, &A_BIAS, AXES);
    v.arr3("turn_on_ug", &mut a.turn_on_ug, &A_SIGMA, AXES);
    v.arr3("markov_sigma_ug", &mut a.markov_sigma_ug, &A_SIGMA, AXES);
    v.arr3("markov_tau_s", &mut a.markov_tau_s, &TAU, AXES);
    v.arr3("vrw_ugpsHz", &mut a.vrw_ugpshz, &A_VRW, AXES);
    v.arr3("bias_rw_ugpsh", &mut a.bias_rw_ugpsh, &A_RW, AXES);
    v.arr3("scale_factor_ppm", &mut a.scale_factor_ppm, &SCALE, AXES);
    v.pairs3("misalignment_arcsec", &mut a.misalignment_arcsec, &MISALIGN);
}

/// `[turntable]`'s keys before `scheme`, `steps` and `max_accel_dps2`, which are irregular
/// (and `outer_axis`, the last key, after them).
pub(crate) fn turntable(v: &mut impl Visit, t: &mut TurntableSpec) {
    v.word("schedule", &mut t.schedule);
    v.num("rate_dps", &mut t.rate_dps, &TABLE_RATE);
    v.num("rate_error_dps", &mut t.rate_error_dps, &TABLE_RATE_ERR);
    v.num("amplitude_deg", &mut t.amplitude_deg, &AMPLITUDE);
    v.num("step_deg", &mut t.step_deg, &STEP);
    v.num("dwell_s", &mut t.dwell_s, &DWELL);
    v.word("structure", &mut t.structure);
    v.word("tilted_sensors", &mut t.tilted_sensors);
    v.arr3("tilt_gs_deg", &mut t.tilt_gs_deg, &TILT, "[α, β, γ]");
    v.arr3("tilt_sf_deg", &mut t.tilt_sf_deg, &TILT, "[a, b, c]");
    v.arr3("fixed_to_body_deg", &mut t.fixed_to_body_deg, &TILT, AXES);
    v.num("encoder_bias_arcsec", &mut t.encoder_bias_arcsec, &ENC_BIAS);
    v.num("encoder_scale_ppm", &mut t.encoder_scale_ppm, &ENC_SCALE);
    let (r, x) = (&ENC_RESOLUTION, &mut t.encoder_resolution_arcsec);
    v.num("encoder_resolution_arcsec", x, r);
    v.arr3("outer_tilt_deg", &mut t.outer_tilt_deg, &TILT, "[a, b, c]");
    v.num(
        "outer_rate_error_dps",
        &mut t.outer_rate_error_dps,
        &TABLE_RATE_ERR,
    );
    v.num(
        "outer_encoder_bias_arcsec",
        &mut t.outer_encoder_bias_arcsec,
        &ENC_BIAS,
    );
    v.num(
        "outer_encoder_scale_ppm",
        &mut t.outer_encoder_scale_ppm,
        &ENC_SCALE,
    );
    let (r, x) = (&ENC_RESOLUTION, &mut t.outer_encoder_resolution_arcsec);
    v.num("outer_encoder_resolution_arcsec", x, r);
}

/// `[nav]`'s keys before `[nav.calibration]`.
pub(crate) fn nav_head(v: &mut impl Visit, n: &mut NavSpec) {
    v.word("mode", &mut n.mode);
    v.word("init", &mut n.init);
    v.word("assumed_geometry", &mut n.assumed_geometry);
}

/// `[nav]`'s keys after `[nav.calibration]`.
pub(crate) fn nav_tail(v: &mut impl Visit, n: &mut NavSpec) {
    v.word("vertical", &mut n.vertical);
    let names = "[roll, pitch, heading]";
    v.arr3(
        "init_att_err_deg",
        &mut n.init_att_err_deg,
        &INIT_ATT,
        names,
    );
    let names = "[east, north, up]";
    v.arr3(
        "init_vel_err_mps",
        &mut n.init_vel_err_mps,
        &INIT_VEL,
        names,
    );
    let names = "[north, east, up]";
    v.arr3("init_pos_err_m", &mut n.init_pos_err_m, &INIT_POS, names);
}

/// `[nav.calibration]`'s keys before the one-element `residual_encoder_arcsec`.
pub(crate) fn calibration_head(v: &mut impl Visit, c: &mut CalibrationSpec) {
    v.arr3(
        "residual_gs_arcsec",
        &mut c.residual_gs_arcsec,
        &RESIDUAL,
        "[δα, δβ, δγ]",
    );
    v.arr3(
        "residual_sf_arcsec",
        &mut c.residual_sf_arcsec,
        &RESIDUAL,
        "[δa, δb, δc]",
    );
    let x = &mut c.residual_fixed_to_body_arcsec;
    v.arr3("residual_fixed_to_body_arcsec", x, &RESIDUAL, AXES);
}

/// `[nav.calibration]`'s keys after `residual_encoder_arcsec`.
pub(crate) fn calibration_tail(v: &mut impl Visit, c: &mut CalibrationSpec) {
    let x = &mut c.residual_outer_tilt_arcsec;
    v.arr3("residual_outer_tilt_arcsec", x, &RESIDUAL, "[δa, δb, δc]");
    let x = &mut c.residual_outer_encoder_arcsec;
    v.num("residual_outer_encoder_arcsec", x, &RESIDUAL);
}

/// `[alignment]`.
pub(crate) fn alignment(v: &mut impl Visit, a: &mut AlignmentSpec) {
    v.num("duration_s", &mut a.duration_s, &ALIGN_DURATION);
    v.num("coarse_s", &mut a.coarse_s, &ALIGN_DURATION);
    v.word("method", &mut a.method);
    v.word("table", &mut a.table);
    v.opt_num("rate_dps", &mut a.rate_dps, &TABLE_RATE);
    v.arr3("sway_deg", &mut a.sway_deg, &SWAY, "[roll, pitch, yaw]");
    v.num("sway_period_s", &mut a.sway_period_s, &SWAY_PERIOD);
    let x = &mut a.attitude_sigma_deg;
    v.arr3("attitude_sigma_deg", x, &ALIGN_ATT_SIGMA, "[E, N, U]");
    v.num("gyro_bias_sigma_dph", &mut a.gyro_bias_sigma_dph, &G_SIGMA);
    v.num("accel_bias_sigma_ug", &mut a.accel_bias_sigma_ug, &A_SIGMA);
    v.num("arw_dpsh", &mut a.arw_dpsh, &G_ARW);
    v.num("vrw_ugpsHz", &mut a.vrw_ugpshz, &A_VRW);
    v.num("zupt_sigma_mps", &mut a.zupt_sigma_mps, &ZUPT_SIGMA);
    v.word("feedback", &mut a.feedback);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::keys::{Lim, KEYS};
    use crate::scenario::Scenario;

    /// Each visited key with its range (`None` for a word or a flag).
    struct Ranges(Vec<(&'static str, Option<Range>)>);

    impl Visit for Ranges {
        fn num(&mut self, k: &'static str, _: &mut f64, r: &Range) {
            self.0.push((k, Some(*r)));
        }
        fn opt_num(&mut self, k: &'static str, _: &mut Option<f64>, r: &Range) {
            self.0.push((k, Some(*r)));
        }
        fn arr3(&mut self, k: &'static str, _: &mut [f64; 3], r: &Range, _: &str) {
            self.0.push((k, Some(*r)));
        }
        fn pairs3(&mut self, k: &'static str, _: &mut [[f64; 2]; 3], r: &Range) {
            self.0.push((k, Some(*r)));
        }
        fn word<T: Word>(&mut self, k: &'static str, _: &mut T) {
            self.0.push((k, None));
        }
        fn boolean(&mut self, k: &'static str, _: &mut bool) {
            self.0.push((k, None));
        }
    }

    #[test]
    fn the_key_table_states_the_ranges_the_reader_applies() {
        let mut sc = Scenario::default();
        let mut cal = CalibrationSpec::default();
        let mut seg = SegmentSpec::default();
        let mut visits: Vec<(&str, Ranges)> = Vec::new();
        let mut visit = |section, f: &mut dyn FnMut(&mut Ranges)| {
            let mut r = Ranges(Vec::new());
            f(&mut r);
            visits.push((section, r));
        };
        visit("start", &mut |v| start(v, &mut sc.start));
        visit("segment", &mut |v| segment(v, &mut seg));
        visit("imu", &mut |v| imu(v, &mut sc.imu));
        visit("imu.gyro", &mut |v| gyro(v, &mut sc.imu.gyro));
        visit("imu.accel", &mut |v| accel(v, &mut sc.imu.accel));
        visit("turntable", &mut |v| turntable(v, &mut sc.turntable));
        visit("nav", &mut |v| nav_head(v, &mut sc.nav));
        visit("nav", &mut |v| nav_tail(v, &mut sc.nav));
        visit("nav.calibration", &mut |v| calibration_head(v, &mut cal));
        visit("nav.calibration", &mut |v| calibration_tail(v, &mut cal));
        visit("alignment", &mut |v| alignment(v, &mut sc.alignment));
        let mut n = 0;
        for (section, keys) in &visits {
            for (key, range) in &keys.0 {
                let doc = KEYS
                    .iter()
                    .find(|d| d.section == *section && d.key == *key)
                    .unwrap_or_else(|| panic!("[{section}] {key} is not in the key table"));
                match (doc.range, range) {
                    (Lim::Num(shown, _), Some(read)) => {
                        assert_eq!(shown.describe(), read.describe(), "[{section}] {key}");
                        assert_eq!(shown.bounds(), read.bounds(), "[{section}] {key}");
                    }
                    (Lim::Words(..) | Lim::Text(_), None) => {}
                    _ => panic!("[{section}] {key}: the table's range column is of another kind"),
                }
                n += 1;
            }
        }
        // Every plain key (all but name, seed, the sub-tables and the irregular keys).
        assert_eq!(n, 75);
    }
}
