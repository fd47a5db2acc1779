//! Results of a growth scene: the hit-and-stick reference, per-size
//! summaries of where compaction happened, the comparison of contact
//! networks, and a text report.

use super::{GrowthPoint, GrowthRunOf, GrowthScene, GrowthSetup, ImpactRecord, VelocityModel};
use crate::aggregate::{AggregateError, AggregateOf, CONTACT_TOLERANCE};
use crate::contact::normal::overlap_ratio;
use crate::material::ContactMaterial;
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::fmt::Write;

/// The hit-and-stick (BPCA) aggregate of the plan: no physics, each grain
/// stuck at the JKR equilibrium overlap where its line first touches.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Reference")]
pub struct ReferenceOf<V> {
    /// Tags are impact indices.
    pub aggregate: AggregateOf<V>,
    /// Geometric contacts (to [`CONTACT_TOLERANCE`]) as impact-index pairs.
    pub contacts: Vec<(u32, u32)>,
    /// Candidate line used by each impact (index k - 1).
    pub candidates: Vec<usize>,
    /// As [`GrowthRunOf::porosity`] and [`GrowthRunOf::porosity_gyration`].
    pub porosity: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub porosity_gyration: Option<f64>,
}

/// The hit-and-stick reference in the plane.
pub type Reference = ReferenceOf<[f64; 2]>;
/// The hit-and-stick reference in space.
pub type Reference3 = ReferenceOf<[f64; 3]>;

impl<V: GrowthPoint> ReferenceOf<V> {
    pub fn of(setup: &GrowthSetup) -> Result<ReferenceOf<V>, AggregateError> {
        let m = &setup.material;
        let delta0 = |a: f64, b: f64| {
            overlap_ratio(1.0) * ContactMaterial::like(m, a, b).critical_displacement()
        };
        let (aggregate, hits) = setup.plan.hit_and_stick::<V>(&delta0)?;
        let contacts = aggregate
            .contacts(CONTACT_TOLERANCE)
            .into_iter()
            .map(|(i, j)| (i as u32, j as u32))
            .collect();
        Ok(ReferenceOf {
            porosity: V::porosity(&aggregate),
            porosity_gyration: V::porosity_gyration(&aggregate),
            aggregate,
            contacts,
            candidates: hits.iter().map(|h| h.candidate).collect(),
        })
    }
}

/// Everything a growth scene produced (written as `growth.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "GrowthResult")]
pub struct GrowthResultOf<V> {
    pub scene: GrowthScene,
    /// Radii of the plan (cm).
    pub radii: Vec<f64>,
    pub reference: ReferenceOf<V>,
    pub runs: Vec<GrowthRunOf<V>>,
}

/// The result of a 2D growth scene.
pub type GrowthResult = GrowthResultOf<[f64; 2]>;
/// The result of a 3D growth scene.
pub type GrowthResult3 = GrowthResultOf<[f64; 3]>;

impl<V: GrowthPoint> GrowthResultOf<V> {
    /// Reads a `growth.json`.
    pub fn load(path: &std::path::Path) -> Result<GrowthResultOf<V>, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Writes `growth.json` into `dir` (created if needed); returns its path.
    pub fn save(&self, dir: &std::path::Path) -> Result<std::path::PathBuf, String> {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create output folder {}: {e}", dir.display()))?;
        let path = dir.join("growth.json");
        let text = serde_json::to_string(self).map_err(|e| e.to_string())?;
        std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        Ok(path)
    }
}

/// Two contact networks compared pair by pair (impact indices).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NetworkComparison {
    /// Pairs of the reference missing in the run.
    pub missing: Vec<(u32, u32)>,
    /// Pairs of the run absent from the reference.
    pub extra: Vec<(u32, u32)>,
}

