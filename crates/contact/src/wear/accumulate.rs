//! Many contact samples accumulated on the wheel profile: each sample's patch wear
//! ([`super::patch_wear`]'s kernel) deposited over the profile bins it covers, in
//! parallel tasks of fixed size.

use super::*;

/// Samples per task of [`wear_accumulate`]; fixed, so that the result does not depend on
/// the number of threads.
const CHUNK: usize = 512;

/// A uniform grid of the wheel-profile lateral coordinate: points `s0 + i ds`,
/// `i = 0..n`, each the centre of a bin of width `ds`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileGrid {
    /// First point, m.
    pub s0: f64,
    /// Spacing, m.
    pub ds: f64,
    /// Number of points.
    pub n: usize,
}

impl ProfileGrid {
    /// Check: finite `s0`, positive finite `ds`, 1 <= n <= [`MAX_PROFILE_GRID`].
    pub fn validate(&self) -> Result<()> {
        finite("s0", self.s0)?;
        positive("ds", self.ds)?;
        if self.n == 0 || self.n > MAX_PROFILE_GRID {
            return Err(ContactError::InvalidArgument {
                name: "n",
                value: self.n as f64,
                reason: "the profile grid must have 1..=1,000,000 points",
            });
        }
        let end = self.s0 + self.ds * self.n as f64;
        if !end.is_finite() {
            return Err(ContactError::InvalidArgument {
                name: "ds",
                value: self.ds,
                reason: "the profile grid overflows double precision",
            });
        }
        Ok(())
    }
}

/// Arrays of recorded contact samples, one entry per sample; all slices have the same
/// length. Samples with `normal_force == 0` (no contact, as the vehicle records absent
/// second contacts) contribute nothing; their other entries need only be finite.
#[derive(Debug, Clone, Copy)]
pub struct WearSamples<'a> {
    /// Normal forces, N (>= 0).
    pub normal_force: &'a [f64],
    /// Semi-axes along the rolling direction, m.
    pub a: &'a [f64],
    /// Lateral semi-axes, m.
    pub b: &'a [f64],
    /// Longitudinal creepages.
    pub xi: &'a [f64],
    /// Lateral creepages.
    pub eta: &'a [f64],
    /// Spin creepages, rad/m.
    pub phi: &'a [f64],
    /// Rolling speeds V, m/s.
    pub speed: &'a [f64],
    /// Contact position on the wheel profile s_c, m.
    pub position: &'a [f64],
    /// Rolling radii R, m.
    pub radius: &'a [f64],
    /// Duration represented by each sample dt_s, s (>= 0).
    pub duration: &'a [f64],
    /// Orientation of the contact frame's y axis along the profile coordinate: +1 or -1.
    /// Strip j sits at `s_c + lateral_sign * y_j`.
    pub lateral_sign: &'a [f64],
    /// Non-elliptic patches: the samples that carry one take its strips instead of the
    /// ellipse (a, b).
    pub shapes: Option<ShapeSamples<'a>>,
}

/// The non-elliptic patches of [`WearSamples`]: a table of shapes and, per sample, the
/// row of its shape (-1: the sample's ellipse). A sample with a shape is placed with its
/// pressure centre at `position` and its strips at `position + offset` (the shape's
/// offsets along the profile, scaled to the sample's normal force); `a` and `b` are then
/// only checked.
#[derive(Debug, Clone, Copy)]
pub struct ShapeSamples<'a> {
    /// The shapes (each validated).
    pub table: &'a [PatchShape],
    /// Row of each sample's shape in `table`, or -1.
    pub index: &'a [i64],
}

