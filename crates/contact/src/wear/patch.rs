//! One contact patch: the settings, the sample and its wear, and the kernel that the
//! slip models fill (`fastsim_slip`, `carter`) and [`finish`] turns into depths.

use super::*;

/// Model settings shared by all samples: wear law, hardness and FASTSIM's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WearSettings {
    /// The wear law.
    pub law: WearLaw,
    /// Hardness of the wheel, Pa (Archard's H and the K1 threshold of the map).
    pub hardness: f64,
    /// Coefficient of friction.
    pub mu: f64,
    /// Combined shear modulus, Pa.
    pub shear_modulus: f64,
    /// Combined Poisson's ratio.
    pub poisson: f64,
    /// FASTSIM's traction bound (its shape along each strip; the pressure is the Hertz
    /// ellipse's or, on a non-elliptic patch, the patch's own).
    pub bound: TractionBound,
    /// FASTSIM's grid.
    pub grid: Grid,
    /// How the slip is read (region of the map and sliding distance).
    pub slip_model: SlipModel,
}

/// How the wear model reads the slip of the patch: the slip velocity that selects the
/// region of Jendel's map and the sliding distance Archard's law takes.
///
/// Checked against Kalker's exact theory (CONTACT, fine grid; VALIDATION.md): only
/// [`SlipModel::Carter`] follows it over the creepages of a running car; the others are
/// kept as labelled alternatives.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SlipModel {
    /// Each strip's slip from the exact 2-D (Carter) solution of the strip, its frictional
    /// work from the 3-D creep forces (see [`carter_strip`]): the slip velocities of the
    /// exact theory, which near the trailing edge are many times the rigid slip and grow
    /// as the square root of the creepage, without FASTSIM's release slip.
    #[default]
    Carter,
    /// FASTSIM's slip for the sliding distance, the rigid slip velocity
    /// `V |(xi - phi y, eta + phi x)|` at the cell (the surfaces' relative velocity) for
    /// the region.
    Rigid,
    /// FASTSIM's local slip velocity `V |s|` for both. FASTSIM's slip in the slip zone
    /// includes the release of the elastic displacement as the traction follows its
    /// falling bound, `L dg/dx`, about `16 mu p0 / (3 C11 G)` (5e-3 at tread loads) near
    /// the trailing edge whatever the creepage: at 300 km/h about 0.4 m/s, in the map's
    /// K3 region even at creepages of 1e-4.
    Local,
    /// The rigid slip for both, over the cells FASTSIM finds sliding (`|w| dx` instead of
    /// FASTSIM's `|s| dx`): without the release slip, which at small creepage dominates
    /// FASTSIM's sliding distance.
    RigidSliding,
}

/// Exponent of the lateral scaling `(a_j / a)^n` of each strip's 2-D slip in
/// [`SlipModel::Carter`]. FITTED: the 2-D solution of a strip puts its largest slip,
/// at the trailing edge, at `2 sqrt(xi xi_sat,j)`, which falls across the patch as
/// `(a_j / a)^(1/2)`; in Kalker's exact 3-D solution it falls as `a_j / a` (CONTACT,
/// a/b = 1.5, xi = 3.7e-4, 40 strips: 0.292 m/s on the centre line, 0.147 m/s at
/// y = 0.83 b, 0.065 m/s at 0.98 b), the short strips near the lateral edges being held
/// by their longer neighbours. The exponent 1/2 makes the one follow the other; it was
/// read off that one lateral distribution of the largest slip, not off any wear figure.
pub const CARTER_LATERAL_EXPONENT: f64 = 0.5;

impl WearSettings {
    /// Check every scalar (the grid is re-validated).
    pub fn validate(&self) -> Result<()> {
        positive("hardness", self.hardness)?;
        positive("friction", self.mu)?;
        positive("shear_modulus", self.shear_modulus)?;
        poisson("poisson", self.poisson)?;
        Grid::new(self.grid.nx, self.grid.ny)?;
        if let WearLaw::Archard(map) = &self.law {
            map.validate()?;
        }
        Ok(())
    }
}

