//! Kalker's FASTSIM: the simplified theory of rolling contact on an elliptic patch.
//!
//! Kalker (1982), "A fast algorithm for the simplified theory of rolling contact",
//! Vehicle System Dynamics 11, 1-13; Kalker (1990) ch. 3.
//!
//! # Conventions (Kalker's)
//! - x along the rolling direction, y lateral, z the inward normal of body 1 (the wheel).
//!   The material flows through the patch from the leading edge x = +a(y) to the trailing
//!   edge x = -a(y).
//! - Creepages ξ (longitudinal), η (lateral) are dimensionless; the spin creepage φ is in
//!   rad/m. The rigid slip is w = (ξ - φ y, η + φ x).
//! - Tractions p and forces F are those acting on body 1. In the linear (all-stick) limit
//!   Fx = -G a b C11 ξ and Fy = -G a b C22 η - G (ab)^1.5 C23 φ.
//! - The spin moment is Mz = ∫ (x py - y px) dA.
//!
//! # The three flexibilities
//! L1 = 8a/(3 C11 G), L2 = 8a/(3 C22 G), L3 = π a sqrt(a/b)/(4 C23 G), so that the
//! all-stick solution reproduces Kalker's linear theory exactly for every combination of
//! creepages. In sliding cells the traction is scaled back to the bound, and the excess
//! traction increment is turned into slip with the local flexibility L(x, y) = |w| / |r|,
//! the rigid slip over the stick traction rate r = (ξ/L1 - φy/L3, η/L2 + φx/L3) there: L1,
//! L2 or L3 for each pure creepage, and in full sliding the slip is the rigid slip for any
//! combination (Kalker's single weighted L = (L1|ξ| + L2|η| + L3 c|φ|)/|(ξ, η, cφ)| gives
//! |ξ| + |η| instead of |w| when L1 = L2). L is kept within [min Li, max Li], where the
//! rate nearly vanishes.
//!
//! # Discretisation
//! `ny` strips of equal width across the patch; each strip of half-length a(y) carries `nx`
//! cells of equal length, values at cell centres. The traction is integrated exactly
//! between centres (the rigid-slip rate is linear in x). The traction bound is normalised on
//! the discrete grid so that it integrates to exactly μN: full sliding gives |F| = μN and
//! |F| <= μN always holds, at every grid size.

use crate::error::{finite, poisson, positive, ContactError, Result};
use crate::kalker::coefficients_for_ratio;
use std::f64::consts::PI;

/// Largest grid dimension accepted.
pub const MAX_GRID: usize = 10_000;
/// Largest number of cells accepted (1000 x 1000 is far past convergence; the cell fields
/// of larger grids would take gigabytes).
pub const MAX_CELLS: usize = 1_000_000;

/// Shape of the traction bound μ p(x, y).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TractionBound {
    /// Kalker's choice for FASTSIM: μ 2N/(πab) (1 - x²/a² - y²/b²).
    #[default]
    Parabolic,
    /// The Hertz pressure: μ 3N/(2πab) sqrt(1 - x²/a² - y²/b²).
    Elliptic,
}

/// Grid of the FASTSIM discretisation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Grid {
    /// Cells along the rolling direction in each strip.
    pub nx: usize,
    /// Strips across the patch.
    pub ny: usize,
}

impl Grid {
    /// A grid, validated (1 <= nx, ny <= [`MAX_GRID`]).
    pub fn new(nx: usize, ny: usize) -> Result<Self> {
        for (name, n) in [("nx", nx), ("ny", ny)] {
            if n == 0 || n > MAX_GRID {
                return Err(ContactError::InvalidArgument {
                    name,
                    value: n as f64,
                    reason: "grid size must lie in 1..=10000",
                });
            }
        }
        if nx * ny > MAX_CELLS {
            return Err(ContactError::InvalidArgument {
                name: "nx",
                value: (nx * ny) as f64,
                reason: "nx * ny must not exceed 1,000,000 cells",
            });
        }
        Ok(Self { nx, ny })
    }

    /// Number of cells.
    pub fn cells(&self) -> usize {
        self.nx * self.ny
    }
}