impl NetworkComparison {
    pub fn of(reference: &[(u32, u32)], run: &[(u32, u32)]) -> NetworkComparison {
        let a: BTreeSet<(u32, u32)> = reference.iter().copied().collect();
        let b: BTreeSet<(u32, u32)> = run.iter().copied().collect();
        NetworkComparison {
            missing: a.difference(&b).copied().collect(),
            extra: b.difference(&a).copied().collect(),
        }
    }

    pub fn identical(&self) -> bool {
        self.missing.is_empty() && self.extra.is_empty()
    }
}

/// The hit-and-stick network of a run on its own aggregate: every grain that
/// stuck bonded to the grain it first touched, (smaller, larger) impact index.
pub fn stick_tree<V>(run: &GrowthRunOf<V>) -> Vec<(u32, u32)> {
    let mut v: Vec<(u32, u32)> = run
        .impacts
        .iter()
        .filter(|i| i.stuck)
        .map(|i| (i.partner.min(i.impact), i.partner.max(i.impact)))
        .collect();
    v.sort_unstable();
    v
}

/// How many impacts of `run`, from the first on, stuck to the grain the
/// hit-and-stick reference put them on (the same (partner, impact) contact).
pub fn agreeing_impacts<V>(run: &GrowthRunOf<V>, reference: &ReferenceOf<V>) -> usize {
    run.impacts
        .iter()
        .take_while(|i| reference.contacts.contains(&(i.partner, i.impact)))
        .count()
}

/// Impacts of grains with radius in [lo, hi) (the last bin includes hi).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SizeBin {
    pub lo: f64,
    pub hi: f64,
    pub impacts: usize,
    pub bounced: usize,
    pub restructured: usize,
    pub mean_speed: f64,
    /// Median of energy / E_roll of the first contact.
    pub median_energy_over_roll: f64,
    /// Sum of [`ImpactRecord::compaction`].
    pub compaction: f64,
    pub internal_new_contacts: usize,
    pub broken_contacts: usize,
    pub lost_grains: usize,
    /// Mean number of smaller grains at the site ([`ImpactRecord::site_smaller`])
    /// of the restructured impacts, and of the others (0 if none).
    pub site_smaller_restructured: f64,
    pub site_smaller_other: f64,
}

/// Per-size summary over `bins` logarithmic bins from `lo` to `hi` (one
/// bin if `lo` = `hi`).
pub fn by_size(impacts: &[ImpactRecord], lo: f64, hi: f64, bins: usize) -> Vec<SizeBin> {
    // one grain size (lo = hi): one bin, not empty ones before it
    let bins = if lo < hi { bins.max(1) } else { 1 };
    let edge = |k: usize| lo * (hi / lo).powf(k as f64 / bins as f64);
    (0..bins)
        .map(|k| {
            let (a, b) = (edge(k), edge(k + 1));
            let last = k + 1 == bins;
            let sel: Vec<&ImpactRecord> = impacts
                .iter()
                .filter(|r| r.radius >= a && (r.radius < b || (last && r.radius <= b)))
                .collect();
            let n = sel.len();
            let mut ratios: Vec<f64> = sel.iter().map(|r| r.energy / r.e_roll).collect();
            ratios.sort_by(f64::total_cmp);
            SizeBin {
                lo: a,
                hi: b,
                impacts: n,
                bounced: sel.iter().filter(|r| !r.stuck).count(),
                restructured: sel.iter().filter(|r| r.restructured).count(),
                mean_speed: if n > 0 {
                    sel.iter().map(|r| r.speed).sum::<f64>() / n as f64
                } else {
                    0.0
                },
                median_energy_over_roll: if n > 0 { ratios[n / 2] } else { 0.0 },
                compaction: sel.iter().map(|r| r.compaction).sum(),
                internal_new_contacts: sel.iter().map(|r| r.internal_new_contacts).sum(),
                broken_contacts: sel.iter().map(|r| r.broken_contacts).sum(),
                lost_grains: sel.iter().map(|r| r.lost.len()).sum(),
                site_smaller_restructured: mean(
                    sel.iter()
                        .filter(|r| r.restructured)
                        .map(|r| r.site_smaller as f64),
                ),
                site_smaller_other: mean(
                    sel.iter()
                        .filter(|r| !r.restructured)
                        .map(|r| r.site_smaller as f64),
                ),
            }
        })
        .collect()
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (mut n, mut s) = (0usize, 0.0);
    for x in v {
        n += 1;
        s += x;
    }
    if n > 0 {
        s / n as f64
    } else {
        0.0
    }
}