/// One contact sample: Hertz ellipse, normal force, creepages and rolling speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchSample {
    /// Semi-axis along the rolling direction, m.
    pub a: f64,
    /// Lateral semi-axis, m.
    pub b: f64,
    /// Normal force, N.
    pub normal_force: f64,
    /// Longitudinal creepage.
    pub xi: f64,
    /// Lateral creepage.
    pub eta: f64,
    /// Spin creepage, rad/m.
    pub phi: f64,
    /// Rolling speed V, m/s (turns FASTSIM's slip into slip velocity for the wear map).
    pub speed: f64,
}

/// The wear of one contact patch.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PatchWear {
    /// Lateral position of each strip centre in the contact frame, m (from -b to +b).
    pub y: Vec<f64>,
    /// Width of every strip, m (`2b / ny`).
    pub dy: f64,
    /// Depth removed from the tread by one passage through the patch, per strip, m.
    pub depth: Vec<f64>,
    /// Wear volume per metre rolled, m³/m: `Σ_j depth_j dy`.
    pub volume_rate: f64,
    /// Wear volume of one passage, m³: the volume removed while the wheel rolls the patch
    /// length 2a, `2a · volume_rate` (for uniform sliding this is Archard's K N D / H with
    /// D = |slip| 2a the sliding distance of a point crossing the patch).
    pub volume: f64,
    /// Contact patch energy (paper Eq. 4, magnitudes), N.
    pub energy: f64,
    /// FASTSIM's creep forces on the wheel.
    pub forces: CreepForces,
}

/// Totals of one patch computed into caller-owned strip buffers.
#[derive(Debug, Clone, Copy)]
pub(super) struct PatchTotals {
    pub(super) forces: CreepForces,
    pub(super) energy: f64,
    pub(super) volume_rate: f64,
}

/// The FASTSIM problem of a sample (validating it).
pub(super) fn problem(s: &PatchSample, set: &WearSettings) -> Result<Problem> {
    positive("speed", s.speed)?;
    Problem::new(&FastsimInput {
        a: s.a,
        b: s.b,
        normal_force: s.normal_force,
        xi: s.xi,
        eta: s.eta,
        phi: s.phi,
        mu: set.mu,
        shear_modulus: set.shear_modulus,
        poisson: set.poisson,
        bound: set.bound,
    })
}

/// Caller-owned buffers of the kernel, one set per thread or task: allocation-free reuse.
#[derive(Debug, Clone, Default)]
pub(super) struct Scratch {
    /// Per-strip passage depth (the result).
    pub(super) depth: Vec<f64>,
    /// FASTSIM's cell fields (index `j nx + i`): traction and slip.
    pub(super) px: Vec<f64>,
    pub(super) py: Vec<f64>,
    pub(super) sx: Vec<f64>,
    pub(super) sy: Vec<f64>,
    /// Per-strip slip state of the tail recursion.
    pub(super) tail_slip: Vec<bool>,
    /// Archard: per-strip passage depth per region of the map with K = 1 (index
    /// `4 j + region`), from which any map with the same boundaries follows linearly.
    pub(super) regions: Vec<f64>,
    /// Per-strip frictional work of FASTSIM's tractions, `-Σ_i (p_i · w_i) dA_i` (J/m).
    pub(super) work: Vec<f64>,
    /// A non-elliptic patch's strips (`shape`): their geometry, peak pressures and
    /// lateral offsets along the profile from the pressure centre.
    pub(super) strips: Vec<crate::fastsim::Strip>,
    pub(super) pressure: Vec<f64>,
    pub(super) offset: Vec<f64>,
}

impl Scratch {
    pub(super) fn new(grid: Grid) -> Self {
        let n = grid.cells();
        Self {
            depth: vec![0.0; grid.ny],
            px: vec![0.0; n],
            py: vec![0.0; n],
            sx: vec![0.0; n],
            sy: vec![0.0; n],
            tail_slip: vec![false; grid.ny],
            regions: vec![0.0; 4 * grid.ny],
            work: vec![0.0; grid.ny],
            strips: vec![crate::fastsim::Strip::default(); grid.ny],
            pressure: vec![0.0; grid.ny],
            offset: vec![0.0; grid.ny],
        }
    }
}