/// One contact for FASTSIM.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FastsimInput {
    /// Semi-axis along the rolling direction, m.
    pub a: f64,
    /// Lateral semi-axis, m.
    pub b: f64,
    /// Normal force, N.
    pub normal_force: f64,
    /// Longitudinal creepage ξ.
    pub xi: f64,
    /// Lateral creepage η.
    pub eta: f64,
    /// Spin creepage φ, rad/m.
    pub phi: f64,
    /// Coefficient of friction μ.
    pub mu: f64,
    /// Combined shear modulus G, Pa.
    pub shear_modulus: f64,
    /// Combined Poisson's ratio ν (selects Kalker's coefficients).
    pub poisson: f64,
    /// Shape of the traction bound.
    pub bound: TractionBound,
}

/// Total creep forces on body 1.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CreepForces {
    /// Longitudinal force, N.
    pub fx: f64,
    /// Lateral force, N.
    pub fy: f64,
    /// Spin moment about the contact normal, N m.
    pub mz: f64,
}

/// Per-cell results, stored strip by strip: index `j * nx + i`, strip `j` from y = -b to
/// y = +b, cell `i` from the leading edge to the trailing edge.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CellFields {
    /// Cells along x.
    pub nx: usize,
    /// Strips along y.
    pub ny: usize,
    /// Cell-centre x, m.
    pub x: Vec<f64>,
    /// Cell-centre y, m.
    pub y: Vec<f64>,
    /// Cell area, m².
    pub area: Vec<f64>,
    /// Traction px on body 1, Pa.
    pub px: Vec<f64>,
    /// Traction py on body 1, Pa.
    pub py: Vec<f64>,
    /// Slip sx of body 1 relative to body 2 (dimensionless: slip velocity / rolling speed).
    pub sx: Vec<f64>,
    /// Slip sy (dimensionless).
    pub sy: Vec<f64>,
    /// True where the cell slides.
    pub slip: Vec<bool>,
}

impl CellFields {
    /// Buffers for one grid, to be reused across calls.
    pub fn new(grid: Grid) -> Self {
        let n = grid.cells();
        Self {
            nx: grid.nx,
            ny: grid.ny,
            x: vec![0.0; n],
            y: vec![0.0; n],
            area: vec![0.0; n],
            px: vec![0.0; n],
            py: vec![0.0; n],
            sx: vec![0.0; n],
            sy: vec![0.0; n],
            slip: vec![false; n],
        }
    }

    fn resize(&mut self, grid: Grid) {
        let n = grid.cells();
        self.nx = grid.nx;
        self.ny = grid.ny;
        for v in [
            &mut self.x,
            &mut self.y,
            &mut self.area,
            &mut self.px,
            &mut self.py,
            &mut self.sx,
            &mut self.sy,
        ] {
            v.resize(n, 0.0);
        }
        self.slip.resize(n, false);
    }
}

/// One strip across a patch for [`Problem::sweep_strips`].
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Strip {
    /// Lateral position of the strip's centre line, m.
    pub y: f64,
    /// Half-length along the rolling direction, m.
    pub half_length: f64,
    /// Width, m.
    pub width: f64,
    /// Traction bound at the strip's middle (x = 0), Pa.
    pub bound_peak: f64,
}

/// The state of one cell handed to a visitor during the sweep.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Cell {
    pub x: f64,
    pub y: f64,
    pub area: f64,
    pub px: f64,
    pub py: f64,
    /// Traction excess p - t over the trial traction (0 in stick), Pa.
    pub ex: f64,
    pub ey: f64,
    /// Midpoint and length of the interval from the previous cell, m.
    pub xm: f64,
    pub step: f64,
    pub slip: bool,
    /// Strip index j.
    pub strip: usize,
}

/// Validated, pre-processed FASTSIM problem.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Problem {
    pub a: f64,
    pub b: f64,
    pub normal_force: f64,
    pub xi: f64,
    pub eta: f64,
    pub phi: f64,
    pub mu: f64,
    /// 1/L1, 1/L2, 1/L3.
    pub inv_l1: f64,
    pub inv_l2: f64,
    pub inv_l3: f64,
    /// Kalker's weighted flexibility: the slip's where no creepage sets a local one.
    pub l_slip: f64,
    /// Smallest and largest of L1, L2, L3: the range of the local slip flexibility.
    pub l_min: f64,
    pub l_max: f64,
    pub bound: TractionBound,
}

