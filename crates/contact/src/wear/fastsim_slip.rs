//! The slip models that read FASTSIM's own slip field ([`SlipModel::Rigid`],
//! [`SlipModel::Local`], [`SlipModel::RigidSliding`]).

use super::*;

/// The kernel of the models that read FASTSIM's slip field ([`SlipModel::Rigid`],
/// [`SlipModel::Local`], [`SlipModel::RigidSliding`]).
///
/// Per node, the slip displacement `|Δs| = |s| Δx` (m) of its interval works against the
/// interval's mean Hertz pressure `p̄` (Pa); Eq. 2 summed over the interval gives the
/// depth `K(p̄, V |Δs| / ℓ) p̄ |Δs| / H`, where ℓ is the length of the interval that
/// slides: the whole interval, or, where the stick zone ends inside it, the part after
/// the onset (where FASTSIM's trial traction reaches the bound: [`onset_fraction`]), the
/// map's region split where the slip velocity crosses its boundaries inside the interval.
/// The tail (last node to trailing edge) continues FASTSIM's recursion on sub-intervals
/// down to the bound 0 at the edge, which releases the remaining traction by slip.
pub(super) fn fastsim_slip_into(
    p: &Problem,
    speed: f64,
    set: &WearSettings,
    quad: &Quadrature,
    scratch: &mut Scratch,
) -> Result<CreepForces> {
    let (nx, ny) = (quad.nx, quad.ny);
    let grid = Grid { nx, ny };
    let Scratch {
        depth,
        px: cpx,
        py: cpy,
        sx: csx,
        sy: csy,
        tail_slip,
        regions,
        ..
    } = scratch;
    let (depth, cpx, cpy) = (&mut depth[..ny], &mut cpx[..nx * ny], &mut cpy[..nx * ny]);
    let (csx, csy) = (&mut csx[..nx * ny], &mut csy[..nx * ny]);
    let dy = 2.0 * p.b / ny as f64;
    let h = set.hardness;
    // Hertz pressure peak normalised so that Σ_j dy a_j P_j (π/2) = N on this grid (the
    // x-quadrature is exact, the strips are midpoint samples in y): P_j = p0 sqrt(qy_j).
    let p0 = p.normal_force / (dy * p.a * 0.5 * PI * quad.qy_sum);
    // FASTSIM's bound peak (fastsim.rs, `bound_peak`), for the onset interpolation and
    // the tails.
    let g0 =
        p.mu * p.normal_force / (4.0 * p.a * p.b / (nx * ny) as f64 * quad.bound_x * quad.bound_y);
    let archard = match set.law {
        WearLaw::Archard(map) => Some(map),
        WearLaw::TGamma => None,
    };
    // Pass 1: FASTSIM, keeping the cell fields.
    let forces = p
        .sweep(grid, |k, c| {
            cpx[k] = c.px;
            cpy[k] = c.py;
            (csx[k], csy[k]) = p.cell_slip(c);
        })
        .checked()?;
    // Pass 2, strip by strip: the wear of each interval.
    let rate_y0 = p.eta * p.inv_l2;
    for (j, depth_j) in depth.iter_mut().enumerate() {
        let sq = quad.sqrt_qy[j];
        let aj = p.a * sq; // strip half-length, m
        let pj = p0 * sq; // Hertz pressure on the strip's centre line, Pa
        let gj = g0 * quad.bound_strip[j]; // FASTSIM's bound on the strip's centre line
        let row = j * nx;
        // Σ K p |Δs| (Archard, Pa m) or Σ |p_t · Δs| (T-gamma, J/m²).
        let mut acc = 0.0;
        let strip_regions = &mut regions[4 * j..4 * j + 4];
        strip_regions.fill(0.0);
        // The leading edge counts as sliding: there the traction and its bound are 0.
        let mut was_slipping = true;
        let y = p.b * quad.v[j];
        let rigid_v = |u: f64| speed * (p.xi - p.phi * y).hypot(p.eta + p.phi * u * aj);
        for i in 0..nx {
            let (sx, sy) = (csx[row + i], csy[row + i]);
            // Stick nodes have exactly zero slip and wear nothing.
            if sx == 0.0 && sy == 0.0 {
                was_slipping = false;
                continue;
            }
            let step = quad.du[i] * aj; // interval length, m
            let l_slip = p.slip_flexibility((quad.u[i] + 0.5 * quad.du[i]) * aj, y);
            let rigid = set.slip_model == SlipModel::RigidSliding;
            let slip = if rigid {
                // The rigid slip at the interval's middle.
                rigid_v(quad.u[i] + 0.5 * quad.du[i]) / speed
            } else {
                (sx * sx + sy * sy).sqrt() // |s|, dimensionless
            };
            let disp = slip * step; // slip displacement of the interval, m
            if let Some(map) = archard {
                let (mean, corr, sliding) = if was_slipping {
                    (quad.mean[i], quad.corr[i], 1.0)
                } else {
                    // Onset inside the interval (i > 0: node i-1 sticks).
                    let t_up = (cpx[row + i - 1], cpy[row + i - 1]);
                    let up = quad.u[i] + quad.du[i];
                    let f = onset_fraction(p, quad.bound, aj, y, gj, quad.u[i], up, t_up);
                    quad.onset(quad.u[i], quad.du[i], f)
                };
                // Mean Hertz pressure (Pa), and the slip velocity at the two ends of the
                // sliding part (m/s), taken as linear between them for the map's regions.
                let pressure = pj * mean;
                // (FASTSIM's local slip is not smooth from node to node: its interval's own.)
                let (va, vb) = match set.slip_model {
                    SlipModel::Local => (speed * slip / sliding, speed * slip / sliding),
                    _ => (
                        rigid_v(quad.u[i] + sliding * quad.du[i]),
                        rigid_v(quad.u[i]),
                    ),
                };
                // Eq. 2 summed over the interval, before the division by H:
                // K p |v_s| (ℓ / V) = K p |Δs| (Pa m), with the bound correction (the
                // release slip, absent from the rigid sliding).
                let work = if rigid {
                    pj * mean * disp * sliding
                } else {
                    pj * (mean * disp + l_slip * gj * corr).max(0.0)
                };
                acc += deposit_regions(&map, pressure, va, vb, h, work, strip_regions);
            } else {
                // Frictional work per unit area of the strip's material per passage.
                acc += (cpx[row + i] * sx + cpy[row + i] * sy).abs() * step;
            }
            was_slipping = true;
        }
        *depth_j = acc;
        tail_slip[j] = was_slipping;
    }
    // The tails, from the last node to the trailing edge: FASTSIM's recursion on
    // TAIL_STEPS sub-intervals, ending with the bound 0 at the edge (the material leaves
    // the patch and its remaining traction is released by slip). The strips are the inner
    // loop: their recursions are independent and overlap in the processor. The last
    // node's traction of strip j is cpx, cpy[j nx + nx - 1]; the recursion runs in place.
    for m in 0..TAIL_STEPS {
        let (u, du) = (quad.tail_u[m], quad.tail_du[m]);
        let u_mid = u + 0.5 * du;
        for (j, depth_j) in depth.iter_mut().enumerate() {
            let k = j * nx + nx - 1;
            let sq = quad.sqrt_qy[j];
            let aj = p.a * sq;
            let step = du * aj;
            let y = p.b * quad.v[j];
            let (tpx, tpy) = (cpx[k], cpy[k]);
            let tx = tpx - (p.xi * p.inv_l1 - p.phi * y * p.inv_l3) * step;
            let ty = tpy - (rate_y0 + p.phi * u_mid * aj * p.inv_l3) * step;
            let t = (tx * tx + ty * ty).sqrt();
            let gj = g0 * quad.bound_strip[j];
            let g = gj * quad.tail_bound[m];
            let slipping = t > g;
            let scale = if slipping { g / t } else { 1.0 };
            cpx[k] = tx * scale;
            cpy[k] = ty * scale;
            let was_slipping = tail_slip[j];
            tail_slip[j] = slipping;
            if !slipping {
                continue;
            }
            let l_slip = p.slip_flexibility(u_mid * aj, y);
            let rigid_v = |u: f64| speed * (p.xi - p.phi * y).hypot(p.eta + p.phi * u * aj);
            let disp = if set.slip_model == SlipModel::RigidSliding {
                // Rigid slip over the sliding part of the sub-interval.
                rigid_v(u_mid) / speed * step
            } else {
                l_slip * (t - g) // slip displacement of the sub-interval, m
            };
            if let Some(map) = archard {
                let (mean, corr, sliding) = if was_slipping {
                    (quad.tail_mean[m], quad.tail_corr[m], 1.0)
                } else {
                    let f = onset_fraction(p, quad.bound, aj, y, gj, u, u + du, (tpx, tpy));
                    quad.onset(u, du, f)
                };
                let pj = p0 * sq;
                let (va, vb) = match set.slip_model {
                    SlipModel::Local => {
                        let v = speed * disp / (sliding * step); // m/s
                        (v, v)
                    }
                    _ => (rigid_v(u + sliding * du), rigid_v(u)),
                };
                let work = if set.slip_model == SlipModel::RigidSliding {
                    pj * mean * disp * sliding
                } else {
                    pj * (mean * disp + l_slip * gj * corr).max(0.0)
                };
                let strip_regions = &mut regions[4 * j..4 * j + 4];
                *depth_j += deposit_regions(&map, pj * mean, va, vb, h, work, strip_regions);
            } else {
                // Mean traction over the sub-interval, times the slip displacement.
                *depth_j += 0.5 * ((tpx * tpx + tpy * tpy).sqrt() + g) * disp;
            }
        }
    }
    Ok(forces)
}
