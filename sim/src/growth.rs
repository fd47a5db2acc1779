//! A growth scene grown in a [`Simulation`] of this crate's dimension: each
//! impactor placed on the growing aggregate, the impact run until it is
//! over, the aggregate kept and cooled (the steps of
//! [`coag_scene::growth`]), every run of a scene in parallel ([`run`]). The
//! plan, the records, the velocities and the report are
//! [`coag_scene::growth`]'s, what they need of the dimension in
//! [`coag_scene::growth::space`].

use crate::contact::normal::overlap_ratio;
use crate::critical_energy::{Convention, CriticalEnergies};
use crate::face;
use crate::material::ContactMaterial;
use crate::outcome::{centred_pairs, max_nonrigid_displacement};
use crate::plugin::GrainId;
use crate::run::Frame;
use crate::world::{GrainInit, GrainState, Simulation};
use coag_scene::aggregate::space::along;
use coag_scene::aggregate::{distance, touching, AggregateError, AggregateOf, GrainOf};
use coag_scene::growth::plan::Hit;
use coag_scene::growth::report::{GrowthResultOf, ReferenceOf};
use coag_scene::growth::{
    count_in, difference, Body, GrowthError, GrowthPoint, GrowthRunOf, GrowthSetup, ImpactRecord,
    RunSpec,
};
use coag_scene::outcome::VISIBLE_DISPLACEMENT;
use coag_scene::run::fragments;
use std::collections::HashSet;
use std::time::Instant;

mod settle;
pub use settle::remove_rigid_motion;
use settle::{cool, settle_impact};

/// A position of this dimension.
type P = face::Coords;

/// Builds the reference and grows every run of `setup` (in parallel), whose
/// dimension must be this crate's; `progress(label, record)` after each
/// impact.
pub fn run(
    setup: &GrowthSetup,
    progress: &(dyn Fn(&str, &ImpactRecord) + Sync),
) -> Result<GrowthResultOf<P>, GrowthError> {
    setup.check_dimension(crate::DIMENSION)?;
    let reference = ReferenceOf::of(setup)?;
    let runs = grow_all(setup, progress)?;
    Ok(GrowthResultOf {
        scene: setup.scene.clone(),
        radii: setup.plan.radii.clone(),
        reference,
        runs,
    })
}

/// Grows every run of `setup` in parallel; `progress(label, record)` after
/// each impact.
pub fn grow_all(
    setup: &GrowthSetup,
    progress: &(dyn Fn(&str, &ImpactRecord) + Sync),
) -> Result<Vec<GrowthRunOf<P>>, GrowthError> {
    use rayon::prelude::*;
    setup.check_dimension(crate::DIMENSION)?;
    setup
        .scene
        .runs
        .par_iter()
        .map(|r| grow(setup, r, progress))
        .collect()
}

/// Grows the aggregate of one run.
pub fn grow(
    setup: &GrowthSetup,
    run: &RunSpec,
    progress: &(dyn Fn(&str, &ImpactRecord) + Sync),
) -> Result<GrowthRunOf<P>, GrowthError> {
    setup.check_dimension(crate::DIMENSION)?;
    let clock = Instant::now();
    let mut growing = Growing::new(setup)?;
    let mut impacts = Vec::with_capacity(setup.plan.len().saturating_sub(1));
    for k in 1..setup.plan.len() {
        let record = growing.impact(setup, run, k)?;
        progress(&run.label, &record);
        impacts.push(record);
    }
    Ok(growing.finish(run, impacts, clock))
}

/// The aggregate of one run as it grows: the simulation, the grains of the
/// aggregate and those lost.
struct Growing {
    sim: Simulation,
    /// The aggregate's members (simulation ids, ascending).
    members: Vec<GrainId>,
    /// The impact index of every simulation id.
    impact_of: Vec<u32>,
    /// The impact indices of the grains lost, in order.
    lost: Vec<u32>,
    /// The turn of the aggregate since it was grain 0 alone.
    orientation: <P as GrowthPoint>::Orientation,
}

/// Impact `k` aimed at the aggregate, before it is run: the line, where
/// the grain first touches and where hit-and-stick would stop it, and the
/// numbers of the record known then.
struct Shot {
    hit: Hit<P>,
    radius: f64,
    /// Where the grain first touches (at zero overlap), and its partner there.
    touch_at: P,
    partner_tag: u32,
    partner_radius: f64,
    /// The grain starts this far (cm) before `touch_at`.
    gap: f64,
    speed: f64,
    energy: f64,
    crit: CriticalEnergies,
    aggregate_grains: usize,
    site_grains: usize,
    site_smaller: usize,
    porosity_before: f64,
    porosity_hit_and_stick: f64,
}