impl Problem {
    /// Validate the input and compute the flexibilities.
    pub fn new(inp: &FastsimInput) -> Result<Self> {
        let a = positive("a", inp.a)?;
        let b = positive("b", inp.b)?;
        let normal_force = positive("normal_force", inp.normal_force)?;
        let xi = finite("xi", inp.xi)?;
        let eta = finite("eta", inp.eta)?;
        let phi = finite("phi", inp.phi)?;
        let mu = positive("friction", inp.mu)?;
        let g = positive("shear_modulus", inp.shear_modulus)?;
        let nu = poisson("poisson", inp.poisson)?;
        let c = coefficients_for_ratio(a / b, nu);
        let p = Self::from_coefficients(
            a,
            b,
            normal_force,
            [xi, eta, phi],
            mu,
            g,
            [c.c11, c.c22, c.c23],
            inp.bound,
        );
        // The sweep squares trial tractions, which are at most (rate x patch length): keep
        // them far from overflow so the loop needs no slower overflow-safe hypot.
        let rate = xi.abs() * p.inv_l1 + eta.abs() * p.inv_l2 + phi.abs() * (a + b) * p.inv_l3;
        let reach = rate * 2.0 * a;
        if reach.is_nan() || reach >= 1e150 {
            return Err(ContactError::OutOfRange {
                what: "FASTSIM",
                reason: "creepages and patch size overflow double precision: check their units",
            });
        }
        Ok(p)
    }

    /// Build from already validated values and Kalker coefficients.
    #[allow(clippy::too_many_arguments)]
    pub fn from_coefficients(
        a: f64,
        b: f64,
        normal_force: f64,
        creep: [f64; 3],
        mu: f64,
        g: f64,
        c: [f64; 3],
        bound: TractionBound,
    ) -> Self {
        let l1 = 8.0 * a / (3.0 * c[0] * g);
        let l2 = 8.0 * a / (3.0 * c[1] * g);
        let l3 = PI * a * (a / b).sqrt() / (4.0 * c[2] * g);
        let [xi, eta, phi] = creep;
        let cs = (a * b).sqrt();
        let norm = (xi * xi + eta * eta + cs * cs * phi * phi).sqrt();
        let l_slip = if norm > 0.0 {
            (l1 * xi.abs() + l2 * eta.abs() + l3 * cs * phi.abs()) / norm
        } else {
            l1
        };
        Self {
            a,
            b,
            normal_force,
            xi,
            eta,
            phi,
            mu,
            inv_l1: 1.0 / l1,
            inv_l2: 1.0 / l2,
            inv_l3: 1.0 / l3,
            l_slip,
            l_min: l1.min(l2).min(l3),
            l_max: l1.max(l2).max(l3),
            bound,
        }
    }

    /// Slip (sx, sy) of a cell of the sweep: its traction excess times the local
    /// flexibility over the interval (computed only for sliding cells: it costs a square
    /// root and a division).
    #[inline]
    pub fn cell_slip(&self, c: &Cell) -> (f64, f64) {
        if !c.slip {
            return (0.0, 0.0);
        }
        let k = self.slip_flexibility(c.xm, c.y) / c.step;
        (k * c.ex, k * c.ey)
    }

    /// Flexibility that turns a traction excess at (x, y) into slip: |w| / |r| (see the
    /// module documentation), within [min Li, max Li].
    #[inline]
    pub fn slip_flexibility(&self, x: f64, y: f64) -> f64 {
        let (wx, wy) = (self.xi - self.phi * y, self.eta + self.phi * x);
        let rx = self.xi * self.inv_l1 - self.phi * y * self.inv_l3;
        let ry = self.eta * self.inv_l2 + self.phi * x * self.inv_l3;
        let (w2, r2) = (wx * wx + wy * wy, rx * rx + ry * ry);
        if w2 == 0.0 {
            return self.l_slip;
        }
        // r2 = 0 with w2 > 0 gives +inf, clamped to l_max.
        (w2 / r2).sqrt().max(self.l_min).min(self.l_max)
    }

