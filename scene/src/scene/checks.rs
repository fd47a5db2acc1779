//! The checks of scene fields: finite and positive numbers, the grain
//! limit of a generator, overlaps between bodies.

use super::MAX_GENERATED_GRAINS;
use crate::aggregate::{GeneratorOf as Generator, Point};
use crate::material::Material;

/// Guards against generator parameters no run could use.
pub(super) fn check_generator<V>(g: &Generator<V>) -> Result<(), (String, String)> {
    let n = match g {
        Generator::Explicit { grains } => grains.len(),
        Generator::Bpca { n, .. } | Generator::Bcca { n, .. } => *n,
        Generator::CoreMantle { n_mantle, .. } => n_mantle + 1,
    };
    if n > MAX_GENERATED_GRAINS {
        let field = match g {
            Generator::Explicit { .. } => "grains",
            Generator::CoreMantle { .. } => "n_mantle",
            _ => "n",
        };
        return Err((
            field.into(),
            format!("{n} grains; at most {MAX_GENERATED_GRAINS} per aggregate"),
        ));
    }
    Ok(())
}

pub fn finite(v: f64) -> Result<(), String> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(format!("must be a finite number, got {v}"))
    }
}

pub fn positive(v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("must be a positive finite number, got {v}"))
    }
}

/// Every written component of `c` finite (the first that is not named).
pub fn finite_coords(c: &super::Coords) -> Result<(), String> {
    c.components().into_iter().try_for_each(finite)
}

/// Every component of `t` finite.
pub fn finite_turn(t: &super::Turn) -> Result<(), String> {
    match *t {
        super::Turn::Angle(a) => finite(a),
        super::Turn::Xyz(x, y, z) => finite(x).and(finite(y)).and(finite(z)),
    }
}

/// A grain for [`check_overlaps`]: centre (cm), radius (cm), material.
pub type Sphere<V> = (V, f64, u32);

/// Two grains overlapping by more than twice their JKR equilibrium overlap
/// delta0 are an error (generated aggregates sit at delta0). Cells of side
/// twice the largest radius, in either dimension.
pub fn check_overlaps<V: Point>(
    grains: &[Sphere<V>],
    materials: &[Material],
    ie: &[(u32, u32, f64)],
) -> Result<(), (usize, usize, String)> {
    use crate::contact::normal::overlap_ratio;
    use crate::material::ContactMaterial;
    let rmax = grains.iter().map(|g| g.1).fold(0.0, f64::max);
    let cell = 2.0 * rmax;
    let mut grid: rustc_hash::FxHashMap<V::Cell, Vec<usize>> = Default::default();
    let key = |p: V| {
        let mut c = V::Cell::default();
        for (k, x) in c.as_mut().iter_mut().enumerate() {
            *x = (p[k] / cell).floor() as i64;
        }
        c
    };
    for (k, g) in grains.iter().enumerate() {
        grid.entry(key(g.0)).or_default().push(k);
    }
    // the 3^DIM neighbour cells, the first axis outermost
    let offsets: Vec<Vec<i64>> = (0..V::DIM).fold(vec![vec![]], |acc, _| {
        acc.iter()
            .flat_map(|o| {
                (-1..=1).map(move |d| {
                    let mut o = o.clone();
                    o.push(d);
                    o
                })
            })
            .collect()
    });
    for (l, &(gp, gr, gm)) in grains.iter().enumerate() {
        let c = key(gp);
        for off in &offsets {
            let mut n = c;
            for (k, x) in n.as_mut().iter_mut().enumerate() {
                *x += off[k];
            }
            for &k in grid.get(&n).map(Vec::as_slice).unwrap_or(&[]) {
                if k >= l {
                    continue;
                }
                let (hp, hr, hm) = grains[k];
                let d = (0..V::DIM)
                    .map(|a| (gp[a] - hp[a]).powi(2))
                    .sum::<f64>()
                    .sqrt();
                let overlap = gr + hr - d;
                if overlap <= 0.0 {
                    continue;
                }
                let g12 = ie
                    .iter()
                    .find(|&&(a, b, _)| (a, b) == (gm, hm) || (b, a) == (gm, hm))
                    .map_or(0.0, |t| t.2);
                let c = ContactMaterial::new(
                    &materials[hm as usize],
                    hr,
                    &materials[gm as usize],
                    gr,
                    g12,
                );
                let delta0 = overlap_ratio(1.0) * c.critical_displacement();
                if overlap > 2.0 * delta0 {
                    return Err((k, l, format!("overlap {overlap:.4e} cm exceeds twice the equilibrium overlap {delta0:.4e} cm")));
                }
            }
        }
    }
    Ok(())
}
