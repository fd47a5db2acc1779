//! The sequence of grains and aims shared by every run of a growth scene,
//! and the hit-and-stick aggregate it builds.
//!
//! # Random numbers
//! Radii: `ChaCha8Rng::seed_from_u64(seed)`, one inverse-transform draw per
//! grain in order (grain 0 is the seed of the aggregate). Aims of impact k
//! (k >= 1): the same seed on stream k (`set_stream(k)`), two uniforms per
//! candidate line: direction phi = 2 pi u_1 and offset fraction
//! f = 2 u_2 - 1. Impact k thus has the same radius and the same list of
//! candidate lines in every run, however many candidates earlier impacts used.
//!
//! # Aim
//! A candidate line of impact k runs along u = (cos phi, sin phi) at the
//! offset b = f (B + r_k) from the current mass centre o of the aggregate
//! (mass ~ r^3), B the aggregate's enclosing radius about o: the band
//! |b| < B + r_k covers every line that can touch, so the accepted lines
//! sample a uniform flux. The first candidate that touches is used (misses
//! are redrawn). Two runs use the same (phi, f) for impact k as long as the
//! same candidate is the first to hit; the offset in cm follows each run's
//! own aggregate.
//!
//! An aggregate hit off-centre turns; directions are taken in the
//! aggregate's own frame (its orientation is tracked by the caller, see
//! [`super`]), so that a run that does not restructure receives exactly the
//! lines of the hit-and-stick aggregate, which never turns.

use crate::aggregate::ballistic::first_touch;
use crate::aggregate::{
    enclosing_radius, mass_centre, Aggregate, AggregateError, Grain, OverlapFn, SizeDistribution,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;

/// Candidate lines tried per impact before giving up (a miss needs the line
/// to pass beside every grain; for a compact target about half the band hits).
pub const MAX_CANDIDATES: usize = 100_000;

/// The grains of a growth sequence and the seed of their aims.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImpactPlan {
    /// Radii (cm): `radii[0]` seeds the aggregate, `radii[k]` hits it in impact k.
    pub radii: Vec<f64>,
    pub seed: u64,
}

/// One candidate line: direction angle (rad) and offset fraction in [-1, 1).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Aim {
    pub phi: f64,
    pub fraction: f64,
}

/// Where a line first touches the aggregate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Hit {
    /// Index of the candidate line used (0 = the first drawn).
    pub candidate: usize,
    pub aim: Aim,
    /// Unit direction of motion.
    pub direction: [f64; 2],
    /// Offset of the line from the mass centre (cm).
    pub offset: f64,
    /// A point of the line (at the mass centre's foot, cm).
    pub start: [f64; 2],
    /// Centre of the grain when it touches at the requested overlap (cm).
    pub position: [f64; 2],
    /// Index (into the target slice) of the grain touched first.
    pub partner: usize,
}

impl ImpactPlan {
    /// `n` radii from `sizes` (validated) with `seed`.
    pub fn new(
        n: usize,
        sizes: &SizeDistribution,
        seed: u64,
    ) -> Result<ImpactPlan, AggregateError> {
        if n == 0 {
            return Err(AggregateError::new("n_grains", "at least one grain needed"));
        }
        sizes.validate("distribution")?;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let radii = (0..n).map(|_| sizes.sample(&mut rng)).collect();
        Ok(ImpactPlan { radii, seed })
    }

    pub fn len(&self) -> usize {
        self.radii.len()
    }

    pub fn is_empty(&self) -> bool {
        self.radii.is_empty()
    }