/// The wear kernel: per-strip passage depth into `scratch.depth` (and the region depths
/// into `scratch.regions`). Allocation-free.
pub(super) fn patch_into(
    p: &Problem,
    speed: f64,
    set: &WearSettings,
    quad: &Quadrature,
    scratch: &mut Scratch,
) -> Result<PatchTotals> {
    let forces = match set.slip_model {
        SlipModel::Carter => carter_into(p, speed, set, quad, scratch)?,
        _ => fastsim_slip_into(p, speed, set, quad, scratch)?,
    };
    finish(p, set, quad, scratch, forces)
}

/// Depths from Pa m to m (Archard), or the USFD volume spread over the strips (T-gamma);
/// the patch's totals. The strips are `quad.ny` of width `2 p.b / ny` (so a non-elliptic
/// patch's problem has the ellipse of its width).
pub(super) fn finish(
    p: &Problem,
    set: &WearSettings,
    quad: &Quadrature,
    scratch: &mut Scratch,
    forces: CreepForces,
) -> Result<PatchTotals> {
    let ny = quad.ny;
    let dy = 2.0 * p.b / ny as f64;
    let (depth, regions) = (&mut scratch.depth[..ny], &mut scratch.regions[..4 * ny]);
    let h = set.hardness;
    let energy = patch_energy(&forces, p.xi, p.eta, p.phi);
    let volume_rate = match set.law {
        WearLaw::Archard(_) => {
            let inv_h = 1.0 / h;
            let mut sum = 0.0;
            for d in depth.iter_mut() {
                *d *= inv_h; // Pa m / Pa = m
                sum += *d;
            }
            for r in regions.iter_mut() {
                *r *= inv_h;
            }
            sum * dy
        }
        WearLaw::TGamma => {
            // Contact area A = πab, m²; in mm² (the USFD function's unit): x 1e6.
            let area_mm2 = PI * p.a * p.b * 1e6;
            // Tγ / A in N/mm²; the rate in µg per metre rolled per mm² of contact.
            let rate = usfd_wear_rate(energy / area_mm2);
            // Mass per metre rolled: µg/m = 1e-9 kg/m; volume per metre rolled (m³/m)
            // dividing by the density (kg/m³).
            let volume_rate = rate * area_mm2 * 1e-9 / STEEL_DENSITY;
            // `depth` holds each strip's frictional work: scale it so that
            // Σ_j depth_j dy = volume_rate.
            let total: f64 = depth.iter().sum::<f64>() * dy;
            if total > 0.0 && volume_rate > 0.0 {
                let scale = volume_rate / total;
                for d in depth.iter_mut() {
                    *d *= scale;
                }
                volume_rate
            } else {
                depth.fill(0.0);
                0.0
            }
        }
    };
    if !(volume_rate.is_finite() && energy.is_finite()) {
        return Err(ContactError::OutOfRange {
            what: "wear",
            reason: "the inputs overflow double precision: check their units and magnitudes",
        });
    }
    Ok(PatchTotals {
        forces,
        energy,
        volume_rate,
    })
}

/// The wear of one contact patch (N > 0): per-strip depth of one passage, wear volume and
/// contact patch energy.
///
/// Errors name the offending argument (`a`, `b`, `normal_force`, `xi`, `eta`, `phi`,
/// `speed`, or a setting).
pub fn patch_wear(sample: &PatchSample, settings: &WearSettings) -> Result<PatchWear> {
    settings.validate()?;
    let p = problem(sample, settings)?;
    let quad = Quadrature::new(settings.grid, settings.bound);
    let ny = settings.grid.ny;
    let mut scratch = Scratch::new(settings.grid);
    let t = patch_into(&p, sample.speed, settings, &quad, &mut scratch)?;
    let dy = 2.0 * p.b / ny as f64;
    let y = (0..ny)
        .map(|j| p.b * (-1.0 + (2 * j + 1) as f64 / ny as f64))
        .collect();
    Ok(PatchWear {
        y,
        dy,
        depth: scratch.depth,
        volume_rate: t.volume_rate,
        volume: t.volume_rate * 2.0 * p.a,
        energy: t.energy,
        forces: t.forces,
    })
}
