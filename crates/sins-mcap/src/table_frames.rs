//! The turntable's frames on `/tf`: the chain body → fixed layer f → rotating layer s →
//! sensor frame g of the TRUE geometry, turned by the true table angle, so that Foxglove's 3D
//! panel shows the IMU turning on its table inside the vehicle. On a dual-axis table the
//! outer gimbal o is one more frame between f and s: body → f (C_f^b) → o (C_ob^f · R_u(θ_o))
//! → s (C_r^o · R_z(θ_i)) → g (C_g^s), the chain of [`sins_core::TurntableConfig::c_g_b`].
//!
//! The chain is a list of links (parent, child, rotation), each rotation a constant matrix
//! optionally followed by a turn by one of the sample's table angles: about its own z axis
//! by the inner angle θ_i, or about the outer axis u (x or y) by the outer angle θ_o.
//!
//! Quaternion convention (Foxglove's `FrameTransform`): `rotation` is the orientation of the
//! child frame in the parent frame, i.e. the quaternion of C_child^parent, the matrix that
//! takes child-frame coordinates into parent-frame ones (v_parent = C_child^parent · v_child).
//! That is the convention of `/truth/pose`, whose rotation is C_b^n.

use crate::channels::{
    IMU_FRAME_ID, TABLE_FIXED_FRAME_ID, TABLE_OUTER_FRAME_ID, TABLE_ROTATING_FRAME_ID,
    TRUTH_BODY_FRAME_ID,
};
use crate::messages::{nearest_sign, vector3};
use crate::proto::foxglove::{FrameTransform, FrameTransforms, Quaternion};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion};
use prost_types::Timestamp;
use sins_core::OuterAxis;
use sins_core::{GeometryMatrices, TurntableConfig};

/// How a link turns.
#[derive(Clone, Copy, Debug)]
enum Turn {
    /// It does not: C_child^parent = `fixed`.
    Still,
    /// By the inner (table) angle θ_i about its z axis: `fixed` · R_z(θ_i).
    Inner,
    /// By the outer angle θ_o about the outer axis u: `fixed` · R_u(θ_o).
    Outer(OuterAxis),
}

/// One link of the chain: C_child^parent = `fixed` followed by its [`Turn`].
#[derive(Clone, Debug)]
struct Link {
    parent: &'static str,
    child: &'static str,
    fixed: Matrix3<f64>,
    turn: Turn,
}

/// The table's chain of frames and, per link, the last quaternion written (its sign is kept
/// continuous from sample to sample, as for the poses).
#[derive(Clone, Debug)]
pub(crate) struct TableFrames {
    links: Vec<Link>,
    last: Vec<Option<Quaternion>>,
}

impl TableFrames {
    /// The chain of `table`'s TRUE geometry: body → f (C_f^b, the mounting), f → s
    /// (C_r^f · R_z(θ_i), the s-f tilt then the table angle), s → g (C_g^s, the g-s tilt).
    /// On a dual-axis table ([`TurntableConfig::is_dual`]) f → o (C_ob^f · R_u(θ_o), the
    /// outer bearing's tilt then the outer angle) and o → s (C_r^o · R_z(θ_i), the same s-f
    /// tilt matrix, now of the inner axis on the outer gimbal) replace f → s.
    pub(crate) fn new(table: &TurntableConfig) -> Self {
        let g = &table.geometry;
        let mut links = vec![Link {
            parent: TRUTH_BODY_FRAME_ID,
            child: TABLE_FIXED_FRAME_ID,
            fixed: g.c_f_b().matrix(),
            turn: Turn::Still,
        }];
        let inner_parent = if table.is_dual() {
            links.push(Link {
                parent: TABLE_FIXED_FRAME_ID,
                child: TABLE_OUTER_FRAME_ID,
                fixed: table.outer.c_ob_f(),
                turn: Turn::Outer(table.outer_axis),
            });
            TABLE_OUTER_FRAME_ID
        } else {
            TABLE_FIXED_FRAME_ID
        };
        links.push(Link {
            parent: inner_parent,
            child: TABLE_ROTATING_FRAME_ID,
            fixed: g.c_r_f().matrix(),
            turn: Turn::Inner,
        });
        links.push(Link {
            parent: TABLE_ROTATING_FRAME_ID,
            child: IMU_FRAME_ID,
            fixed: g.c_g_s().matrix(),
            turn: Turn::Still,
        });
        let last = vec![None; links.len()];
        Self { links, last }
    }

    /// C_child^parent of link `i` at the inner and outer angles `inner`, `outer` (rad).
    fn matrix(&self, i: usize, inner: f64, outer: f64) -> Matrix3<f64> {
        let l = &self.links[i];
        match l.turn {
            // R_z(θ) is C_s^r (`GeometryMatrices::c_s_r`), so C_s^f = C_r^f · C_s^r.
            Turn::Inner => l.fixed * GeometryMatrices::c_s_r(inner).matrix(),
            // R_u(θ_o) = C_o^ob, the active turn about u (`ChainMatrices`' R_u).
            Turn::Outer(axis) => l.fixed * axis.rot(outer),
            Turn::Still => l.fixed,
        }
    }

    /// Makes `out` the chain's transforms at `ts` for the true inner (table) angle `inner`
    /// and outer angle `outer` (rad; the outer one is unused on a single-axis table),
    /// reusing its frame ids. The frames share their origin: no translation.
    pub(crate) fn transforms_into(
        &mut self,
        ts: Timestamp,
        inner: f64,
        outer: f64,
        out: &mut FrameTransforms,
    ) {
        if out.transforms.len() != self.links.len() {
            out.transforms = self
                .links
                .iter()
                .map(|l| FrameTransform {
                    parent_frame_id: l.parent.to_string(),
                    child_frame_id: l.child.to_string(),
                    translation: Some(vector3([0.0; 3])),
                    ..FrameTransform::default()
                })
                .collect();
        }
        for i in 0..self.links.len() {
            let t = &mut out.transforms[i];
            t.timestamp = Some(ts);
            // A link that does not turn (f in b, g in s) keeps the rotation it was given.
            if matches!(self.links[i].turn, Turn::Still) && t.rotation.is_some() {
                continue;
            }
            let m = self.matrix(i, inner, outer);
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
            out.transforms[i].rotation = Some(q);
        }
    }
}