    /// Peak of the discrete traction bound, such that Σ bound · dA = μN on this grid.
    fn bound_peak(&self, grid: Grid) -> f64 {
        let (nx, ny) = (grid.nx, grid.ny);
        let mut sum_x = 0.0;
        for i in 0..nx {
            let u = 1.0 - (2 * i + 1) as f64 / nx as f64;
            let q = 1.0 - u * u;
            sum_x += match self.bound {
                TractionBound::Parabolic => q,
                TractionBound::Elliptic => q.sqrt(),
            };
        }
        let mut sum_y = 0.0;
        for j in 0..ny {
            let v = -1.0 + (2 * j + 1) as f64 / ny as f64;
            let q = 1.0 - v * v;
            sum_y += match self.bound {
                TractionBound::Parabolic => q * q.sqrt(),
                TractionBound::Elliptic => q,
            };
        }
        let shape_integral = 4.0 * self.a * self.b / (nx * ny) as f64 * sum_x * sum_y;
        self.mu * self.normal_force / shape_integral
    }

    /// The FASTSIM sweep over the Hertz ellipse's strips; `visit(index, cell)` sees every
    /// cell. Allocation-free.
    #[inline]
    pub fn sweep<V: FnMut(usize, &Cell)>(&self, grid: Grid, visit: V) -> CreepForces {
        let (nx, ny) = (grid.nx, grid.ny);
        let g0 = self.bound_peak(grid);
        let dy = 2.0 * self.b / ny as f64;
        let elliptic = self.bound == TractionBound::Elliptic;
        let strip = |j: usize| {
            let v = -1.0 + (2 * j + 1) as f64 / ny as f64;
            let qy = 1.0 - v * v;
            Strip {
                y: v * self.b,
                half_length: self.a * qy.sqrt(),
                width: dy,
                bound_peak: if elliptic { g0 * qy.sqrt() } else { g0 * qy },
            }
        };
        self.sweep_strips(ny, nx, strip, visit)
    }

    /// The FASTSIM sweep over any strips across a patch (`strips` of them, `strip(j)` the
    /// j-th, each with `nx` cells from its leading to its trailing edge), so that a
    /// non-elliptic patch runs the same recursion as the ellipse. The flexibilities are
    /// this problem's; the traction bound along a strip has the shape of
    /// [`Problem::bound`] times the strip's peak.
    ///
    /// The recursion along x is a serial dependency chain (each cell's traction needs the
    /// previous one), so [`LANES`] strips are marched side by side: their chains are
    /// independent and the processor overlaps them. The slip test is branch-free.
    #[inline]
    pub fn sweep_strips<S: Fn(usize) -> Strip, V: FnMut(usize, &Cell)>(
        &self,
        strips: usize,
        nx: usize,
        strip: S,
        mut visit: V,
    ) -> CreepForces {
        let ny = strips;
        let elliptic = self.bound == TractionBound::Elliptic;
        let (mut fx, mut fy, mut mz) = (0.0, 0.0, 0.0);
        let mut j0 = 0;
        while j0 < ny {
            let m = LANES.min(ny - j0);
            let mut y = [0.0; LANES];
            let mut aj = [0.0; LANES];
            let mut area = [0.0; LANES];
            let mut gl = [0.0; LANES];
            let mut rate_x = [0.0; LANES];
            for l in 0..LANES {
                // Lanes past the last strip repeat it; their results are discarded.
                let s = strip((j0 + l).min(ny - 1));
                y[l] = s.y;
                aj[l] = s.half_length;
                area[l] = 2.0 * aj[l] / nx as f64 * s.width;
                gl[l] = s.bound_peak;
                // Traction rate dp/d(-x) in stick; its x part is constant along a strip.
                rate_x[l] = self.xi * self.inv_l1 - self.phi * y[l] * self.inv_l3;
            }
            let mut px = [0.0; LANES];
            let mut py = [0.0; LANES];
            let mut sfx = [0.0; LANES];
            let mut sfy = [0.0; LANES];
            let mut smz = [0.0; LANES];
            let mut u_prev = 1.0;
            for i in 0..nx {
                let u = 1.0 - (2 * i + 1) as f64 / nx as f64;
                let qu = 1.0 - u * u;
                let qb = if elliptic { qu.sqrt() } else { qu };
                let du = u_prev - u;
                let um = 0.5 * (u_prev + u);
                let mut cells = [Cell::default(); LANES];
                for l in 0..LANES {
                    let x = u * aj[l];
                    let step = du * aj[l];
                    let tx = px[l] - rate_x[l] * step;
                    let ty = py[l]
                        - (self.eta * self.inv_l2 + self.phi * um * aj[l] * self.inv_l3) * step;
                    let g = gl[l] * qb;
                    let t = (tx * tx + ty * ty).sqrt();
                    // Scale back to the bound where the trial traction exceeds it.
                    let scale = if t > g { g / t } else { 1.0 };
                    px[l] = tx * scale;
                    py[l] = ty * scale;
                    sfx[l] += px[l];
                    sfy[l] += py[l];
                    smz[l] += x * py[l] - y[l] * px[l];
                    cells[l] = Cell {
                        x,
                        y: y[l],
                        area: area[l],
                        px: px[l],
                        py: py[l],
                        ex: px[l] - tx,
                        ey: py[l] - ty,
                        xm: um * aj[l],
                        step,
                        slip: scale < 1.0,
                        strip: j0 + l,
                    };
                }
                for (l, c) in cells.iter().enumerate().take(m) {
                    visit((j0 + l) * nx + i, c);
                }
                u_prev = u;
            }
            for l in 0..m {
                fx += sfx[l] * area[l];
                fy += sfy[l] * area[l];
                mz += smz[l] * area[l];
            }
            j0 += m;
        }
        CreepForces { fx, fy, mz }
    }
}

