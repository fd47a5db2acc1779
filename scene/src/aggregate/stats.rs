//! Shape statistics of an aggregate: contacts, coordination numbers, radius
//! of gyration, connected components (2D and 3D), 2D porosity and the 3D
//! filling factor.
//!
//! # Contacts
//! Grains i and j are in contact if |x_i - x_j| <= (r_i + r_j)(1 + rel_tol):
//! their disks overlap or touch to within the relative tolerance.
//! [`CONTACT_TOLERANCE`] absorbs the rounding of generated positions.
//!
//! # Mass and area
//! Grains are spheres: the mass of grain i is taken ~ r_i^3. The solid area is
//! A_s = sum pi r_i^2 (the material of a flattened contact is not lost, so
//! contact lenses are not subtracted).
//!
//! # 2D porosity
//! Dominik & Tielens (1997, section 4.8) quote 66% for a BPCA product and 53%
//! after compaction without a definition. Two are offered:
//! - [`Aggregate::porosity`], the primary one: P = 1 - A_s / A_hull, A_hull the
//!   exact area of the convex hull of the disks ([`super::hull`]). A single
//!   disk gives 0; hexagonal packing tends to 1 - pi/(2 sqrt 3) = 0.0931;
//!   a straight chain of n equal touching disks gives
//!   1 - n pi / (pi + 4 (n - 1)), tending to 1 - pi/4.
//! - [`Aggregate::porosity_gyration`]: P_g = 1 - A_s / (pi R_c^2), where R_c is
//!   the radius of the uniform disk with the same radius of gyration as the
//!   grains taken as uniform disks, weighted by area:
//!   R_c^2 = 2 sum r_i^2 (|x_i - x_a|^2 + r_i^2/2) / sum r_i^2, x_a the area
//!   centre. A single disk gives 0; a chain of n gives
//!   1 - n / (1 + 2 (n^2 - 1)/3). Area weights (not mass) make P_g a pure
//!   plane-area measure, >= 0 up to contact lenses. For open, elongated
//!   structures it tends to 1 (a chain: 1 - 3/(2n) for large n), where the
//!   hull porosity saturates (a chain: 1 - pi/4).
//!
//! # 3D filling factor
//! phi = sum r_i^3 / R_c^3, with the characteristic radius
//! R_c = sqrt(5/3) R_g, the radius of the uniform sphere whose radius of
//! gyration is R_g; for N equal grains phi = N (r / R_c)^3 (Mukai et al.
//! 1992; Kozasa et al. 1992; Suyama et al. 2008; Wada et al. 2008;
//! Paszun & Dominik 2009). R_g is that of the grain centres
//! ([`AggregateOf::radius_of_gyration`]), so two touching equal grains have
//! R_g = r and phi = 2 (3/5)^(3/2) = 0.9295, and one grain has none.

use super::hull::convex_hull_area;
use super::space::{dot, sub, Point};
use super::{distance, Aggregate, Aggregate3, AggregateOf, GrainOf};
use crate::GrainId;
use rustc_hash::FxHashMap as HashMap;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Default relative contact tolerance on r_i + r_j.
pub const CONTACT_TOLERANCE: f64 = 1e-9;

/// Summary of [`Aggregate`] shape statistics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShapeStats {
    pub grains: usize,
    pub contacts: usize,
    /// 2 contacts / grains.
    pub mean_coordination: f64,
    /// Mass-weighted radius of gyration (cm).
    pub radius_of_gyration: f64,
    /// Hull porosity.
    pub porosity: f64,
    /// Gyration porosity.
    pub porosity_gyration: f64,
    pub components: usize,
}

/// Summary of [`Aggregate3`] shape statistics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShapeStats3 {
    pub grains: usize,
    pub contacts: usize,
    /// 2 contacts / grains.
    pub mean_coordination: f64,
    /// Mass-weighted radius of gyration (cm).
    pub radius_of_gyration: f64,
    /// Filling factor (module doc); `None` for one grain.
    pub filling_factor: Option<f64>,
    pub components: usize,
}

impl<V: Point> AggregateOf<V> {
    /// Centre of mass, mass ~ r^3 (cm); `None` for no grains.
    pub fn center_of_mass(&self) -> Option<V> {
        (!self.is_empty()).then(|| weighted_centre(&self.grains, 3))
    }

