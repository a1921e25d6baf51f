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
use railwear_contact::{
    kalker_coefficients, ContactGeometry, CreepTable, Elastic, HertzShape, KalkerCoefficients,
    Mounting,
};
use std::collections::VecDeque;
use std::sync::{Mutex, OnceLock};

/// How many built contact tables [`ContactTable::build`] keeps (a cycle step
/// needs one per car).
pub const TABLE_MEMO: usize = 4;

/// The contact tables built last, with their inputs as bits.
type Memo = Mutex<VecDeque<(Vec<u64>, ContactTable)>>;
static MEMO: OnceLock<Memo> = OnceLock::new();

/// Lateral distance between the rails' running lines (m), for their cross-level angle:
/// 1500 mm, the usual figure for standard gauge.
const RAIL_SPACING: f64 = 1.5;

/// Least lateral range the contact table must cover (m): 2 x 8 mm, beyond the tread
/// motions of running, up to the flange.
const MIN_TABLE_SPAN: f64 = 0.016;

/// Number of tabulated quantities per side, contact and grid point.
const FIELDS: usize = 12;
/// Field indices.
const F_H: usize = 0; // rigid wheel-plane height (m)
const F_ARM: usize = 1; // lateral arm of the contact from the wheelset centre (m)
const F_R: usize = 2; // rolling radius (m)
const F_GAMMA: usize = 3; // contact angle (rad, positive towards the flange)
const F_A: usize = 4; // Hertz a / N^(1/3)
const F_B: usize = 5; // Hertz b / N^(1/3)
const F_C: usize = 6; // Hertz approach / N^(2/3)
const F_WY: usize = 7; // contact position on the wheel profile (m)
const F_GAP: usize = 8; // vertical gap (0 primary; second contact's clearance, inf if none)
const F_C11: usize = 9; // Kalker's C11, C22, C23 for the entry's b/a
const F_C22: usize = 10;
const F_C23: usize = 11;

/// Rigid contact geometry of one profile pair, tabulated for the time loop.
#[derive(Debug, Clone)]
pub struct ContactTable {
    y0: f64,
    dy: f64,
    n: usize,
    /// [side][contact] -> n * FIELDS values.
    data: [[Vec<f64>; 2]; 2],
    nominal_radius: f64,
}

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
}