/// Strips marched together in [`Problem::sweep`].
const LANES: usize = 4;

/// Creep forces by FASTSIM.
pub fn fastsim(input: &FastsimInput, grid: Grid) -> Result<CreepForces> {
    let p = Problem::new(input)?;
    let grid = Grid::new(grid.nx, grid.ny)?;
    p.sweep(grid, |_, _| {}).checked()
}

impl CreepForces {
    /// The forces, or an error where finite but extreme inputs overflowed.
    pub fn checked(self) -> Result<Self> {
        if self.fx.is_finite() && self.fy.is_finite() && self.mz.is_finite() {
            Ok(self)
        } else {
            Err(ContactError::OutOfRange {
                what: "creep forces",
                reason: "the inputs overflow double precision: check their units and magnitudes",
            })
        }
    }
}

/// Creep forces by FASTSIM, filling `fields` with the per-cell solution.
///
/// `fields` is resized to the grid if needed, so one buffer serves many calls.
pub fn fastsim_fields(
    input: &FastsimInput,
    grid: Grid,
    fields: &mut CellFields,
) -> Result<CreepForces> {
    let p = Problem::new(input)?;
    let grid = Grid::new(grid.nx, grid.ny)?;
    fields.resize(grid);
    let f = &mut *fields;
    p.sweep(grid, |k, c| {
        f.x[k] = c.x;
        f.y[k] = c.y;
        f.area[k] = c.area;
        f.px[k] = c.px;
        f.py[k] = c.py;
        (f.sx[k], f.sy[k]) = p.cell_slip(c);
        f.slip[k] = c.slip;
    })
    .checked()
}