impl Shot {
    /// Aims impact `k` of `run` at `target`, turned by `orientation`.
    fn aim(
        setup: &GrowthSetup,
        run: &RunSpec,
        k: usize,
        target: &AggregateOf<P>,
        orientation: &<P as GrowthPoint>::Orientation,
    ) -> Result<Shot, GrowthError> {
        let (scene, plan, material) = (&setup.scene, &setup.plan, &setup.material);
        let rho = material.density;
        // lines are accepted as hit-and-stick accepts them (touching at the
        // JKR equilibrium overlap); the grain starts before its first touch
        let delta0 = |a: f64, b: f64| {
            overlap_ratio(1.0) * ContactMaterial::like(material, a, b).critical_displacement()
        };
        let hit = plan.hit(k, &target.grains, orientation, &delta0)?;
        let radius = plan.radii[k];
        let (touch_at, partner) = hit
            .touch(&target.grains, radius, &touching)?
            .unwrap_or((hit.position, hit.partner));
        let partner = &target.grains[partner];
        let contact = ContactMaterial::like(material, radius, partner.radius);
        let gap = scene.start_gap * contact.critical_displacement();
        let grain_body = Body::sphere(rho, radius);
        let agg_body = Body::aggregate(rho, target.grains.iter().map(|g| g.radius));
        let speed = run.velocity.impact_speed(grain_body, agg_body);
        let mu = grain_body.mass * agg_body.mass / (grain_body.mass + agg_body.mass);
        let energy = 0.5 * mu * speed * speed;
        let crit = CriticalEnergies::new(&contact, scene.physics.xi_crit, Convention::Equations)
            .map_err(|e| AggregateError::new(e.name.clone(), e.reason.clone()))?;
        let site: Vec<&GrainOf<P>> = target
            .grains
            .iter()
            .filter(|g| distance(g.position, touch_at) < 3.0 * radius)
            .collect();
        let site_smaller = site.iter().filter(|g| g.radius < radius).count();
        let porosity_before = P::porosity(target);
        let mut stuck_there = target.clone();
        stuck_there.grains.push(GrainOf {
            position: hit.position,
            radius,
            tag: k as u32,
        });
        let porosity_hit_and_stick = P::porosity(&stuck_there);
        Ok(Shot {
            radius,
            touch_at,
            partner_tag: partner.tag,
            partner_radius: partner.radius,
            gap,
            speed,
            energy,
            crit,
            aggregate_grains: target.len(),
            site_grains: site.len(),
            site_smaller,
            porosity_before,
            porosity_hit_and_stick,
            hit,
        })
    }
}

/// How the bonds of the grains present changed in an impact, and which of
/// them the aggregate keeps.
struct BondChanges {
    /// The grains that left the aggregate (simulation ids).
    lost: Vec<GrainId>,
    /// The grains of the aggregate after the impact, of those present.
    kept: Vec<GrainId>,
    /// Whether the impactor is in the aggregate.
    stuck: bool,
    new_contacts: usize,
    /// New bonds between grains of the old aggregate.
    internal_new: usize,
    broken: usize,
    projectile_contacts: usize,
    /// The old members still in the aggregate.
    kept_old: Vec<GrainId>,
}

impl BondChanges {
    /// The changes from the bonds `initial`, the old aggregate being
    /// `members`, `present` those and the impactor `id`: the aggregate is
    /// the fragment holding most of the old members.
    fn of(
        sim: &Simulation,
        members: &[GrainId],
        present: &[GrainId],
        id: GrainId,
        initial: &HashSet<(GrainId, GrainId)>,
    ) -> BondChanges {
        let final_pairs: Vec<(GrainId, GrainId)> = bonded_pairs(sim).collect();
        let frags = fragments(sim.adhesion.grains().len(), final_pairs.iter().copied());
        let old: HashSet<GrainId> = members.iter().copied().collect();
        let main = frags
            .iter()
            .max_by(|a, b| {
                let (na, nb) = (count_in(a, &old), count_in(b, &old));
                na.cmp(&nb).then(b[0].cmp(&a[0]))
            })
            .expect("at least one fragment");
        let main_set: HashSet<GrainId> = main.iter().copied().collect();
        let lost: Vec<GrainId> = present
            .iter()
            .copied()
            .filter(|g| !main_set.contains(g))
            .collect();
        let final_set: HashSet<(GrainId, GrainId)> = final_pairs.iter().copied().collect();
        let new_pairs: Vec<&(GrainId, GrainId)> = final_pairs
            .iter()
            .filter(|p| !initial.contains(p))
            .collect();
        let internal_new = new_pairs
            .iter()
            .filter(|p| old.contains(&p.0) && old.contains(&p.1))
            .count();
        let present_set: HashSet<GrainId> = present.iter().copied().collect();
        let mut kept: Vec<GrainId> = main
            .iter()
            .copied()
            .filter(|g| present_set.contains(g))
            .collect();
        kept.sort_unstable();
        BondChanges {
            lost,
            kept,
            stuck: main_set.contains(&id),
            new_contacts: new_pairs.len(),
            internal_new,
            broken: initial.iter().filter(|p| !final_set.contains(p)).count(),
            projectile_contacts: final_pairs
                .iter()
                .filter(|p| p.0 == id || p.1 == id)
                .count(),
            kept_old: members
                .iter()
                .copied()
                .filter(|g| main_set.contains(g))
                .collect(),
        }
    }
}