/// The impacts that removed most porosity, largest compaction first.
pub fn strongest(impacts: &[ImpactRecord], n: usize) -> Vec<&ImpactRecord> {
    let mut v: Vec<&ImpactRecord> = impacts.iter().collect();
    v.sort_by(|a, b| {
        b.compaction
            .total_cmp(&a.compaction)
            .then(a.impact.cmp(&b.impact))
    });
    v.truncate(n);
    v
}

/// "porosity p % (hull), g % (gyration)" in 2D, "porosity p % (filling
/// factor f)" in 3D.
fn porosities(porosity: f64, gyration: Option<f64>) -> String {
    match gyration {
        Some(g) => format!(
            "porosity {:.1} % (hull), {:.1} % (gyration)",
            100.0 * porosity,
            100.0 * g
        ),
        None => format!(
            "porosity {:.1} % (filling factor {:.3})",
            100.0 * porosity,
            1.0 - porosity
        ),
    }
}

/// A plain-text report of a growth result.
pub fn text<V>(result: &GrowthResultOf<V>) -> String {
    let mut s = String::new();
    let sc = &result.scene;
    let d = &sc.distribution;
    let _ = writeln!(
        s,
        "growth: {} grains of {}, dn/da ~ a^-{} for {:.3} - {:.3} micron, seed {}",
        sc.n_grains,
        sc.material,
        d.exponent,
        d.a_min * 1e4,
        d.a_max * 1e4,
        sc.seed
    );
    let r = &result.reference;
    let _ = writeln!(
        s,
        "columns: restr = restructured impacts; E/E_roll median; compaction = sum of hit-and-stick minus actual porosity; +cont = contacts made between grains already in the aggregate; site< = mean number of smaller grains within 3 radii of the impact point, restructured / other impacts"
    );
    let _ = writeln!(
        s,
        "hit and stick (BPCA): {}, {} contacts",
        porosities(r.porosity, r.porosity_gyration),
        r.contacts.len()
    );
    for run in &result.runs {
        let _ = writeln!(s, "\n[{}] {:?}", run.label, run.velocity);
        if let VelocityModel::Draine(t) = &run.velocity {
            let rho = crate::material::Material::by_name(&sc.material).map_or(1.0, |m| m.density);
            let (t0, t1) = (
                t.sphere_stopping_time(rho, d.a_min),
                t.sphere_stopping_time(rho, d.a_max),
            );
            let _ = writeln!(
                s,
                "  cloud: rho_g = {:.3e} g/cm^3, v_th = {:.0} cm/s, t_max = {:.2e} s, Kolmogorov time {:.2e} s; stopping times {:.2e} s (a_min) to {:.2e} s (a_max), {:.0} to {:.0} cm/s against the gas",
                t.gas_density(),
                t.thermal_speed(),
                t.largest_eddy_time(),
                t.kolmogorov_time(),
                t0,
                t1,
                t.speed_relative_to_gas(t0),
                t.speed_relative_to_gas(t1)
            );
        }
        let bounced = run.impacts.iter().filter(|i| !i.stuck).count();
        let restructured = run.impacts.iter().filter(|i| i.restructured).count();
        let _ = writeln!(
            s,
            "  {}; {} grains, {} contacts; {} bounced, {} lost in all; {} impacts restructured",
            porosities(run.porosity, run.porosity_gyration),
            run.aggregate.grains.len(),
            run.contacts.len(),
            bounced,
            run.lost.len(),
            restructured
        );
        let own = NetworkComparison::of(&stick_tree(run), &run.contacts);
        let net = NetworkComparison::of(&r.contacts, &run.contacts);
        let _ = writeln!(
            s,
            "  contacts against hit and stick on its own aggregate: {} missing, {} extra; against the BPCA of the same sequence: {} missing, {} extra",
            own.missing.len(),
            own.extra.len(),
            net.missing.len(),
            net.extra.len()
        );
        let _ = writeln!(
            s,
            "  simulated {:.3e} s in {} steps, {:.0} s wall; largest ledger error {:.1e} of an impact's energy",
            run.simulated_time, run.steps, run.wall_seconds, run.max_ledger_error
        );
        let over = run.impacts.iter().filter(|i| i.ledger_error > 1e-3).count();
        if over > 0 {
            let _ = writeln!(
                s,
                "  the ledger passed 1e-3 in {over} impacts: a longer time_step.event_hold (256) or speed_rule: bound keeps it lower (docs/numerics.md, \"The hold\")"
            );
        }
        let _ = writeln!(
            s,
            "  {:>15} {:>7} {:>7} {:>6} {:>10} {:>10} {:>10} {:>6} {:>6} {:>13}",
            "radius (um)",
            "impacts",
            "bounced",
            "restr",
            "<v> cm/s",
            "E/E_roll",
            "compaction",
            "+cont",
            "broken",
            "site< r/other"
        );
        for b in by_size(&run.impacts, d.a_min, d.a_max, 5) {
            let _ = writeln!(
                s,
                "  {:>6.3} - {:>6.3} {:>7} {:>7} {:>6} {:>10.1} {:>10.3} {:>9.2}% {:>6} {:>6} {:>6.1}/{:<6.1}",
                b.lo * 1e4,
                b.hi * 1e4,
                b.impacts,
                b.bounced,
                b.restructured,
                b.mean_speed,
                b.median_energy_over_roll,
                100.0 * b.compaction,
                b.internal_new_contacts,
                b.broken_contacts,
                b.site_smaller_restructured,
                b.site_smaller_other
            );
        }
        let top = strongest(&run.impacts, 8);
        if top.iter().any(|i| i.compaction > 0.0) {
            let _ = writeln!(s, "  strongest compaction:");
            for i in top.iter().filter(|i| i.compaction > 0.0) {
                let _ = writeln!(
                    s,
                    "    impact {:>4}: a = {:.3} um, v = {:.0} cm/s, E/E_roll = {:.2}, onto {} grains (partner {:.3} um; {} of {} site grains smaller): porosity -{:.2} %, {} new internal contacts, {} broken, displacement {:.2} a",
                    i.impact,
                    i.radius * 1e4,
                    i.speed,
                    i.energy / i.e_roll,
                    i.aggregate_grains,
                    i.partner_radius * 1e4,
                    i.site_smaller,
                    i.site_grains,
                    100.0 * i.compaction,
                    i.internal_new_contacts,
                    i.broken_contacts,
                    i.max_displacement
                );
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn network_comparison() {
        let c = NetworkComparison::of(&[(0, 1), (1, 2)], &[(0, 1), (1, 3)]);
        assert_eq!(c.missing, vec![(1, 2)]);
        assert_eq!(c.extra, vec![(1, 3)]);
        assert!(!c.identical());
        assert!(NetworkComparison::of(&[(0, 1)], &[(0, 1)]).identical());
    }

    #[test]
    fn one_grain_size_is_one_bin() {
        let one = by_size(&[], 1e-5, 1e-5, 5);
        assert_eq!(one.len(), 1);
        assert_eq!((one[0].lo, one[0].hi), (1e-5, 1e-5));
        assert_eq!(by_size(&[], 1e-6, 1e-5, 5).len(), 5);
    }
}
