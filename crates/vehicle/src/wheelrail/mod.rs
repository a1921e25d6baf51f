//! Wheel–rail contact in the time loop: elastic normal contact on a rigid-profile contact
//! table, Hertz ellipses from tabulated shapes, creepages from the wheelset kinematics and
//! tangential forces from the fast creep law.
//!
//! The table is built once per profile pair (and rebuilt when the wheel wears) from
//! [`railwear_contact::ContactGeometry`] on a uniform grid of the wheelset's lateral
//! displacement relative to the rails, at zero yaw (the lead of the contact under yaw is
//! neglected). For each side and grid point it stores the rigid "wheel-plane height"
//! H = z0 + a phi0 at which that wheel touches its rail (z0, phi0 the rigid height and
//! roll, a the lateral arm of the contact from the wheelset centre), so that the vertical
//! approach of a wheelset at height z and roll phi is H - (z + a phi) plus the rail's
//! vertical irregularity; the normal approach is that times cos(contact angle), and
//! N = (approach / c)^(3/2) with the tabulated Hertz coefficient c. Each side is looked up
//! at its own rail's lateral position, so gauge irregularities act on each wheel. A second
//! (flange or tread) contact closes when the vertical approach exceeds its tabulated gap.

use crate::VehicleError;
use railwear_contact::{CreepTable, KalkerCoefficients};

mod nonhertzian;
mod table;

pub use nonhertzian::TABLE_SAMPLES;
pub use table::{
    ContactModel, ContactTable, SECOND_CONTACT_FADE, SECOND_CONTACT_FADE_GAP, TABLE_MEMO,
};
use table::{FIELDS, F_A, F_ARM, F_B, F_C, F_C11, F_C22, F_C23, F_GAMMA, F_GAP, F_H, F_R, F_WY};

/// Lateral distance between the rails' running lines (m), for their cross-level angle:
/// 1500 mm, the usual figure for standard gauge.
const RAIL_SPACING: f64 = 1.5;

/// One contact of one wheel, evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactState {
    /// Normal force (N), 0 when the wheel is off this contact.
    pub normal: f64,
    /// Semi-axis along the rolling direction (m).
    pub a: f64,
    /// Semi-axis across (m).
    pub b: f64,
    /// Longitudinal creepage.
    pub xi: f64,
    /// Lateral creepage.
    pub eta: f64,
    /// Spin creepage (1/m).
    pub phi: f64,
    /// Longitudinal creep force on the wheel in the contact frame (N).
    pub fx: f64,
    /// Lateral creep force on the wheel in the contact frame (N).
    pub fy: f64,
    /// Spin moment on the wheel (N m).
    pub mz: f64,
    /// Contact position on the wheel profile (m).
    pub wheel_y: f64,
    /// Rolling radius (m).
    pub radius: f64,
    /// Contact angle (rad, towards the flange positive).
    pub angle: f64,
    /// Force on the wheelset in track axes (N): x, y, z.
    pub force: [f64; 3],
    /// Moment on the wheelset about its centre in track axes (N m).
    pub moment: [f64; 3],
    /// Lateral displacement of the wheelset from this wheel's rail at which the contact
    /// table was read (m): the row of the contact's patch in [`ContactTable::shapes`].
    pub table_y: f64,
}

/// Kinematic state of a wheelset for the contact evaluation, in the track frame at the
/// wheelset (small rotations).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelsetKinematics {
    /// Longitudinal, lateral, vertical displacement (m).
    pub pos: [f64; 3],
    /// Their rates (m/s).
    pub vel: [f64; 3],
    /// Roll and yaw (rad).
    pub roll: f64,
    /// Yaw relative to the track tangent (rad).
    pub yaw: f64,
    /// Roll rate (rad/s) including the track's roll rate.
    pub roll_rate: f64,
    /// Absolute yaw rate (rad/s) including the track's V kappa.
    pub yaw_rate: f64,
    /// Spin about the axle (rad/s).
    pub spin: f64,
    /// Running speed of the track frame (m/s).
    pub speed: f64,
    /// Track curvature at the wheelset (1/m).
    pub curvature: f64,
}

/// Rail irregularities at a wheelset: lateral and vertical of the left and right rails (m).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RailOffsets {
    /// Lateral position of the left and right rail (m, positive to the left).
    pub lateral: [f64; 2],
    /// Vertical position of the left and right rail (m, up).
    pub vertical: [f64; 2],
}

/// Wheel–rail material and friction data of the time loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLaw {
    /// Coefficient of friction.
    pub mu: f64,
    /// Shear modulus (Pa). (Poisson's ratio enters through the Kalker coefficients the
    /// contact table holds.)
    pub shear_modulus: f64,
}

/// Sine and cosine of the tilt of the rail pair under a wheelset: the two rails' height
/// difference turns the contact frames with it (cross-level acts like a local cant). One
/// per wheelset and evaluation, shared by its four contacts.
pub fn rail_tilt(rails: &RailOffsets) -> (f64, f64) {
    ((rails.vertical[0] - rails.vertical[1]) / RAIL_SPACING).sin_cos()
}