impl ContactTable {
    /// Builds the table for the wheel and rail profiles (points in metres, the geometry
    /// crate's conventions) on `mounting`, over lateral displacements from -`y_max` to
    /// `y_max` in steps of `dy` (m), for steel of Poisson's ratio `poisson` (Kalker's
    /// coefficients are tabulated too: they depend on the ellipse's b/a only).
    ///
    /// Remembered: the last [`TABLE_MEMO`] tables built in this process are kept with
    /// their inputs, and the same inputs (bit for bit) get a copy instead of a new build.
    /// A cycle step runs every track case on the same profile pair: two builds a step
    /// (one per car) instead of one per run.
    pub fn build(
        wheel: (&[f64], &[f64]),
        rail: (&[f64], &[f64]),
        mounting: Mounting,
        y_max: f64,
        dy: f64,
        poisson: f64,
    ) -> Result<Self, VehicleError> {
        let m = mounting;
        let scalars = [
            m.nominal_radius,
            m.flange_back,
            m.taping_line_offset,
            m.gauge,
            m.gauge_depth,
            m.inclination,
            y_max,
            dy,
            poisson,
        ];
        let key: Vec<u64> = [wheel.0, wheel.1, rail.0, rail.1, &scalars[..]]
            .iter()
            .flat_map(|part| {
                std::iter::once(part.len() as u64).chain(part.iter().map(|v| v.to_bits()))
            })
            .collect();
        let memo = MEMO.get_or_init(|| Mutex::new(VecDeque::new()));
        // A poisoned lock only means another thread panicked while holding it: the
        // entries themselves are whole (each is pushed after its build).
        let found = memo
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, t)| t.clone());
        if let Some(t) = found {
            return Ok(t);
        }
        crate::positive("y_max", y_max)?;
        crate::positive("dy", dy)?;
        let geom = ContactGeometry::new(wheel.0, wheel.1, rail.0, rail.1, mounting)
            .map_err(|e| model_error(format!("contact geometry: {e}")))?;
        let table = Self::tabulate(&geom, mounting.nominal_radius, y_max, dy, poisson)?;
        let mut entries = memo.lock().unwrap_or_else(|e| e.into_inner());
        entries.push_back((key, table.clone()));
        while entries.len() > TABLE_MEMO {
            entries.pop_front();
        }
        Ok(table)
    }

    /// Tabulates `geom` (see [`ContactTable::build`]).
    fn tabulate(
        geom: &ContactGeometry,
        nominal_radius: f64,
        y_max: f64,
        dy: f64,
        poisson: f64,
    ) -> Result<Self, VehicleError> {
        let n = (2.0 * y_max / dy).round() as usize + 1;
        if !(3..=100_000).contains(&n) {
            return Err(VehicleError::InvalidArgument {
                name: "dy",
                value: dy,
                reason: "the table needs 3 to 100000 lateral positions",
            });
        }
        let ys: Vec<f64> = (0..n).map(|i| -y_max + i as f64 * dy).collect();
        // Each position on its own: a worn profile may have no contact (the wheel off the
        // rail head) towards the ends of the range; the table then covers the contiguous
        // range around the centre where the geometry solves, and beyond it the wheelset
        // counts as derailed.
        let solved: Vec<_> = ys.iter().map(|&y| geom.solve(y, 0.0)).collect();
        let centre = n / 2;
        if let Err(e) = &solved[centre] {
            return Err(model_error(format!(
                "contact table at the centred wheelset: {e}"
            )));
        }
        let lo = (0..=centre)
            .rev()
            .take_while(|&i| solved[i].is_ok())
            .last()
            .unwrap_or(centre);
        let hi = (centre..n)
            .take_while(|&i| solved[i].is_ok())
            .last()
            .unwrap_or(centre);
        if (ys[hi] - ys[lo]) < MIN_TABLE_SPAN {
            return Err(model_error(format!(
                "contact table: the geometry solves only from y = {:.2} to {:.2} mm",
                ys[lo] * 1e3,
                ys[hi] * 1e3
            )));
        }
        let rows: Vec<_> = solved[lo..=hi]
            .iter()
            .filter_map(|r| r.as_ref().ok())
            .copied()
            .collect();
        let n = rows.len();
        let elastic = Elastic::default();
        let mut data: [[Vec<f64>; 2]; 2] =
            std::array::from_fn(|_| std::array::from_fn(|_| vec![0.0; n * FIELDS]));
        for (i, row) in rows.iter().enumerate() {
            for (side, per_side) in data.iter_mut().enumerate() {
                for (contact, values) in per_side.iter_mut().enumerate() {
                    let point = if contact == 0 {
                        Some(row.primary[side])
                    } else {
                        row.second[side]
                    };
                    let out = &mut values[i * FIELDS..(i + 1) * FIELDS];
                    let Some(p) = point else {
                        out[F_GAP] = f64::INFINITY;
                        continue;
                    };
                    let shape = HertzShape::new(p.curvature_a, p.curvature_b, &elastic)
                        .map_err(|e| model_error(format!("Hertz shape at y = {}: {e}", row.y)))?;
                    let arm = p.track_y - row.y;
                    out[F_H] = row.z + arm * row.roll;
                    out[F_ARM] = arm;
                    out[F_R] = p.rolling_radius;
                    out[F_GAMMA] = p.contact_angle;
                    out[F_A] = shape.a_coef;
                    out[F_B] = shape.b_coef;
                    out[F_C] = shape.approach_coef;
                    out[F_WY] = p.wheel_y;
                    out[F_GAP] = if contact == 0 { 0.0 } else { p.gap };
                    let k = kalker_coefficients(shape.a_coef, shape.b_coef, poisson)
                        .map_err(|e| model_error(format!("Kalker coefficients: {e}")))?;
                    out[F_C11] = k.c11;
                    out[F_C22] = k.c22;
                    out[F_C23] = k.c23;
                }
            }
        }
        for side in &mut data {
            fade_in_second_contacts(&mut side[1], n, dy);
        }
        Ok(Self {
            y0: ys[lo],
            dy,
            n,
            data,
            nominal_radius,
        })
    }

    /// Nominal rolling radius r0 (m).
    pub fn nominal_radius(&self) -> f64 {
        self.nominal_radius
    }

    /// Smallest |y| at an end of the table (m).
    pub fn y_max(&self) -> f64 {
        (-self.y0).min(self.y0 + self.dy * (self.n - 1) as f64)
    }

    /// Rigid wheel-plane height, contact angle and Hertz approach coefficient of the left
    /// wheel's primary contact at the centred position (`None` if 0 is off the table).
    pub fn centre(&self) -> Option<(f64, f64, f64)> {
        self.lookup(0, 0, 0.0).map(|f| (f[F_H], f[F_GAMMA], f[F_C]))
    }

    /// Interpolated fields of one side and contact at lateral displacement `y`; `None`
    /// outside the table (a derailed wheelset).
    fn lookup(&self, side: usize, contact: usize, y: f64) -> Option<[f64; FIELDS]> {
        let t = (y - self.y0) / self.dy;
        if !(t >= 0.0 && t <= (self.n - 1) as f64) {
            return None;
        }
        let i = (t as usize).min(self.n - 2);
        let f = t - i as f64;
        let d = &self.data[side][contact];
        let (lo, hi) = (
            &d[i * FIELDS..(i + 1) * FIELDS],
            &d[(i + 1) * FIELDS..(i + 2) * FIELDS],
        );
        let mut out = [0.0; FIELDS];
        if contact == 1 && (lo[F_GAP].is_infinite() || hi[F_GAP].is_infinite()) {
            // A second contact exists only where both neighbours have one.
            out[F_GAP] = f64::INFINITY;
            return Some(out);
        }
        for k in 0..FIELDS {
            out[k] = lo[k] + f * (hi[k] - lo[k]);
        }
        Some(out)
    }
}

