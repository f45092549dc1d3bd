//! The turntable's frames on `/tf`: the chain body → fixed layer f → rotating layer s →
//! sensor frame g of the TRUE geometry, turned by the true table angle, so that Foxglove's 3D
//! panel shows the IMU turning on its table inside the vehicle.
//!
//! The chain is a list of links (parent, child, rotation), each rotation a constant matrix
//! optionally followed by a turn about its own z axis by one of the sample's table angles.
//! A second gimbal is one more link with its own angle; nothing else here changes.
//!
//! Quaternion convention (Foxglove's `FrameTransform`): `rotation` is the orientation of the
//! child frame in the parent frame, i.e. the quaternion of C_child^parent, the matrix that
//! takes child-frame coordinates into parent-frame ones (v_parent = C_child^parent · v_child).
//! That is the convention of `/truth/pose`, whose rotation is C_b^n.

use super::channels::{
    IMU_FRAME_ID, TABLE_FIXED_FRAME_ID, TABLE_ROTATING_FRAME_ID, TRUTH_BODY_FRAME_ID,
};
use super::messages::{nearest_sign, FrameTransform, Quaternion, Time, Vector3};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion};
use sins_core::turntable::{Geometry, GeometryMatrices};

/// One link of the chain: C_child^parent = `fixed` · R_z(angles[`turns_with`]) when the link
/// turns, `fixed` alone when it does not.
#[derive(Clone, Debug)]
struct Link {
    parent: &'static str,
    child: &'static str,
    fixed: Matrix3<f64>,
    /// Index of the table angle the link turns with, if it turns.
    turns_with: Option<usize>,
}

/// The table's chain of frames and, per link, the last quaternion written (its sign is kept
/// continuous from sample to sample, as for the poses).
#[derive(Clone, Debug)]
pub(super) struct TableFrames {
    links: Vec<Link>,
    last: Vec<Option<Quaternion>>,
}

impl TableFrames {
    /// The chain of `g` (the true geometry): body → f (C_f^b, the mounting), f → s
    /// (C_r^f · R_z(θ), the s-f tilt then the table angle θ = angle 0), s → g (C_g^s, the
    /// g-s tilt).
    pub(super) fn new(g: &Geometry) -> Self {
        let links = vec![
            Link {
                parent: TRUTH_BODY_FRAME_ID,
                child: TABLE_FIXED_FRAME_ID,
                fixed: g.c_f_b().matrix(),
                turns_with: None,
            },
            Link {
                parent: TABLE_FIXED_FRAME_ID,
                child: TABLE_ROTATING_FRAME_ID,
                fixed: g.c_r_f().matrix(),
                turns_with: Some(0),
            },
            Link {
                parent: TABLE_ROTATING_FRAME_ID,
                child: IMU_FRAME_ID,
                fixed: g.c_g_s().matrix(),
                turns_with: None,
            },
        ];
        let last = vec![None; links.len()];
        Self { links, last }
    }

    /// C_child^parent of link `i` at table angles `angles` (rad).
    fn matrix(&self, i: usize, angles: &[f64]) -> Matrix3<f64> {
        let l = &self.links[i];
        match l.turns_with {
            // R_z(θ) is C_s^r (`GeometryMatrices::c_s_r`), so C_s^f = C_r^f · C_s^r.
            Some(k) => l.fixed * GeometryMatrices::c_s_r(angles[k]).matrix(),
            None => l.fixed,
        }
    }

    /// Replaces `out` with the chain's transforms at `ts` for table angles `angles` (rad;
    /// today one, the true table angle θ). The frames share their origin: no translation.
    pub(super) fn transforms_into(
        &mut self,
        ts: Time,
        angles: &[f64],
        out: &mut Vec<FrameTransform>,
    ) {
        out.clear();
        for i in 0..self.links.len() {
            let m = self.matrix(i, angles);
            let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
            let c = &q.as_ref().coords; // nalgebra stores (i, j, k, w)
            let q = nearest_sign(
                Quaternion {
                    x: c[0],
                    y: c[1],
                    z: c[2],
                    w: c[3],
                },
                self.last[i],
            );
            self.last[i] = Some(q);
            let l = &self.links[i];
            out.push(FrameTransform {
                timestamp: ts,
                parent_frame_id: l.parent,
                child_frame_id: l.child,
                translation: Vector3::from([0.0; 3]),
                rotation: q,
            });
        }
    }
}