/// Evaluates both contacts of one wheel (`side` 0 left, 1 right), `tilt` from
/// [`rail_tilt`] of the same `rails`. Returns `Ok(None)` when the wheelset is outside the
/// table (derailed).
pub fn wheel_contacts(
    table: &ContactTable,
    creep: &CreepTable,
    law: &ContactLaw,
    side: usize,
    k: &WheelsetKinematics,
    rails: &RailOffsets,
    tilt: (f64, f64),
) -> Result<Option<[ContactState; 2]>, String> {
    let y_rel = k.pos[1] - rails.lateral[side];
    let Some(primary) = table.lookup(side, 0, y_rel) else {
        return Ok(None);
    };
    let Some(second) = table.lookup(side, 1, y_rel) else {
        return Ok(None);
    };
    let approach_v = primary[F_H] - (k.pos[2] + primary[F_ARM] * k.roll) + rails.vertical[side];
    let mut out = [ContactState::default(); 2];
    for (c, fields) in [primary, second].iter().enumerate() {
        let dv = approach_v - fields[F_GAP];
        if dv.is_nan() || dv <= 0.0 {
            continue;
        }
        out[c] = one_contact(fields, dv, creep, law, side, k, tilt)?;
        out[c].table_y = y_rel;
    }
    Ok(Some(out))
}

fn one_contact(
    f: &[f64; FIELDS],
    approach_v: f64,
    creep: &CreepTable,
    law: &ContactLaw,
    side: usize,
    k: &WheelsetKinematics,
    tilt: (f64, f64),
) -> Result<ContactState, String> {
    let gamma = f[F_GAMMA];
    let (sg, cg) = gamma.sin_cos();
    let approach = approach_v * cg;
    if approach.is_nan() || approach <= 0.0 {
        return Ok(ContactState::default());
    }
    // N = (approach / c)^(3/2) and N^(1/3) = (approach / c)^(1/2): one square root.
    let t = approach / f[F_C];
    let n13 = t.sqrt();
    let n = t * n13;
    let (a, b) = (f[F_A] * n13, f[F_B] * n13);
    // Normal from the rail into the wheel: the flange side is inward (-y on the left).
    let side_sign = if side == 0 { -1.0 } else { 1.0 };
    let (st, ct) = tilt;
    let rot = |y: f64, z: f64| [0.0, y * ct - z * st, y * st + z * ct];
    let nrm = rot(side_sign * sg, cg);
    // Rolling direction of the yawed wheel and the lateral axis y = n x t (Kalker's
    // frame with z the wheel's inward normal).
    let tx = [1.0, k.yaw, 0.0];
    let ty = cross(nrm, tx);
    // Contact point relative to the wheelset centre: the tabulated lateral arm (the table
    // is built around the rail's displaced position) and the rolling radius below.
    let arm = f[F_ARM];
    let r = f[F_R];
    let rc = rot(arm, -r);
    // Angular velocity of the wheelset: spin about its (yawed, rolled) axle plus roll
    // and absolute yaw rates.
    let w = [
        k.roll_rate - k.yaw * k.spin,
        k.spin,
        k.yaw_rate + k.roll * k.spin,
    ];
    let wr = cross(w, rc);
    // Velocity of the wheel material at the contact; the rail material is at rest. The
    // frame carries the wheelset centre at V (1 - kappa y).
    let v = [
        k.speed * (1.0 - k.curvature * k.pos[1]) + k.vel[0] + wr[0],
        k.vel[1] + wr[1],
        k.vel[2] + wr[2],
    ];
    let speed = k.speed;
    let xi = dot(v, tx) / speed;
    let eta = dot(v, ty) / speed;
    let phi = dot(w, nrm) / speed;
    let kalker = KalkerCoefficients {
        c11: f[F_C11],
        c22: f[F_C22],
        c23: f[F_C23],
    };
    let cf = creep
        .creep_forces_with(a, b, n, [xi, eta, phi], law.mu, law.shear_modulus, &kalker)
        .map_err(|e| format!("creep force (N = {n:.0} N, a = {a:.2e} m): {e}"))?;
    let force = [
        cf.fx * tx[0] + cf.fy * ty[0] + n * nrm[0],
        cf.fx * tx[1] + cf.fy * ty[1] + n * nrm[1],
        cf.fx * tx[2] + cf.fy * ty[2] + n * nrm[2],
    ];
    let m = cross(rc, force);
    Ok(ContactState {
        normal: n,
        a,
        b,
        xi,
        eta,
        phi,
        fx: cf.fx,
        fy: cf.fy,
        mz: cf.mz,
        wheel_y: f[F_WY],
        radius: r,
        angle: gamma,
        force,
        moment: [
            m[0] + cf.mz * nrm[0],
            m[1] + cf.mz * nrm[1],
            m[2] + cf.mz * nrm[2],
        ],
        table_y: 0.0,
    })
}

#[inline]
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