impl Growing {
    /// The simulation of grain 0 alone.
    fn new(setup: &GrowthSetup) -> Result<Growing, GrowthError> {
        let first = GrainInit {
            material: 0,
            radius: setup.plan.radii[0],
            position: P::default(),
            velocity: P::default(),
            spin: Default::default(),
            tag: 0,
        };
        let sim = Simulation::new(
            vec![setup.material.clone()],
            &[],
            &[first],
            setup.options,
            &setup.scene.time_step,
        )?;
        Ok(Growing {
            sim,
            members: vec![0],
            impact_of: vec![0],
            lost: Vec::new(),
            orientation: P::UNTURNED,
        })
    }

    /// Impact `k` of `run`: the grain aimed and shot, the impact run until
    /// it is over, the grains lost removed and the aggregate cooled.
    fn impact(
        &mut self,
        setup: &GrowthSetup,
        run: &RunSpec,
        k: usize,
    ) -> Result<ImpactRecord, GrowthError> {
        let scene = &setup.scene;
        let target = aggregate_of(&self.sim, &self.members, &self.impact_of);
        let shot = Shot::aim(setup, run, k, &target, &self.orientation)?;
        let u = shot.hit.direction;
        let sim = &mut self.sim;
        let id = sim.add_grain(
            &GrainInit {
                material: 0,
                radius: shot.radius,
                position: along(shot.touch_at, -shot.gap, u),
                velocity: u.map(|c| shot.speed * c),
                spin: Default::default(),
                tag: k as u32,
            },
            &scene.time_step,
        )?;
        self.impact_of.push(k as u32);
        debug_assert_eq!(self.impact_of.len(), sim.adhesion.grains().len());
        let mut present = self.members.clone();
        present.push(id);
        let before = frame_of(sim, &present);
        let initial: HashSet<(GrainId, GrainId)> = bonded_pairs(sim).collect();
        let dissipated_before = sim.ledger().dissipated;
        let reference = shot.energy + shot.crit.fc_delta_c();
        let settling = settle_impact(sim, &scene.settle, &present, reference)?;
        let after = frame_of(sim, &present);
        let dissipated = difference(sim.ledger().dissipated, dissipated_before);

        let changes = BondChanges::of(sim, &self.members, &present, id, &initial);
        let max_displacement = max_nonrigid_displacement(&before, &after, &changes.kept_old);
        for &g in &changes.lost {
            if let Some(body) = sim.adhesion.remove_grain(g) {
                sim.world.remove_body_with_colliders(body, true);
            }
            self.lost.push(self.impact_of[g as usize]);
        }
        self.members = changes.kept.clone();
        let porosity_after = P::porosity(&aggregate_of(sim, &self.members, &self.impact_of));

        let (cooling_steps, cooling_energy) = cool(sim, &self.members, &scene.cooling)?;
        // the turn of the new aggregate against hit-and-stick placement
        let mut placed = before;
        placed.grains[id as usize].position = shot.hit.position;
        let mut fitted = changes.kept_old.clone();
        if changes.stuck {
            fitted.push(id);
        }
        let turned = rigid_turn(&placed, &frame_of(sim, &fitted), &fitted);
        let (impact_orientation, orientation_vector) = P::record_turn(&self.orientation);
        self.orientation = P::compose(&turned, &self.orientation);
        let (turned, turned_vector) = P::record_turn(&turned);
        let (phi, polar, fraction) = P::record_aim(&shot.hit.aim);
        let (broken, internal_new) = (changes.broken, changes.internal_new);
        Ok(ImpactRecord {
            impact: k as u32,
            radius: shot.radius,
            speed: shot.speed,
            energy: shot.energy,
            e_roll: shot.crit.E_roll,
            e_break: shot.crit.E_break,
            aggregate_grains: shot.aggregate_grains,
            candidate: shot.hit.candidate,
            phi,
            polar,
            fraction,
            orientation: impact_orientation,
            orientation_vector,
            turned,
            turned_vector,
            partner: shot.partner_tag,
            partner_radius: shot.partner_radius,
            site_grains: shot.site_grains,
            site_smaller: shot.site_smaller,
            stuck: changes.stuck,
            lost: changes
                .lost
                .iter()
                .map(|&g| self.impact_of[g as usize])
                .collect(),
            new_contacts: changes.new_contacts,
            internal_new_contacts: internal_new,
            projectile_contacts: changes.projectile_contacts,
            broken_contacts: broken,
            max_displacement,
            restructured: broken > 0 || internal_new > 0 || max_displacement > VISIBLE_DISPLACEMENT,
            porosity_before: shot.porosity_before,
            porosity_hit_and_stick: shot.porosity_hit_and_stick,
            porosity_after,
            compaction: shot.porosity_hit_and_stick - porosity_after,
            finish: settling.finish,
            duration: settling.duration,
            steps: settling.steps,
            ledger_error: settling.ledger_error,
            dissipated,
            cooling_steps,
            cooling_energy,
        })
    }