impl WearSamples<'_> {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.normal_force.len()
    }

    /// True when there is no sample.
    pub fn is_empty(&self) -> bool {
        self.normal_force.is_empty()
    }

    fn check_lengths(&self) -> Result<()> {
        let n = self.len();
        for (name, found) in [
            ("a", self.a.len()),
            ("b", self.b.len()),
            ("xi", self.xi.len()),
            ("eta", self.eta.len()),
            ("phi", self.phi.len()),
            ("speed", self.speed.len()),
            ("position", self.position.len()),
            ("radius", self.radius.len()),
            ("duration", self.duration.len()),
            ("lateral_sign", self.lateral_sign.len()),
            ("shape", self.shapes.map_or(n, |s| s.index.len())),
        ] {
            if found != n {
                return Err(ContactError::LengthMismatch {
                    name,
                    found,
                    expected: n,
                });
            }
        }
        Ok(())
    }

    /// The shape of sample `k`, if it has one.
    #[inline]
    fn shape(&self, k: usize) -> Option<&PatchShape> {
        let s = self.shapes?;
        usize::try_from(s.index[k]).ok().map(|i| &s.table[i])
    }

    fn sample(&self, k: usize) -> PatchSample {
        PatchSample {
            a: self.a[k],
            b: self.b[k],
            normal_force: self.normal_force[k],
            xi: self.xi[k],
            eta: self.eta[k],
            phi: self.phi[k],
            speed: self.speed[k],
        }
    }

    /// Check entry `k` (argument errors without the index).
    fn check(&self, k: usize, set: &WearSettings) -> Result<()> {
        let n = self.normal_force[k];
        if !(n.is_finite() && n >= 0.0) {
            return Err(ContactError::InvalidArgument {
                name: "normal_force",
                value: n,
                reason: "must be finite and >= 0 (0: no contact)",
            });
        }
        for (name, v) in [
            ("a", self.a[k]),
            ("b", self.b[k]),
            ("xi", self.xi[k]),
            ("eta", self.eta[k]),
            ("phi", self.phi[k]),
            ("speed", self.speed[k]),
            ("position", self.position[k]),
            ("radius", self.radius[k]),
        ] {
            finite(name, v)?;
        }
        let dt = self.duration[k];
        if !(dt.is_finite() && dt >= 0.0) {
            return Err(ContactError::InvalidArgument {
                name: "duration",
                value: dt,
                reason: "must be finite and >= 0",
            });
        }
        let sign = self.lateral_sign[k];
        if sign != 1.0 && sign != -1.0 {
            return Err(ContactError::InvalidArgument {
                name: "lateral_sign",
                value: sign,
                reason: "must be +1 or -1",
            });
        }
        if let Some(s) = self.shapes {
            let i = s.index[k];
            if i < -1 || i >= s.table.len() as i64 {
                return Err(ContactError::InvalidArgument {
                    name: "shape",
                    value: i as f64,
                    reason: "must be -1 (the ellipse) or a row of the shape table",
                });
            }
            if n > 0.0 && i >= 0 && s.table[i as usize].load == 0.0 {
                return Err(ContactError::InvalidArgument {
                    name: "shape",
                    value: i as f64,
                    reason: "a sample in contact names a shape row without a patch",
                });
            }
            if n > 0.0 && i >= 0 && set.slip_model != SlipModel::Carter {
                return Err(ContactError::InvalidArgument {
                    name: "slip_model",
                    value: i as f64,
                    reason: "non-elliptic patches take the carter slip model only (the \
                             others read FASTSIM's cells on the Hertz ellipse)",
                });
            }
        }
        if n > 0.0 {
            problem(&self.sample(k), set)?;
            positive("radius", self.radius[k])?;
        }
        Ok(())
    }
}

/// Wear of many samples accumulated on the wheel profile.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WearAccumulation {
    /// Circumferentially averaged wear depth at each point of the profile grid, m.
    pub depth: Vec<f64>,
    /// Archard: the same per region of the map (K1 to K4) with K = 1, region-major
    /// (`region_depth[r n + i]`, 4n values; empty for T-gamma). The depth of any map with
    /// the same region boundaries is `Σ_r K_r region_depth_r` (the dynamics and the
    /// contact fields do not depend on K): one pass gives the band of the coefficients.
    pub region_depth: Vec<f64>,
    /// Total wear volume, m³: Σ_k volume_rate_k V_k dt_k (including any part deposited
    /// off the grid).
    pub volume: f64,
    /// Volume of the wear that fell outside the profile grid, m³ (not in `depth`).
    pub off_grid_volume: f64,
    /// Frictional work of the patches, J: Σ_k E_k V_k dt_k (E of Eq. 4 in N is the
    /// frictional power per unit rolling speed).
    pub work: f64,
    /// Time integral of the contact patch energy, N s: Σ_k E_k dt_k.
    pub energy_time: f64,
    /// Time in contact, s: Σ dt_k over the samples with N > 0 (the time-weighted mean
    /// patch energy is `energy_time / contact_time`).
    pub contact_time: f64,
    /// Number of samples in contact (N > 0).
    pub contacts: usize,
}

impl WearAccumulation {
    fn zeroed(n: usize, regions: bool) -> Self {
        Self {
            depth: vec![0.0; n],
            region_depth: vec![0.0; if regions { 4 * n } else { 0 }],
            ..Self::default()
        }
    }