    /// Pairs (i, j), i < j, in contact (module doc), sorted.
    ///
    /// Uses a cell grid of side 2 r_max (1 + rel_tol): O(N) for bounded density.
    pub fn contacts(&self, rel_tol: f64) -> Vec<(usize, usize)> {
        let g = &self.grains;
        let r_max = g.iter().map(|g| g.radius).fold(0.0, f64::max);
        let side = 2.0 * r_max * (1.0 + rel_tol.max(0.0));
        if g.len() < 2 || side <= 0.0 {
            return Vec::new();
        }
        let cell = |p: V| {
            let mut c = V::Cell::default();
            for (k, x) in c.as_mut().iter_mut().enumerate() {
                *x = (p[k] / side).floor() as i64;
            }
            c
        };
        let mut grid: HashMap<V::Cell, Vec<usize>> = HashMap::default();
        for (i, gi) in g.iter().enumerate() {
            grid.entry(cell(gi.position)).or_default().push(i);
        }
        let mut out = Vec::new();
        for (i, gi) in g.iter().enumerate() {
            let c = cell(gi.position);
            // the 3^d cells around c
            for code in 0..3usize.pow(V::DIM as u32) {
                let mut nb = c;
                let mut rest = code;
                for x in nb.as_mut() {
                    *x += (rest % 3) as i64 - 1;
                    rest /= 3;
                }
                for &j in grid.get(&nb).into_iter().flatten() {
                    if j > i {
                        let gj = &g[j];
                        let reach = (gi.radius + gj.radius) * (1.0 + rel_tol);
                        if distance(gi.position, gj.position) <= reach {
                            out.push((i, j));
                        }
                    }
                }
            }
        }
        out.sort_unstable();
        out
    }

    /// Number of contacts of each grain.
    pub fn coordination_numbers(&self, rel_tol: f64) -> Vec<usize> {
        let mut z = vec![0; self.len()];
        for (i, j) in self.contacts(rel_tol) {
            z[i] += 1;
            z[j] += 1;
        }
        z
    }

    /// Mean coordination number 2 n_contacts / N; 0 for no grains.
    pub fn mean_coordination(&self, rel_tol: f64) -> f64 {
        mean_coordination(self.contacts(rel_tol).len(), self.len())
    }

    /// Connected components of the contact graph, each sorted, ordered by
    /// their smallest grain index.
    pub fn components(&self, rel_tol: f64) -> Vec<Vec<usize>> {
        let mut parts = components_of(self.len(), &self.contacts(rel_tol));
        parts.sort_unstable_by_key(|c| c[0]);
        parts
            .into_iter()
            .map(|c| c.into_iter().map(|g| g as usize).collect())
            .collect()
    }

    /// Radius of gyration of the grain centres, mass ~ r^3 (cm):
    /// R_g^2 = sum m_i |x_i - x_cm|^2 / sum m_i. 0 for one grain.
    /// This is the R_g of the mass-radius relation N ~ (R_g / a)^D.
    pub fn radius_of_gyration(&self) -> f64 {
        gyration_sq(&self.grains, 3).sqrt()
    }
}

impl Aggregate3 {
    /// Filling factor phi = sum r_i^3 / R_c^3, R_c = sqrt(5/3) R_g (module
    /// doc); `None` for one grain (whose R_g is zero but for rounding: 5e-20
    /// cm for a 1e-5 cm grain at 3e-5 cm from the origin) or if R_g = 0
    /// (all at one place).
    pub fn filling_factor(&self) -> Option<f64> {
        let rc = (5.0f64 / 3.0).sqrt() * self.radius_of_gyration();
        let solid: f64 = self.grains.iter().map(|g| g.radius.powi(3)).sum();
        (self.len() > 1 && rc > 0.0).then(|| solid / rc.powi(3))
    }

    /// Porosity 1 - phi by the filling factor ([`Self::filling_factor`]);
    /// 0 for fewer than two grains (no R_g), as the 2D hull porosity of one
    /// disk. The 3D counterpart of the 2D
    /// hull porosity ([`Aggregate::porosity`]): the convention of the 3D
    /// literature (Suyama et al. 2008, Wada et al. 2008, Paszun & Dominik
    /// 2009), and exact, where the convex hull of the spheres has no closed
    /// form and parry3d's hull of the centres is flat (zero volume) for up
    /// to three grains and misses the spheres' caps.
    pub fn porosity(&self) -> f64 {
        self.filling_factor().map_or(0.0, |phi| 1.0 - phi)
    }

    /// All statistics at the contact tolerance `rel_tol`.
    pub fn stats(&self, rel_tol: f64) -> ShapeStats3 {
        let pairs = self.contacts(rel_tol);
        let contacts = pairs.len();
        ShapeStats3 {
            grains: self.len(),
            contacts,
            mean_coordination: mean_coordination(contacts, self.len()),
            radius_of_gyration: self.radius_of_gyration(),
            filling_factor: self.filling_factor(),
            components: components_of(self.len(), &pairs).len(),
        }
    }
}

impl Aggregate {
    /// Solid area A_s = sum pi r_i^2 (cm^2).
    pub fn solid_area(&self) -> f64 {
        self.grains.iter().map(|g| PI * g.radius * g.radius).sum()
    }

    /// Exact area of the convex hull of the disks (cm^2).
    pub fn hull_area(&self) -> f64 {
        convex_hull_area(&self.grains)
    }