    /// The run's record: the final aggregate, its bonds and the grains lost.
    fn finish(self, run: &RunSpec, impacts: Vec<ImpactRecord>, clock: Instant) -> GrowthRunOf<P> {
        let (sim, impact_of) = (&self.sim, &self.impact_of);
        let aggregate = aggregate_of(sim, &self.members, impact_of);
        let member_set: HashSet<GrainId> = self.members.iter().copied().collect();
        let mut contacts: Vec<(u32, u32)> = bonded_pairs(sim)
            .filter(|(i, j)| member_set.contains(i) && member_set.contains(j))
            .map(|(i, j)| {
                let (a, b) = (impact_of[i as usize], impact_of[j as usize]);
                (a.min(b), a.max(b))
            })
            .collect();
        contacts.sort_unstable();
        let max_ledger_error = impacts.iter().map(|i| i.ledger_error).fold(0.0, f64::max);
        GrowthRunOf {
            label: run.label.clone(),
            velocity: run.velocity,
            impacts,
            porosity: P::porosity(&aggregate),
            porosity_gyration: P::porosity_gyration(&aggregate),
            aggregate,
            contacts,
            lost: self.lost,
            simulated_time: sim.time(),
            steps: sim.steps(),
            max_ledger_error,
            wall_seconds: clock.elapsed().as_secs_f64(),
        }
    }
}

/// Bonded pairs (i < j) of the simulation.
fn bonded_pairs(sim: &Simulation) -> impl Iterator<Item = (GrainId, GrainId)> + '_ {
    sim.adhesion.contacts().iter().map(|c| (c.i, c.j))
}

/// The grains `ids` as an aggregate (cgs), tags = impact indices.
fn aggregate_of(sim: &Simulation, ids: &[GrainId], impact_of: &[u32]) -> AggregateOf<P> {
    AggregateOf {
        grains: ids
            .iter()
            .map(|&g| {
                let s = sim.grain_state(g);
                GrainOf {
                    position: s.position,
                    radius: s.radius,
                    tag: impact_of[g as usize],
                }
            })
            .collect(),
    }
}

/// A frame indexed by grain id in which only `ids` hold real states (the
/// others are never read).
fn frame_of(sim: &Simulation, ids: &[GrainId]) -> Frame {
    let blank = GrainState {
        position: P::default().map(|_| f64::NAN),
        velocity: P::default(),
        angle: Default::default(),
        spin: Default::default(),
        radius: 1.0,
        mass: 1.0,
        tag: u32::MAX,
    };
    let mut grains = vec![blank; sim.adhesion.grains().len()];
    for &g in ids {
        grains[g as usize] = sim.grain_state(g);
    }
    Frame {
        time: sim.time(),
        grains,
        contacts: bonded_pairs(sim).collect(),
        broken: Vec::new(),
        surfaces: Vec::new(),
    }
}

/// The turn of the best rigid fit (mass weighted: 2D Procrustes, 3D
/// Kabsch) of `grains` from frame `a` to frame `b`; none for fewer than two.
fn rigid_turn(a: &Frame, b: &Frame, grains: &[GrainId]) -> <P as GrowthPoint>::Orientation {
    if grains.len() < 2 {
        return P::UNTURNED;
    }
    P::fit_turn(&centred_pairs(a, b, grains))
}