    fn reset(&mut self) {
        self.depth.fill(0.0);
        self.region_depth.fill(0.0);
        self.volume = 0.0;
        self.off_grid_volume = 0.0;
        self.work = 0.0;
        self.energy_time = 0.0;
        self.contact_time = 0.0;
        self.contacts = 0;
    }

    fn add(&mut self, other: &Self) {
        for (d, o) in self.depth.iter_mut().zip(&other.depth) {
            *d += o;
        }
        for (d, o) in self.region_depth.iter_mut().zip(&other.region_depth) {
            *d += o;
        }
        self.volume += other.volume;
        self.off_grid_volume += other.off_grid_volume;
        self.work += other.work;
        self.energy_time += other.energy_time;
        self.contact_time += other.contact_time;
        self.contacts += other.contacts;
    }
}

/// One task's accumulator and scratch.
struct Task {
    acc: WearAccumulation,
    scratch: Scratch,
}

/// Deposit `amount` (depth x width, m²) spread uniformly over `[lo, hi]` onto the bins of
/// `grid` (bin i covers `s0 + (i ± 1/2) ds`) by exact overlap, adding `amount x overlap
/// fraction` to `sums`; returns the part that fell off the grid.
#[inline]
fn deposit(sums: &mut [f64], grid: &ProfileGrid, lo: f64, hi: f64, amount: f64) -> f64 {
    // Positions in bin units, bin i spanning [i, i + 1).
    let t_lo = (lo - grid.s0) / grid.ds + 0.5;
    let t_hi = (hi - grid.s0) / grid.ds + 0.5;
    let n = grid.n as f64;
    let width = t_hi - t_lo;
    let (c_lo, c_hi) = (t_lo.max(0.0), t_hi.min(n));
    if c_hi <= c_lo {
        return amount;
    }
    let density = amount / width;
    let first = c_lo.floor() as usize;
    let last = ((c_hi.ceil() as usize).max(first + 1)).min(grid.n);
    for (i, s) in sums.iter_mut().enumerate().take(last).skip(first) {
        let overlap = (c_hi.min((i + 1) as f64) - c_lo.max(i as f64)).max(0.0);
        *s += density * overlap;
    }
    // The parts beyond either end of the grid (exactly 0 when the strip lies inside).
    density * ((c_lo - t_lo) + (t_hi - c_hi))
}

/// Accumulate the wear of every sample onto the profile grid.
///
/// For sample k, strip j (lateral centre y_j, width dy) sits at
/// `s = s_c[k] + lateral_sign[k] y_j` on the profile. During `dt_s[k]` a length
/// `V dt_s` of tread passes the contact, the fraction `V dt_s / (2πR)` of the
/// circumference: the circumferential mean depth increment is the strip's passage depth
/// times that fraction, spread over the strip's width `[s - dy/2, s + dy/2]` and
/// deposited onto the grid bins by exact overlap (so that `Σ depth ds 2πR` is the wear
/// volume on the grid).
///
/// All entries are validated first; the error names the array and the index of the first
/// bad entry ([`ContactError::InvalidBatchEntry`]). The samples are processed in parallel
/// in fixed chunks whose results are summed in chunk order: the result is bit-identical
/// from run to run and for any number of threads. No allocation per sample.
pub fn wear_accumulate(
    samples: &WearSamples<'_>,
    settings: &WearSettings,
    grid: &ProfileGrid,
) -> Result<WearAccumulation> {
    settings.validate()?;
    grid.validate()?;
    samples.check_lengths()?;
    if let Some(s) = samples.shapes {
        for (i, shape) in s.table.iter().enumerate() {
            shape.validate().map_err(|e| at_index(e, i))?;
        }
    }
    let n = samples.len();
    if let Some(k) = (0..n)
        .into_par_iter()
        .with_min_len(1024)
        .find_first(|&k| samples.check(k, settings).is_err())
    {
        samples.check(k, settings).map_err(|e| at_index(e, k))?;
    }
    let quad = Quadrature::new(settings.grid, settings.bound);
    let chunks = n.div_ceil(CHUNK);
    let regions = matches!(settings.law, WearLaw::Archard(_));
    // Tasks per wave: the memory for their grids (depth and the four region depths)
    // stays near 32 MB whatever the grid size; the wave size does not change the result
    // (the chunks are summed in order).
    let wave = ((1usize << 22) / (5 * grid.n))
        .clamp(2, 64)
        .min(chunks.max(1));
    let mut tasks: Vec<Task> = (0..wave)
        .map(|_| Task {
            acc: WearAccumulation::zeroed(grid.n, regions),
            scratch: Scratch::new(settings.grid),
        })
        .collect();
    let mut total = WearAccumulation::zeroed(grid.n, regions);
    let mut c0 = 0;
    while c0 < chunks {
        let m = wave.min(chunks - c0);
        tasks[..m]
            .par_iter_mut()
            .enumerate()
            .try_for_each(|(w, task)| {
                let start = (c0 + w) * CHUNK;
                let end = (start + CHUNK).min(n);
                task.acc.reset();
                for k in start..end {
                    accumulate_one(samples, k, settings, &quad, grid, task)?;
                }
                Ok::<(), ContactError>(())
            })?;
        for task in &tasks[..m] {
            total.add(&task.acc);
        }
        c0 += m;
    }
    // The bins hold depth x width (m²): divide by the bin width.
    let inv_ds = 1.0 / grid.ds;
    for d in total.depth.iter_mut().chain(total.region_depth.iter_mut()) {
        *d *= inv_ds;
    }
    Ok(total)
}