    /// Hull porosity 1 - A_s / A_hull (module doc); 0 for no grains.
    pub fn porosity(&self) -> f64 {
        if self.is_empty() {
            return 0.0;
        }
        1.0 - self.solid_area() / self.hull_area()
    }

    /// Gyration porosity 1 - A_s / (pi R_c^2) (module doc); 0 for no grains.
    pub fn porosity_gyration(&self) -> f64 {
        if self.is_empty() {
            return 0.0;
        }
        let w: f64 = self.grains.iter().map(|g| g.radius * g.radius).sum();
        let own: f64 = self
            .grains
            .iter()
            .map(|g| g.radius.powi(4) / 2.0)
            .sum::<f64>()
            / w;
        let rc2 = 2.0 * (gyration_sq(&self.grains, 2) + own);
        1.0 - self.solid_area() / (PI * rc2)
    }

    /// All statistics at the contact tolerance `rel_tol`.
    pub fn stats(&self, rel_tol: f64) -> ShapeStats {
        let pairs = self.contacts(rel_tol);
        let contacts = pairs.len();
        ShapeStats {
            grains: self.len(),
            contacts,
            mean_coordination: mean_coordination(contacts, self.len()),
            radius_of_gyration: self.radius_of_gyration(),
            porosity: self.porosity(),
            porosity_gyration: self.porosity_gyration(),
            components: components_of(self.len(), &pairs).len(),
        }
    }
}

/// The fractal dimension D of the least-squares line ln N = D ln R_g + c
/// through `points` (N, R_g), R_g > 0; NaN for fewer than two distinct R_g.
pub fn fractal_dimension(points: &[(usize, f64)]) -> f64 {
    let x: Vec<f64> = points.iter().map(|p| p.1.ln()).collect();
    let y: Vec<f64> = points.iter().map(|p| (p.0 as f64).ln()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

/// The connected components ([`crate::run::fragments`], each sorted) of `n`
/// grains linked by `contacts`.
fn components_of(n: usize, contacts: &[(usize, usize)]) -> Vec<Vec<GrainId>> {
    let pairs = contacts.iter().map(|&(i, j)| (i as GrainId, j as GrainId));
    crate::run::fragments(n, pairs)
}

/// 2 contacts / grains; 0 for no grains.
fn mean_coordination(contacts: usize, grains: usize) -> f64 {
    if grains == 0 {
        0.0
    } else {
        2.0 * contacts as f64 / grains as f64
    }
}

/// Centre with weights r^k (NaN for no grains).
pub fn weighted_centre<V: Point>(grains: &[GrainOf<V>], k: i32) -> V {
    let (mut m, mut x) = (0.0, V::default());
    for g in grains {
        let w = g.radius.powi(k);
        m += w;
        for a in 0..V::DIM {
            x[a] += w * g.position[a];
        }
    }
    for a in 0..V::DIM {
        x[a] /= m;
    }
    x
}

/// sum w_i |x_i - x_w|^2 / sum w_i with w = r^k, about the weighted centre;
/// 0 for no grains.
fn gyration_sq<V: Point>(grains: &[GrainOf<V>], k: i32) -> f64 {
    if grains.is_empty() {
        return 0.0;
    }
    let c = weighted_centre(grains, k);
    let (mut m, mut s) = (0.0, 0.0);
    for g in grains {
        let w = g.radius.powi(k);
        let d = sub(g.position, c);
        m += w;
        s += w * dot(d, d);
    }
    s / m
}

impl std::fmt::Display for ShapeStats {
    /// One line: contacts, coordination, R_g, the two porosities, components.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} contacts, mean coordination {:.3}, R_g = {:.4e} cm, porosity {:.1} % (hull), {:.1} % (gyration), {} component{}",
            self.contacts,
            self.mean_coordination,
            self.radius_of_gyration,
            100.0 * self.porosity,
            100.0 * self.porosity_gyration,
            self.components,
            if self.components == 1 { "" } else { "s" }
        )
    }
}

impl std::fmt::Display for ShapeStats3 {
    /// One line: contacts, coordination, R_g, the filling factor, components.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} contacts, mean coordination {:.3}, R_g = {:.4e} cm, filling factor {}, {} component{}",
            self.contacts,
            self.mean_coordination,
            self.radius_of_gyration,
            self.filling_factor.map_or("-".into(), |f| format!("{f:.4}")),
            self.components,
            if self.components == 1 { "" } else { "s" }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::fractal_dimension;

    #[test]
    fn fractal_dimension_of_a_power_law() {
        // N = 3 R_g^2.5 exactly at R_g = 1, 4, 16: D = 2.5
        let pts = [(3, 1.0), (96, 4.0), (3072, 16.0)];
        assert!((fractal_dimension(&pts) - 2.5).abs() < 1e-12);
        assert!(fractal_dimension(&[(5, 2.0)]).is_nan());
    }
}
