//! Whether every body of a built car is connected to the rails and held by its springs.

use super::*;
use crate::car::Element;

const DOF_NAMES: [&str; 6] = ["x", "y", "z", "roll", "pitch", "yaw"];

/// Checks that every body is connected (through elements, axle boxes and drives) to a
/// wheelset, and that each rigid body and axle box is held by its elements' static
/// stiffness against its neighbours in every one of its degrees of freedom.
pub(super) fn check_held(file: &str, spec: &CarSpec) -> Result<(), CarFileError> {
    let n = spec.bodies.len();
    let err = |i: usize, message: String| CarFileError {
        file: file.to_string(),
        entry: format!("body \"{}\"", spec.bodies[i].name),
        field: None,
        message,
    };
    // Connectivity.
    let mut links: Vec<(usize, usize)> = Vec::new();
    let mut stiffness: Vec<[[f64; 6]; 6]> = vec![[[0.0; 6]; 6]; n];
    for e in &spec.elements {
        let (a, b) = match e {
            Element::Bushing { a, b, .. }
            | Element::SeriesDamper { a, b, .. }
            | Element::BumpStop { a, b, .. } => (a, b),
        };
        links.push((a.body, b.body));
        if let Element::Bushing { k, k_rot, .. } = e {
            for p in [a, b] {
                add_stiffness(&mut stiffness[p.body], p, k, k_rot);
            }
        }
    }
    for (i, b) in spec.bodies.iter().enumerate() {
        if let BodyKind::AxleBox { wheelset, .. } = b.kind {
            links.push((i, wheelset));
        }
    }
    if let Some(t) = &spec.traction {
        for d in &t.drives {
            for other in [d.rotor, d.pinion, d.gearbox, d.motor_housing] {
                links.push((d.wheelset, other));
            }
        }
    }
    if spec.coupler.is_some() {
        stiffness[0][0][0] += 1.0;
    }
    let mut reached: Vec<bool> = spec
        .bodies
        .iter()
        .map(|b| b.kind == BodyKind::Wheelset)
        .collect();
    loop {
        let mut changed = false;
        for &(a, b) in &links {
            if reached[a] != reached[b] {
                reached[a] = true;
                reached[b] = true;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    if let Some(i) = reached.iter().position(|r| !r) {
        return Err(err(
            i,
            "no element, axle box or drive connects it to the wheelsets".into(),
        ));
    }
    for (i, b) in spec.bodies.iter().enumerate() {
        let k = &stiffness[i];
        match b.kind {
            BodyKind::Rigid => {
                for (d, name) in DOF_NAMES.iter().enumerate() {
                    if k[d][d] <= 0.0 {
                        return Err(err(i, format!("its springs give no stiffness in {name}: it would drift (add a spring, or stiffness to one)")));
                    }
                }
                if !positive_definite(k) {
                    return Err(err(i, "its springs leave a combination of its motions free (they all lie on one line or point): it would drift".into()));
                }
            }
            BodyKind::AxleBox { .. } if k[4][4] <= 0.0 => {
                return Err(err(i, "no spring holds its rotation about the axle (a spring away from the axle, e.g. an arm node)".into()));
            }
            _ => {}
        }
    }
    Ok(())
}

/// Adds a bushing end's stiffness on its body, the other end held (body axes; rotations
/// small, displacement at the point u + theta x r).
fn add_stiffness(k6: &mut [[f64; 6]; 6], p: &Point, k: &[f64; 3], k_rot: &[f64; 3]) {
    // An axle box's offset is from its centre on the axle, about which it turns.
    let r = p.offset;
    // Rows: point displacement per axis against the 6 DOF.
    let jac = [
        [1.0, 0.0, 0.0, 0.0, r[2], -r[1]],
        [0.0, 1.0, 0.0, -r[2], 0.0, r[0]],
        [0.0, 0.0, 1.0, r[1], -r[0], 0.0],
    ];
    for (axis, row) in jac.iter().enumerate() {
        for i in 0..6 {
            for j in 0..6 {
                k6[i][j] += k[axis] * row[i] * row[j];
            }
        }
    }
    for a in 0..3 {
        k6[3 + a][3 + a] += k_rot[a];
    }
}

/// Whether a symmetric 6x6 matrix is positive definite (Cholesky, relative tolerance).
fn positive_definite(a: &[[f64; 6]; 6]) -> bool {
    let scale = (0..6).map(|i| a[i][i]).fold(0.0, f64::max);
    let mut l = [[0.0; 6]; 6];
    for i in 0..6 {
        for j in 0..=i {
            let s = a[i][j]
                - l[i][..j]
                    .iter()
                    .zip(&l[j][..j])
                    .map(|(x, y)| x * y)
                    .sum::<f64>();
            if i == j {
                if s <= 1e-12 * scale {
                    return false;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    true
}