/// Kalker's linear theory, the small-creepage limit of FASTSIM (and of the exact theory).
/// Its spin moment needs Kalker's C33, which is not tabulated here: `mz` is NaN.
pub fn linear_theory(input: &FastsimInput) -> Result<CreepForces> {
    let p = Problem::new(input)?;
    let c = coefficients_for_ratio(p.a / p.b, input.poisson);
    let gab = input.shear_modulus * p.a * p.b;
    Ok(CreepForces {
        fx: -gab * c.c11 * p.xi,
        fy: -gab * c.c22 * p.eta - gab * (p.a * p.b).sqrt() * c.c23 * p.phi,
        mz: f64::NAN,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base() -> FastsimInput {
        FastsimInput {
            a: 6e-3,
            b: 4e-3,
            normal_force: 80e3,
            xi: 0.0,
            eta: 0.0,
            phi: 0.0,
            mu: 0.3,
            shear_modulus: 8.2e10,
            poisson: 0.28,
            bound: TractionBound::Parabolic,
        }
    }

    #[test]
    fn linear_limit() {
        let g = Grid::new(200, 200).unwrap();
        for (xi, eta, phi) in [
            (1e-7, 0.0, 0.0),
            (0.0, 1e-7, 0.0),
            (0.0, 0.0, 1e-5),
            (1e-7, -2e-7, 3e-5),
        ] {
            let inp = FastsimInput {
                xi,
                eta,
                phi,
                ..base()
            };
            let f = fastsim(&inp, g).unwrap();
            let l = linear_theory(&inp).unwrap();
            let scale = l.fx.abs() + l.fy.abs();
            assert!((f.fx - l.fx).abs() < 1e-3 * scale, "{f:?} {l:?}");
            assert!((f.fy - l.fy).abs() < 1e-3 * scale, "{f:?} {l:?}");
        }
    }

    #[test]
    fn full_sliding_gives_mu_n() {
        for bound in [TractionBound::Parabolic, TractionBound::Elliptic] {
            for (nx, ny) in [(5, 7), (20, 20)] {
                let inp = FastsimInput {
                    xi: 0.5,
                    eta: -0.3,
                    bound,
                    ..base()
                };
                let f = fastsim(&inp, Grid::new(nx, ny).unwrap()).unwrap();
                let mag = f.fx.hypot(f.fy);
                assert!((mag / (inp.mu * inp.normal_force) - 1.0).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn fields_match_totals() {
        let inp = FastsimInput {
            xi: 1e-3,
            eta: 5e-4,
            phi: 0.3,
            ..base()
        };
        let g = Grid::new(17, 13).unwrap();
        let mut fields = CellFields::new(g);
        let f = fastsim_fields(&inp, g, &mut fields).unwrap();
        let sfx: f64 = fields.px.iter().zip(&fields.area).map(|(p, a)| p * a).sum();
        assert!((sfx - f.fx).abs() < 1e-9 * f.fx.abs());
        assert!(fields.slip.iter().any(|&s| s) && fields.slip.iter().any(|&s| !s));
    }

    #[test]
    fn pure_sliding_slip_equals_rigid_slip() {
        let inp = FastsimInput { xi: 2.0, ..base() };
        let g = Grid::new(20, 20).unwrap();
        let mut fields = CellFields::new(g);
        fastsim_fields(&inp, g, &mut fields).unwrap();
        // Far into the patch every cell slides with the rigid slip (sx = ξ - elastic rate).
        let k = 10 * 20 + 15;
        assert!(fields.slip[k]);
        assert!((fields.sx[k] / 2.0 - 1.0).abs() < 0.05, "{}", fields.sx[k]);
    }

    #[test]
    fn full_sliding_slip_is_the_rigid_slip_for_combined_creepages() {
        // Kalker's single weighted L gives |xi| + |eta| here (37 % high at 57 degrees).
        for (xi, eta, phi) in [
            (2.0_f64.cos(), 2.0_f64.sin(), 0.0),
            (1.2, -0.8, 0.0),
            (0.6, 0.9, 0.3),
        ] {
            let inp = FastsimInput {
                xi: 4.0 * xi,
                eta: 4.0 * eta,
                phi: 4.0 * phi * 100.0,
                ..base()
            };
            let g = Grid::new(40, 40).unwrap();
            let mut fields = CellFields::new(g);
            fastsim_fields(&inp, g, &mut fields).unwrap();
            let p = Problem::new(&inp).unwrap();
            for k in [20 * 40 + 30, 12 * 40 + 35, 27 * 40 + 25] {
                let (wx, wy) = (p.xi - p.phi * fields.y[k], p.eta + p.phi * fields.x[k]);
                let s = fields.sx[k].hypot(fields.sy[k]);
                assert!(fields.slip[k]);
                assert!(
                    (s / wx.hypot(wy) - 1.0).abs() < 0.05,
                    "{k}: {s} vs {}",
                    wx.hypot(wy)
                );
            }
        }
    }

    #[test]
    fn rejects_bad_input() {
        let g = Grid::new(10, 10).unwrap();
        assert!(fastsim(
            &FastsimInput {
                a: f64::NAN,
                ..base()
            },
            g
        )
        .is_err());
        assert!(fastsim(
            &FastsimInput {
                normal_force: -1.0,
                ..base()
            },
            g
        )
        .is_err());
        assert!(fastsim(&FastsimInput { mu: 0.0, ..base() }, g).is_err());
        assert!(fastsim(
            &FastsimInput {
                xi: f64::INFINITY,
                ..base()
            },
            g
        )
        .is_err());
        assert!(Grid::new(0, 10).is_err());
    }
}
