//! The contact table: the rigid contact geometry of a profile pair on a grid of lateral
//! displacements, with the Hertz shape of every contact, built once per profile pair.

use super::nonhertzian;
use super::*;
use railwear_contact::wear::PatchShape;
use railwear_contact::{
    kalker_coefficients, ContactGeometry, Elastic, HertzShape, Mounting, WheelsetContact,
};
use rayon::prelude::*;
use std::collections::VecDeque;
use std::sync::{Mutex, OnceLock};

/// How many built contact tables [`ContactTable::build`] keeps (a cycle step
/// needs one per car).
pub const TABLE_MEMO: usize = 4;

/// The contact tables built last, with their inputs as bits.
type Memo = Mutex<VecDeque<(Vec<u64>, ContactTable)>>;
static MEMO: OnceLock<Memo> = OnceLock::new();
/// Held while a table is built.
static BUILDING: Mutex<()> = Mutex::new(());

/// Least lateral range the contact table must cover (m): 2 x 8 mm, beyond the tread
/// motions of running, up to the flange.
const MIN_TABLE_SPAN: f64 = 0.016;

/// Number of tabulated quantities per side, contact and grid point.
pub(super) const FIELDS: usize = 12;
/// Field indices.
pub(super) const F_H: usize = 0; // rigid wheel-plane height (m)
pub(super) const F_ARM: usize = 1; // lateral arm of the contact from the wheelset centre (m)
pub(super) const F_R: usize = 2; // rolling radius (m)
pub(super) const F_GAMMA: usize = 3; // contact angle (rad, positive towards the flange)
pub(super) const F_A: usize = 4; // Hertz a / N^(1/3)
pub(super) const F_B: usize = 5; // Hertz b / N^(1/3)
pub(super) const F_C: usize = 6; // Hertz approach / N^(2/3)
pub(super) const F_WY: usize = 7; // contact position on the wheel profile (m)
pub(super) const F_GAP: usize = 8; // vertical gap (0 primary; second contact's clearance, inf if none)
pub(super) const F_C11: usize = 9; // Kalker's C11, C22, C23 for the entry's b/a
pub(super) const F_C22: usize = 10;
pub(super) const F_C23: usize = 11;

/// How the table turns the rigid contact geometry into contacts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactModel {
    /// A Hertz ellipse at each rigid contact point, from the profiles' curvatures there.
    Hertz,
    /// The non-Hertzian patches of the profiles' overlap (Kik–Piotrowski, see
    /// [`railwear_contact::nonhertz`]) under `reference_load` per wheel (N), each entered
    /// as its equivalent contact: placed at its pressure centre, in its tangent plane,
    /// with the ellipse of its area and width and a force–approach law through its
    /// solution (see [`super::nonhertzian`]).
    KikPiotrowski {
        /// Load per wheel at which the patches are solved, N.
        reference_load: f64,
    },
}

/// Rigid contact geometry of one profile pair, tabulated for the time loop.
#[derive(Debug, Clone)]
pub struct ContactTable {
    y0: f64,
    dy: f64,
    n: usize,
    /// [side][contact] -> n * FIELDS values.
    data: [[Vec<f64>; 2]; 2],
    nominal_radius: f64,
    /// The non-Hertzian patches' shapes at the reference load, row-major
    /// ([row][side][contact]); empty for Hertz.
    shapes: Vec<PatchShape>,
}