/// Lateral travel over which a second contact fades in from where the table first
/// finds it (m). A second local minimum of the gap appears with a finite gap; were it
/// taken at once, its force would jump in as soon as that gap is below the wheel's
/// elastic approach. Assumption: over 0.2 mm of travel the gap is raised by up to
/// [`SECOND_CONTACT_FADE_GAP`], so the second contact closes gradually.
pub const SECOND_CONTACT_FADE: f64 = 2e-4;
/// Gap added at the first point of a second contact's range (m), fading linearly to 0.
pub const SECOND_CONTACT_FADE_GAP: f64 = 5e-4;

/// Raises the gaps of the second contacts near both ends of each range where they exist.
fn fade_in_second_contacts(d: &mut [f64], n: usize, dy: f64) {
    let exists: Vec<bool> = (0..n).map(|i| d[i * FIELDS + F_GAP].is_finite()).collect();
    let width = SECOND_CONTACT_FADE / dy;
    for i in 0..n {
        if !exists[i] {
            continue;
        }
        // Distance (in grid steps) to the nearest point without a second contact.
        let mut dist = f64::INFINITY;
        for j in (0..i).rev() {
            if !exists[j] {
                dist = (i - j) as f64;
                break;
            }
        }
        for (j, &e) in exists.iter().enumerate().skip(i + 1) {
            if !e {
                dist = dist.min((j - i) as f64);
                break;
            }
        }
        if dist < width {
            d[i * FIELDS + F_GAP] += SECOND_CONTACT_FADE_GAP * (1.0 - dist / width);
        }
    }
}

fn model_error(message: String) -> VehicleError {
    VehicleError::Model { t: 0.0, message }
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