/// Add sample `k` to `task` (validated input).
#[inline]
fn accumulate_one(
    samples: &WearSamples<'_>,
    k: usize,
    set: &WearSettings,
    quad: &Quadrature,
    grid: &ProfileGrid,
    task: &mut Task,
) -> Result<()> {
    if samples.normal_force[k] == 0.0 {
        return Ok(());
    }
    let s = samples.sample(k);
    let sign = samples.lateral_sign[k];
    let shape = samples.shape(k);
    let (p, t, dy) = match shape {
        None => {
            let p = problem(&s, set).map_err(|e| at_index(e, k))?;
            let t = patch_into(&p, s.speed, set, quad, &mut task.scratch)?;
            (p, t, 2.0 * p.b / set.grid.ny as f64)
        }
        Some(shape) => {
            let (p, width) = shape_problem(shape, &s, sign, set, &mut task.scratch)
                .map_err(|e| at_index(e, k))?;
            let t = shape_into(&p, width, s.speed, set, quad, &mut task.scratch)
                .map_err(|e| at_index(e, k))?;
            (p, t, width)
        }
    };
    let dt = samples.duration[k];
    let radius = samples.radius[k];
    let circumference = 2.0 * PI * radius;
    let rolled = s.speed * dt; // tread length passing the contact during dt, m
    let fraction = rolled / circumference; // of the circumference
    let ny = set.grid.ny;
    let sc = samples.position[k];
    let acc = &mut task.acc;
    let mut off = 0.0;
    for (j, &d) in task.scratch.depth.iter().enumerate().take(ny) {
        let strip = &task.scratch.regions[4 * j..4 * j + 4];
        // A region with K = 0 wears nothing in `depth` but still has its region depth.
        if d == 0.0 && strip.iter().all(|&w| w == 0.0) {
            continue;
        }
        let centre = match shape {
            None => sc + sign * p.b * (-1.0 + (2 * j + 1) as f64 / ny as f64),
            Some(_) => sc + task.scratch.offset[j],
        };
        // Mean depth increment x strip width, m².
        let amount = d * fraction * dy;
        let (lo, hi) = (centre - 0.5 * dy, centre + 0.5 * dy);
        off += deposit(&mut acc.depth, grid, lo, hi, amount);
        if !acc.region_depth.is_empty() {
            for (r, &dr) in strip.iter().enumerate() {
                if dr != 0.0 {
                    let sums = &mut acc.region_depth[r * grid.n..(r + 1) * grid.n];
                    deposit(sums, grid, lo, hi, dr * fraction * dy);
                }
            }
        }
    }
    acc.off_grid_volume += off * circumference;
    acc.volume += t.volume_rate * rolled;
    acc.work += t.energy * rolled;
    acc.energy_time += t.energy * dt;
    acc.contact_time += dt;
    acc.contacts += 1;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deposit_conserves() {
        let g = ProfileGrid {
            s0: 0.0,
            ds: 1.0,
            n: 10,
        };
        let mut sums = vec![0.0; 10];
        let off = deposit(&mut sums, &g, 2.2, 2.9, 1.0);
        assert_eq!(off, 0.0);
        assert!((sums[2] - 3.0 / 7.0).abs() < 1e-12 && (sums[3] - 4.0 / 7.0).abs() < 1e-12);
        let off = deposit(&mut sums, &g, -1.5, -0.5, 2.0);
        assert!((off - 2.0).abs() < 1e-12);
        let off = deposit(&mut sums, &g, 9.0, 10.0, 1.0);
        assert!((off - 0.5).abs() < 1e-12);
        assert!((sums.iter().sum::<f64>() - 1.5).abs() < 1e-12);
    }
}