    /// The candidate lines of impact `k`, in order (an endless stream).
    pub fn aims(&self, k: usize) -> impl Iterator<Item = Aim> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
        rng.set_stream(k as u64);
        std::iter::from_fn(move || {
            let phi = TAU * rng.random::<f64>();
            let fraction = 2.0 * rng.random::<f64>() - 1.0;
            Some(Aim { phi, fraction })
        })
    }

    /// The line of impact `k` (radius `radii[k]`) onto `target`: the first
    /// candidate that touches, stopping at overlap `overlap(r_i, r_j)`.
    /// Directions are measured from `orientation` (rad), the angle by which
    /// the target has turned since it was grain 0 alone (0 for a target that
    /// never turns, such as the hit-and-stick aggregate).
    pub fn hit(
        &self,
        k: usize,
        target: &[Grain],
        orientation: f64,
        overlap: OverlapFn,
    ) -> Result<Hit, AggregateError> {
        let radius = self.radii[k];
        let o = mass_centre(target);
        let reach = enclosing_radius(target, o);
        for (candidate, aim) in self.aims(k).take(MAX_CANDIDATES).enumerate() {
            let (s, c) = (aim.phi + orientation).sin_cos();
            let u = [c, s];
            let offset = aim.fraction * (reach + radius);
            let start = [o[0] - offset * s, o[1] + offset * c];
            let projectile = [Grain {
                position: start,
                radius,
                tag: k as u32,
            }];
            if let Some((t, _, j)) = first_touch(target, &projectile, u, overlap)? {
                return Ok(Hit {
                    candidate,
                    aim,
                    direction: u,
                    offset,
                    start,
                    position: [start[0] + t * u[0], start[1] + t * u[1]],
                    partner: j,
                });
            }
        }
        Err(AggregateError::new(
            format!("impact {k}"),
            format!("no line out of {MAX_CANDIDATES} touched the aggregate"),
        ))
    }

    /// The hit-and-stick (BPCA) aggregate of the whole sequence: grain 0 at the
    /// origin, each further grain stuck where its line first touches, at
    /// overlap `overlap`. Tags are the impact indices. Also returns the hits.
    pub fn hit_and_stick(
        &self,
        overlap: OverlapFn,
    ) -> Result<(Aggregate, Vec<Hit>), AggregateError> {
        let mut grains = vec![Grain {
            position: [0.0, 0.0],
            radius: self.radii[0],
            tag: 0,
        }];
        let mut hits = Vec::with_capacity(self.len().saturating_sub(1));
        for k in 1..self.len() {
            let h = self.hit(k, &grains, 0.0, overlap)?;
            grains.push(Grain {
                position: h.position,
                radius: self.radii[k],
                tag: k as u32,
            });
            hits.push(h);
        }
        Ok((Aggregate { grains }, hits))
    }
}

impl Hit {
    /// Where (centre, and index of the grain touched) a grain of `radius`
    /// moving along this line first touches `target` at overlap `overlap`
    /// instead (e.g. 0, where a moving grain first feels the contact);
    /// `None` if it misses.
    pub fn touch(
        &self,
        target: &[Grain],
        radius: f64,
        overlap: OverlapFn,
    ) -> Result<Option<([f64; 2], usize)>, AggregateError> {
        let projectile = [Grain {
            position: self.start,
            radius,
            tag: 0,
        }];
        let u = self.direction;
        Ok(first_touch(target, &projectile, u, overlap)?
            .map(|(t, _, j)| ([self.start[0] + t * u[0], self.start[1] + t * u[1]], j)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::aggregate::{distance, touching, CONTACT_TOLERANCE};

    #[test]
    fn aims_of_an_impact_do_not_depend_on_other_impacts() {
        let plan = ImpactPlan::new(10, &SizeDistribution::mrn(1e-6, 1e-5), 3).unwrap();
        let a: Vec<Aim> = plan.aims(4).take(5).collect();
        let b: Vec<Aim> = plan.aims(4).take(5).collect();
        assert_eq!(a, b);
        assert_ne!(plan.aims(5).next(), plan.aims(4).next());
        for aim in &a {
            assert!((0.0..TAU).contains(&aim.phi) && (-1.0..1.0).contains(&aim.fraction));
        }
        let again = ImpactPlan::new(10, &SizeDistribution::mrn(1e-6, 1e-5), 3).unwrap();
        assert_eq!(plan, again);
    }

    #[test]
    fn hit_and_stick_is_a_tree_of_touching_grains() {
        let plan = ImpactPlan::new(60, &SizeDistribution::mrn(2e-6, 2e-5), 11).unwrap();
        let (agg, hits) = plan.hit_and_stick(&touching).unwrap();
        assert_eq!(agg.len(), 60);
        assert_eq!(hits.len(), 59);
        assert_eq!(agg.components(CONTACT_TOLERANCE).len(), 1);
        for (k, h) in hits.iter().enumerate() {
            let (g, p) = (&agg.grains[k + 1], &agg.grains[h.partner]);
            let d = distance(g.position, p.position);
            assert!((d - g.radius - p.radius).abs() < 1e-9 * (g.radius + p.radius));
            assert!(h.partner <= k);
        }
    }
}
