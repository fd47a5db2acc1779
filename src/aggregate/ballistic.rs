//! Ballistic aggregation in 2D: grains or clusters arrive on random straight
//! lines and stick where they first touch (no restructuring).
//!
//! A trajectory is a random direction u (angle uniform in [0, 2 pi)) and a
//! random offset b, uniform in (-B, B), of the line from a reference point of
//! the target, where B is the target's enclosing radius about that point plus
//! the projectile's: every line that can touch is in the band, so the lines
//! sample a uniform flux. Lines that miss are drawn again. The projectile
//! moves in from infinity; the first contact is the smallest travel parameter
//! over all pairs (see [`first_touch`]).
//!
//! Random numbers come from `ChaCha8Rng::seed_from_u64(seed)`, drawn in a fixed
//! order, so one seed gives bit-identical aggregates on every platform with
//! IEEE-754 f64 and the same libm.

use super::{
    check_radius, enclosing_radius, mass_centre, overlap_checked, Aggregate, AggregateError, Grain,
    OverlapFn, SizeDistribution,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;

/// First contact of a projectile moving along the unit vector `u` with a
/// fixed target.
///
/// The projectile grains sit at `p_i + t u`, t from -infinity upwards. Pair
/// (i, j) touches when |p_i + t u - q_j| = d_ij = r_i + r_j - overlap(r_i, r_j);
/// with w = q_j - p_i, s = w.n (n perpendicular to u) and a = w.u this happens
/// first at t = a - sqrt(d_ij^2 - s^2) if |s| < d_ij. Returns the smallest such
/// t with the projectile and target indices, or `None` on a miss.
///
/// Pairs are pre-selected by |s| < r_i + r_j through the target sorted by its
/// coordinate along n, so the cost is O((P + T) log T + candidate pairs).
pub fn first_touch(
    target: &[Grain],
    projectile: &[Grain],
    u: [f64; 2],
    overlap: OverlapFn,
) -> Result<Option<(f64, usize, usize)>, AggregateError> {
    let n = [-u[1], u[0]];
    let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
    let mut best: Option<(f64, usize, usize)> = None;
    let mut consider = |i: usize, j: usize| -> Result<(), AggregateError> {
        let (p, q) = (&projectile[i], &target[j]);
        let w = [q.position[0] - p.position[0], q.position[1] - p.position[1]];
        let s = dot(w, n);
        if s.abs() >= p.radius + q.radius {
            return Ok(());
        }
        let d = p.radius + q.radius - overlap_checked(overlap, p.radius, q.radius)?;
        if s.abs() >= d {
            return Ok(());
        }
        let t = dot(w, u) - (d * d - s * s).sqrt();
        if best.is_none_or(|(tb, _, _)| t < tb) {
            best = Some((t, i, j));
        }
        Ok(())
    };
    if projectile.len() <= 2 {
        for i in 0..projectile.len() {
            for j in 0..target.len() {
                consider(i, j)?;
            }
        }
    } else {
        let r_max = target.iter().map(|g| g.radius).fold(0.0, f64::max);
        let mut sorted: Vec<(f64, usize)> = target
            .iter()
            .enumerate()
            .map(|(j, g)| (dot(g.position, n), j))
            .collect();
        sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for (i, p) in projectile.iter().enumerate() {
            let s_i = dot(p.position, n);
            let reach = p.radius + r_max;
            let lo = sorted.partition_point(|e| e.0 <= s_i - reach);
            let hi = sorted.partition_point(|e| e.0 < s_i + reach);
            for &(_, j) in &sorted[lo..hi] {
                consider(i, j)?;
            }
        }
    }
    Ok(best)
}

fn check_count(name: &str, n: usize, min: usize) -> Result<(), AggregateError> {
    if n < min {
        return Err(AggregateError::new(
            name,
            format!("{n} grains; at least {min} needed"),
        ));
    }
    Ok(())
}

/// Adds `n` grains to `grains` by BPCA. The offset band is centred on the
/// mass centre of the initial grains (any band covering the target gives the
/// same statistics); its half-width grows with the target.
fn grow(
    grains: &mut Vec<Grain>,
    n: usize,
    sizes: &SizeDistribution,
    tag: u32,
    rng: &mut ChaCha8Rng,
    overlap: OverlapFn,
) -> Result<(), AggregateError> {
    let o = mass_centre(grains);
    let mut reach = enclosing_radius(grains, o);
    grains.reserve(n);
    for _ in 0..n {
        let radius = sizes.sample(rng);
        loop {
            let phi = TAU * rng.random::<f64>();
            let b = (2.0 * rng.random::<f64>() - 1.0) * (reach + radius);
            let (s, c) = phi.sin_cos();
            let u = [c, s];
            let start = [o[0] - b * s, o[1] + b * c];
            let projectile = [Grain {
                position: start,
                radius,
                tag,
            }];
            if let Some((t, _, _)) = first_touch(grains, &projectile, u, overlap)? {
                let position = [start[0] + t * u[0], start[1] + t * u[1]];
                reach = reach.max(super::distance(position, o) + radius);
                grains.push(Grain {
                    position,
                    radius,
                    tag,
                });
                break;
            }
        }
    }
    Ok(())
}

/// Ballistic particle-cluster aggregation: the first grain at the origin, then
/// `n - 1` grains, radii drawn from `sizes`, each arriving on a random line
/// and sticking where it first touches. All grains get `tag`.
pub fn bpca(
    n: usize,
    sizes: &SizeDistribution,
    tag: u32,
    seed: u64,
    overlap: OverlapFn,
) -> Result<Aggregate, AggregateError> {
    check_count("n", n, 1)?;
    sizes.validate("sizes")?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut grains = vec![Grain {
        position: [0.0, 0.0],
        radius: sizes.sample(&mut rng),
        tag,
    }];
    grow(&mut grains, n - 1, sizes, tag, &mut rng, overlap)?;
    let mut a = Aggregate { grains };
    a.recentre();
    Ok(a)
}

/// BPCA onto a given aggregate: `n` grains from `sizes` (tag `tag`) added to a
/// copy of `target`. The result keeps the target's frame.
pub fn bpca_onto(
    target: &Aggregate,
    n: usize,
    sizes: &SizeDistribution,
    tag: u32,
    seed: u64,
    overlap: OverlapFn,
) -> Result<Aggregate, AggregateError> {
    target.validate()?;
    sizes.validate("sizes")?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut grains = target.grains.clone();
    grow(&mut grains, n, sizes, tag, &mut rng, overlap)?;
    Ok(Aggregate { grains })
}

/// A core-mantle aggregate (Fig. 12): one core of `core_radius` (tag
/// `core_tag`) and `n_mantle` grains from `mantle_sizes` (tag `mantle_tag`)
/// attached to it by BPCA, so that mantle grains stick to the core or to
/// mantle grains already there.
pub fn core_mantle(
    core_radius: f64,
    core_tag: u32,
    n_mantle: usize,
    mantle_sizes: &SizeDistribution,
    mantle_tag: u32,
    seed: u64,
    overlap: OverlapFn,
) -> Result<Aggregate, AggregateError> {
    check_radius("core_radius", core_radius)?;
    mantle_sizes.validate("mantle_sizes")?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut grains = vec![Grain {
        position: [0.0, 0.0],
        radius: core_radius,
        tag: core_tag,
    }];
    grow(
        &mut grains,
        n_mantle,
        mantle_sizes,
        mantle_tag,
        &mut rng,
        overlap,
    )?;
    let mut a = Aggregate { grains };
    a.recentre();
    Ok(a)
}

/// Ballistic cluster-cluster aggregation, hierarchical.
///
/// `n` radii are drawn from `sizes` in order; the cluster of grains k..m is
/// made by colliding the cluster of its first ceil((m-k)/2) grains with that
/// of the rest, recursively down to single grains. For n a power of two every
/// collision is between two clusters of equal grain number (the classical
/// hierarchical model); for other n the two partners of every collision differ
/// by at most one grain.
///
/// A collision: the second cluster is turned by a random angle about its mass
/// centre and shot along a random line (direction and offset as in the module
/// doc, band half-width the sum of the two enclosing radii about the mass
/// centres) at the first; it sticks at first touch.
pub fn bcca(
    n: usize,
    sizes: &SizeDistribution,
    tag: u32,
    seed: u64,
    overlap: OverlapFn,
) -> Result<Aggregate, AggregateError> {
    check_count("n", n, 1)?;
    sizes.validate("sizes")?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let radii: Vec<f64> = (0..n).map(|_| sizes.sample(&mut rng)).collect();
    let grains = hierarchy(&radii, tag, &mut rng, overlap)?;
    Ok(Aggregate { grains })
}

/// The cluster of grains with `radii`, centred on its mass centre.
fn hierarchy(
    radii: &[f64],
    tag: u32,
    rng: &mut ChaCha8Rng,
    overlap: OverlapFn,
) -> Result<Vec<Grain>, AggregateError> {
    if radii.len() == 1 {
        return Ok(vec![Grain {
            position: [0.0, 0.0],
            radius: radii[0],
            tag,
        }]);
    }
    let (left, right) = radii.split_at(radii.len().div_ceil(2));
    let a = hierarchy(left, tag, rng, overlap)?;
    let b = hierarchy(right, tag, rng, overlap)?;
    collide(a, b, rng, overlap)
}

/// Shoots `b` (centred) at `a` (centred) until it sticks; the merged cluster,
/// recentred.
fn collide(
    a: Vec<Grain>,
    b: Vec<Grain>,
    rng: &mut ChaCha8Rng,
    overlap: OverlapFn,
) -> Result<Vec<Grain>, AggregateError> {
    let band = enclosing_radius(&a, [0.0, 0.0]) + enclosing_radius(&b, [0.0, 0.0]);
    let mut moving = b.clone();
    loop {
        let chi = TAU * rng.random::<f64>();
        let phi = TAU * rng.random::<f64>();
        let off = (2.0 * rng.random::<f64>() - 1.0) * band;
        let (sc, cc) = chi.sin_cos();
        let (s, c) = phi.sin_cos();
        let u = [c, s];
        let start = [-off * s, off * c];
        for (m, g) in moving.iter_mut().zip(&b) {
            let [x, y] = g.position;
            m.position = [start[0] + cc * x - sc * y, start[1] + sc * x + cc * y];
        }
        if let Some((t, _, _)) = first_touch(&a, &moving, u, overlap)? {
            let mut merged = a;
            merged.extend(moving.into_iter().map(|mut g| {
                g.position[0] += t * u[0];
                g.position[1] += t * u[1];
                g
            }));
            let mut agg = Aggregate { grains: merged };
            agg.recentre();
            return Ok(agg.grains);
        }
    }
}