impl ContactTable {
    /// Builds the table for the wheel and rail profiles (points in metres, the geometry
    /// crate's conventions) on `mounting`, over lateral displacements from -`y_max` to
    /// `y_max` in steps of `dy` (m), for steel of Poisson's ratio `poisson` (Kalker's
    /// coefficients are tabulated too: they depend on the ellipse's b/a only), with the
    /// contact `model`'s patches.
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
        model: ContactModel,
    ) -> Result<Self, VehicleError> {
        let m = mounting;
        let (model_code, reference_load) = match model {
            ContactModel::Hertz => (0.0, 0.0),
            ContactModel::KikPiotrowski { reference_load } => {
                crate::positive("reference_load", reference_load)?;
                (1.0, reference_load)
            }
        };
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
            model_code,
            reference_load,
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
        let found = || {
            memo.lock()
                .unwrap_or_else(|e| e.into_inner())
                .iter()
                .find(|(k, _)| *k == key)
                .map(|(_, t)| t.clone())
        };
        if let Some(t) = found() {
            return Ok(t);
        }
        // One build at a time (each runs its rows in parallel): cases of one step that
        // start together then wait for the first one's table instead of building it
        // again.
        let _building = BUILDING.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(t) = found() {
            return Ok(t);
        }
        crate::positive("y_max", y_max)?;
        crate::positive("dy", dy)?;
        let geom = ContactGeometry::new(wheel.0, wheel.1, rail.0, rail.1, mounting)
            .map_err(|e| model_error(format!("contact geometry: {e}")))?;
        let table = Self::tabulate(&geom, mounting.nominal_radius, y_max, dy, poisson, model)?;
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
        model: ContactModel,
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
        let solved: Vec<_> = ys.par_iter().map(|&y| geom.solve(y, 0.0)).collect();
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
        let elastic = Elastic::default();
        // Entries row by row; the non-Hertzian ones in parallel (a patch solve per wheel
        // and row), over the contiguous range around the centre where they solve.
        let (rows, entries, shapes): (Vec<WheelsetContact>, Vec<Entries>, Vec<PatchShape>) =
            match model {
                ContactModel::Hertz => {
                    let e = rows
                        .iter()
                        .map(|row| hertz_entries(row, poisson, &elastic))
                        .collect::<Result<Vec<_>, _>>()?;
                    (rows, e, Vec::new())
                }
                ContactModel::KikPiotrowski { reference_load } => {
                    let solved: Vec<_> = rows
                        .par_iter()
                        .map(|row| {
                            nonhertzian::entries(geom, row, reference_load, poisson, &elastic)
                        })
                        .collect();
                    let c = rows
                        .iter()
                        .position(|r| r.y >= 0.0)
                        .unwrap_or(rows.len() / 2);
                    if let Err(e) = &solved[c] {
                        return Err(model_error(format!(
                            "non-Hertzian contact table at the centred wheelset: {e}"
                        )));
                    }
                    let lo = (0..=c)
                        .rev()
                        .take_while(|&i| solved[i].is_ok())
                        .last()
                        .unwrap_or(c);
                    let hi = (c..rows.len())
                        .take_while(|&i| solved[i].is_ok())
                        .last()
                        .unwrap_or(c);
                    if rows[hi].y - rows[lo].y < MIN_TABLE_SPAN {
                        let why = [lo.checked_sub(1), Some(hi + 1)]
                            .into_iter()
                            .flatten()
                            .find_map(|i| solved.get(i).and_then(|r| r.as_ref().err()))
                            .cloned()
                            .unwrap_or_default();
                        return Err(model_error(format!(
                            "non-Hertzian contact table: the patches solve only from y = {:.2} to \
                         {:.2} mm ({why})",
                            rows[lo].y * 1e3,
                            rows[hi].y * 1e3
                        )));
                    }
                    let kept: Vec<_> = solved[lo..=hi]
                        .iter()
                        .filter_map(|r| r.as_ref().ok())
                        .collect();
                    let e = kept.iter().map(|(e, _)| *e).collect();
                    let shapes = kept
                        .iter()
                        .flat_map(|(_, s)| s.iter().flatten().copied())
                        .collect();
                    (rows[lo..=hi].to_vec(), e, shapes)
                }
            };
        let n = rows.len();
        let mut data: [[Vec<f64>; 2]; 2] =
            std::array::from_fn(|_| std::array::from_fn(|_| vec![0.0; n * FIELDS]));
        for (i, e) in entries.iter().enumerate() {
            for (side, per_side) in data.iter_mut().enumerate() {
                for (contact, values) in per_side.iter_mut().enumerate() {
                    values[i * FIELDS..(i + 1) * FIELDS].copy_from_slice(&e[side][contact]);
                }
            }
        }
        for side in &mut data {
            fade_in_second_contacts(&mut side[1], n, dy);
        }
        Ok(Self {
            y0: rows[0].y,
            dy,
            n,
            data,
            nominal_radius,
            shapes,
        })
    }

    /// First lateral displacement, spacing (m) and number of the table's rows.
    pub fn rows(&self) -> (f64, f64, usize) {
        (self.y0, self.dy, self.n)
    }

    /// The non-Hertzian patches' shapes at the reference load, [row][side][contact]
    /// row-major (4 per row; load 0 where the row has no such contact); empty for Hertz.
    pub fn shapes(&self) -> &[PatchShape] {
        &self.shapes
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
    pub(super) fn lookup(&self, side: usize, contact: usize, y: f64) -> Option<[f64; FIELDS]> {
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

/// Table entries of one row: [side][contact] fields.
pub(super) type Entries = [[[f64; FIELDS]; 2]; 2];

/// The Hertz entries of a solved row: each rigid contact point with its Hertz shape.
fn hertz_entries(
    row: &WheelsetContact,
    poisson: f64,
    elastic: &Elastic,
) -> Result<Entries, VehicleError> {
    let mut e: Entries = [[[0.0; FIELDS]; 2]; 2];
    for (side, per_side) in e.iter_mut().enumerate() {
        for (contact, out) in per_side.iter_mut().enumerate() {
            let point = if contact == 0 {
                Some(row.primary[side])
            } else {
                row.second[side]
            };
            let Some(p) = point else {
                out[F_GAP] = f64::INFINITY;
                continue;
            };
            let shape = HertzShape::new(p.curvature_a, p.curvature_b, elastic)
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
    Ok(e)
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

pub(super) fn model_error(message: String) -> VehicleError {
    VehicleError::Model { t: 0.0, message }
}
