//! Contact-table entries from non-Hertzian patches.
//!
//! At each solved row the wheel is pressed into its rail until its patches carry the
//! reference load ([`railwear_contact::ContactGeometry::patches_at_load`]). Each patch
//! enters the table as the contact the time loop evaluates like a Hertz contact, so that
//! the dynamics run at the cost of Hertz:
//!
//! - at the patch's pressure centre (lateral arm, rolling radius and wheel-profile
//!   position there), with the contact angle of its tangent plane;
//! - with the vertical gap at which its region first overlaps, g = dz - δ / cos γ
//!   (dz the wheel's vertical approach at the reference load, δ the region's largest
//!   overlap along its normal, γ its contact angle);
//! - with the force–approach law N = (δ_n / c)^(3/2) through the patch's solution at the
//!   reference load, c = δ / N^(2/3);
//! - with the ellipse of the patch's area and lateral extent for the creep forces (its
//!   semi-axes scaled as N^(1/3) away from the reference load, as a Hertz ellipse's).
//!
//! The patch nearest the rigid contact point is the primary contact, the largest other
//! one the second. Away from the reference load the law and the ellipse scale as
//! Hertz's, which is exact for a Hertzian gap; for conformal gaps the patch's shape
//! changes with the load, and the reference load (the car's static wheel load) is where
//! they are right.

use super::table::{
    Entries, FIELDS, F_A, F_ARM, F_B, F_C, F_C11, F_C22, F_C23, F_GAMMA, F_GAP, F_H, F_R, F_WY,
};
use railwear_contact::nonhertz::flexibility_ellipse;
use railwear_contact::wear::PatchShape;
use railwear_contact::{
    kalker_coefficients, ContactGeometry, Elastic, SectionPatch, WheelsetContact,
};

/// Samples across each overlap region of a table entry: the Hertz limit is within
/// 0.02 % in force and pressure maximum at 200 (measured, VALIDATION.md; the tests check
/// 400 at 0.5 %).
pub const TABLE_SAMPLES: usize = 200;

/// Patch shapes of one row, [side][contact], for the wear (no patch: load 0).
pub(super) type Shapes = [[PatchShape; 2]; 2];

/// The entries of both wheels of a solved row under `load` per wheel (N), with their
/// patches' shapes.
pub(super) fn entries(
    geom: &ContactGeometry,
    row: &WheelsetContact,
    load: f64,
    poisson: f64,
    elastic: &Elastic,
) -> Result<(Entries, Shapes), String> {
    let mut e: Entries = [[[0.0; FIELDS]; 2]; 2];
    let mut shapes: Shapes = Default::default();
    for (side, per_side) in e.iter_mut().enumerate() {
        let (dz, mut patches) = geom
            .patches_at_load(row, side, load, TABLE_SAMPLES, elastic)
            .map_err(|err| format!("y = {:.2} mm, side {side}: {err}", row.y * 1e3))?;
        let rigid_y = row.primary[side].wheel_y;
        let position = |sp: &SectionPatch| sp.section.at(&sp.section.wheel_y, sp.patch.centre);
        // Primary: the patch nearest the rigid contact; second: the largest of the rest.
        let Some(first) = (0..patches.len()).min_by(|&i, &j| {
            let d = |k: usize| (position(&patches[k]) - rigid_y).abs();
            d(i).total_cmp(&d(j))
        }) else {
            return Err(format!(
                "y = {:.2} mm, side {side}: no patch carries the load",
                row.y * 1e3
            ));
        };
        let primary = patches.swap_remove(first);
        let second = patches
            .into_iter()
            .max_by(|a, b| a.patch.normal_force.total_cmp(&b.patch.normal_force));
        per_side[0] = entry(row, side, dz, &primary, poisson)?;
        shapes[side][0] = shape(row, side, &primary)?;
        per_side[1] = match second {
            Some(sp) => {
                shapes[side][1] = shape(row, side, &sp)?;
                entry(row, side, dz, &sp, poisson)?
            }
            None => {
                let mut none = [0.0; FIELDS];
                none[F_GAP] = f64::INFINITY;
                none
            }
        };
    }
    Ok((e, shapes))
}

/// The shape of one patch along its wheel's profile coordinate (checked).
fn shape(row: &WheelsetContact, side: usize, sp: &SectionPatch) -> Result<PatchShape, String> {
    let w = &sp.section.wheel_y;
    let direction = if w[w.len() - 1] >= w[0] { 1.0 } else { -1.0 };
    PatchShape::from_patch(&sp.patch, direction)
        .map_err(|e| format!("y = {:.2} mm, side {side}: patch shape: {e}", row.y * 1e3))
}

/// The fields of one patch found at vertical approach `dz`.
fn entry(
    row: &WheelsetContact,
    side: usize,
    dz: f64,
    sp: &SectionPatch,
    poisson: f64,
) -> Result<[f64; FIELDS], String> {
    let (sec, p) = (&sp.section, &sp.patch);
    let gamma = sec.contact_angle;
    let [track_y, _] = sec.track_point(p.centre, side);
    let arm = track_y - row.y;
    let n13 = p.normal_force.cbrt();
    let (a, b) = flexibility_ellipse(p);
    let k = kalker_coefficients(a, b, poisson).map_err(|e| format!("Kalker coefficients: {e}"))?;
    let mut out = [0.0; FIELDS];
    out[F_H] = row.z + arm * row.roll;
    out[F_ARM] = arm;
    out[F_R] = sec.at(&sec.rolling_radius, p.centre);
    out[F_GAMMA] = gamma;
    out[F_A] = a / n13;
    out[F_B] = b / n13;
    out[F_C] = p.approach / (n13 * n13);
    out[F_WY] = sec.at(&sec.wheel_y, p.centre);
    out[F_GAP] = (dz - p.approach / gamma.cos()).max(0.0);
    out[F_C11] = k.c11;
    out[F_C22] = k.c22;
    out[F_C23] = k.c23;
    Ok(out)
}
