//! Relaxation and collision outcomes in 3D (`coag::spatial::relax`,
//! `coag::spatial::outcome`): a relaxed BPCA cluster at rest with its
//! contacts kept, the Kabsch fit against a known rotation, the bond angles
//! against a known bend, sticking and bouncing of two grains about the
//! loop-energy velocity, and the energy budget.

use coag::aggregate::space::Point;
use coag::aggregate::{Aggregate3, SizeDistribution};
use coag::contact::normal::overlap_ratio;
use coag::contact::ModelOptions;
use coag::material::{ContactMaterial, Material};
use coag::planar::{outcome, run};
use coag::spatial::outcome::{
    max_bond_angle_change, max_nonrigid_displacement, run_collision, Frame, Settle,
};
use coag::spatial::plugin::GrainId;
use coag::spatial::relax::{relax, RelaxSettings};
use coag::spatial::world::{GrainInit, GrainState, Simulation, SpeedRule, TimeStepControl};
use glam::DQuat;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::{BTreeSet, HashSet};

use crate::common::dims::{self, relax_and_check, relax_default};

const R: f64 = 1e-5;

fn ice() -> Material {
    Material::by_name("ice").unwrap()
}

fn sim(grains: &[GrainInit]) -> Simulation {
    sim_under(grains, SpeedRule::default())
}

fn sim_under(grains: &[GrainInit], speed_rule: SpeedRule) -> Simulation {
    let control = TimeStepControl {
        speed_rule,
        ..TimeStepControl::default()
    };
    Simulation::new(vec![ice()], &[], grains, ModelOptions::default(), &control).unwrap()
}

fn bonds(sim: &Simulation) -> BTreeSet<(GrainId, GrainId)> {
    sim.adhesion.contacts().iter().map(|c| (c.i, c.j)).collect()
}

/// A 40-grain 3D BPCA cluster of 1e-5 cm ice grains whose stuck pairs sit
/// at half the JKR equilibrium overlap delta0: every contact is pulled in,
/// the cluster is out of equilibrium.
fn loose_cluster(seed: u64) -> Vec<GrainInit> {
    let m = ice();
    let half = |a: f64, b: f64| {
        0.5 * overlap_ratio(1.0) * ContactMaterial::like(&m, a, b).critical_displacement()
    };
    at_rest(&Aggregate3::bpca(40, &SizeDistribution::Single { radius: R }, 0, seed, &half).unwrap())
}

/// The grains of `a`, material 0, tag 0, at rest.
fn at_rest(a: &Aggregate3) -> Vec<GrainInit> {
    a.grains
        .iter()
        .map(|g| GrainInit {
            material: 0,
            radius: g.radius,
            position: g.position,
            velocity: [0.0; 3],
            spin: [0.0; 3],
            tag: 0,
        })
        .collect()
}

#[test]
fn relaxation_3d_leaves_a_bpca_cluster_at_rest_with_its_contacts() {
    // a tree of 40 grains: 39 contacts, all kept; at rest: the free cluster
    // (no damping) never holds more kinetic energy than the residual bound,
    // itself below 1e-6 F_c delta_c (measured: 6.5 F_c delta_c generated,
    // one round of 240 steps, residual 4.9e-7 F_c delta_c, largest free
    // kinetic energy 4.2e-7 F_c delta_c)
    let generated = loose_cluster(3);
    let (relaxed, report, e_c) = relax_and_check!(relax, sim, generated.clone(), 39, 10_000);
    assert!(report.initial_energy > 1.0 * e_c, "{report:?}");
    assert!(report.rounds >= 1 && report.steps > 0, "{report:?}");
    // pulled in by about delta0 / 2 per contact, a fraction of a radius
    assert!(report.max_displacement < 0.1 * R, "{report:?}");
    // internal forces: the centre of mass (equal grains: the mean position)
    // stays put; same input, same output, bit for bit
    let mean =
        |g: &[GrainInit]| [0, 1, 2].map(|k| g.iter().map(|x| x.position[k]).sum::<f64>() / 40.0);
    let (c0, c1) = (mean(&generated), mean(&relaxed));
    assert!(
        (0..3).all(|k| (c0[k] - c1[k]).abs() < 1e-18),
        "{c0:?} {c1:?}"
    );
    let (again, _) = relax_default!(relax, &generated).unwrap();
    assert!(relaxed
        .iter()
        .zip(&again)
        .all(|(a, b)| a.position == b.position));
}

fn state(p: [f64; 3]) -> GrainState {
    GrainState {
        position: p,
        velocity: [0.0; 3],
        angle: DQuat::IDENTITY,
        spin: [0.0; 3],
        radius: R,
        mass: 1.0,
        tag: 0,
    }
}

fn frame_of(points: &[[f64; 3]], contacts: &[(GrainId, GrainId)]) -> Frame {
    Frame {
        time: 0.0,
        grains: points.iter().map(|&p| state(p)).collect(),
        contacts: contacts.to_vec(),
        broken: vec![],
        surfaces: vec![],
    }
}

fn apply(m: &[[f64; 3]; 3], t: [f64; 3], p: [f64; 3]) -> [f64; 3] {
    <[f64; 3]>::rotate_onto(m, p, t)
}

#[test]
fn kabsch_fit_recovers_a_rotation_and_a_rigid_motion_is_not_restructuring() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for _ in 0..20 {
        let m = <[f64; 3]>::random_rotation(&mut rng);
        let t = [3.0 * R, -R, 7.0 * R];
        let p: Vec<[f64; 3]> = (0..30)
            .map(|_| [0; 3].map(|_| 10.0 * R * (rng.random::<f64>() - 0.5)))
            .collect();
        let q: Vec<[f64; 3]> = p.iter().map(|&x| apply(&m, t, x)).collect();
        // the fit of the centred pairs is the rotation drawn
        let mean = |v: &[[f64; 3]]| {
            let mut c = [0.0; 3];
            for x in v {
                for k in 0..3 {
                    c[k] += x[k] / v.len() as f64;
                }
            }
            c
        };
        let (cp, cq) = (mean(&p), mean(&q));
        let pairs: Vec<(f64, [f64; 3], [f64; 3])> = p
            .iter()
            .zip(&q)
            .map(|(a, b)| {
                (
                    1.0,
                    [0, 1, 2].map(|k| a[k] - cp[k]),
                    [0, 1, 2].map(|k| b[k] - cq[k]),
                )
            })
            .collect();
        let fit = <[f64; 3]>::fit_rotation(&pairs);
        for i in 0..3 {
            for j in 0..3 {
                assert!((fit[i][j] - m[i][j]).abs() < 1e-12, "{fit:?} against {m:?}");
            }
        }
        // frames: rigidly moved, no non-rigid displacement and no bond angle change
        let ids: Vec<GrainId> = (0..p.len() as GrainId).collect();
        let chain: Vec<(GrainId, GrainId)> = (1..p.len() as GrainId).map(|i| (i - 1, i)).collect();
        let (a, b) = (frame_of(&p, &chain), frame_of(&q, &chain));
        assert!(max_nonrigid_displacement(&a, &b, &ids) < 1e-10);
        let kept: HashSet<_> = chain.iter().copied().collect();
        assert!(max_bond_angle_change(&a, &b, &kept, &kept) < 1e-12);
    }
}

#[test]
fn bond_angle_and_nonrigid_displacement_of_a_bent_chain() {
    // three grains in a straight line along x; the third swung by theta about
    // the middle one in the plane normal to (0, 1, 1): the bond angle at the
    // middle changes by theta (from pi to pi - theta)
    let theta: f64 = 0.3;
    let d = 2.0 * R;
    let straight = [[-d, 0.0, 0.0], [0.0; 3], [d, 0.0, 0.0]];
    let (s, c) = theta.sin_cos();
    let n = [0.0, 1.0 / 2f64.sqrt(), 1.0 / 2f64.sqrt()];
    // x rotated about n: x cos + (n x x) sin, n x x = (0, n_z, -n_y)
    let bent = [
        straight[0],
        straight[1],
        [d * c, d * s * n[2], -d * s * n[1]],
    ];
    let bonds = [(0, 1), (1, 2)];
    let kept: HashSet<_> = bonds.iter().copied().collect();
    let (a, b) = (frame_of(&straight, &bonds), frame_of(&bent, &bonds));
    let change = max_bond_angle_change(&a, &b, &kept, &kept);
    assert!((change - theta).abs() < 1e-12, "{change}");
    // the same chain in the plane z = 0, bent in that plane: 3D and 2D agree
    // on the bond angle and on the non-rigid displacement (the best rigid
    // motion of three grains in a plane is a rotation in that plane)
    let flat = [straight[0], straight[1], [d * c, d * s, 0.0]];
    let b3 = frame_of(&flat, &bonds);
    let to_2d = |f: &Frame| run::Frame {
        time: 0.0,
        grains: f
            .grains
            .iter()
            .map(|g| coag::planar::world::GrainState {
                position: [g.position[0], g.position[1]],
                velocity: [0.0; 2],
                angle: 0.0,
                spin: 0.0,
                radius: g.radius,
                mass: g.mass,
                tag: g.tag,
            })
            .collect(),
        contacts: f.contacts.clone(),
        broken: vec![],
        surfaces: vec![],
    };
    let (a2, b2) = (to_2d(&a), to_2d(&b3));
    let ids = [0, 1, 2];
    let (n3, n2) = (
        max_nonrigid_displacement(&a, &b3, &ids),
        outcome::max_nonrigid_displacement(&a2, &b2, &ids),
    );
    assert!(n2 > 0.1, "{n2}");
    assert!((n3 - n2).abs() < 1e-12, "3D {n3}, 2D {n2}");
    let (c3, c2) = (
        max_bond_angle_change(&a, &b3, &kept, &kept),
        outcome::max_bond_angle_change(&a2, &b2, &kept, &kept),
    );
    assert!((c3 - theta).abs() < 1e-12 && (c2 - theta).abs() < 1e-12);
}

/// Two 1e-5 cm ice grains approaching head-on along (1, 2, 2) / 3 at the
/// relative speed `v` (centre-of-mass frame), 0.5 delta_c apart.
fn head_on(v: f64) -> Simulation {
    head_on_under(v, SpeedRule::default())
}

/// [`head_on`] under the step rule `rule`.
fn head_on_under(v: f64, rule: SpeedRule) -> Simulation {
    let dc = ContactMaterial::like(&ice(), R, R).critical_displacement();
    let u = [1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0];
    let x = u.map(|c| c * (2.0 * R + 0.5 * dc));
    let grains = [
        GrainInit {
            material: 0,
            radius: R,
            position: [0.0; 3],
            velocity: u.map(|c| 0.5 * v * c),
            spin: [0.0; 3],
            tag: 0,
        },
        GrainInit {
            material: 0,
            radius: R,
            position: x,
            velocity: u.map(|c| -0.5 * v * c),
            spin: [0.0; 3],
            tag: 1,
        },
    ];
    sim_under(&grains, rule)
}

fn settle() -> Settle {
    Settle {
        window: None,
        dissipation_fraction: 1e-3,
        max_duration: 5e-8,
        min_duration: 5e-9,
    }
}

/// Below the loop-energy velocity (1771.5 cm/s displacement-controlled,
/// tests/dim3.rs) two grains stick, above it they bounce; the budget closes
/// (the ledger's |error| < 1e-3 of the issue; each residual is asserted
/// at about four times what it measured, at most the 1e-3, so that
/// a regression shows).
#[test]
fn two_grains_3d_stick_below_and_bounce_above_the_critical_velocity() {
    let vc = 1771.5;
    // |residual| bounds, sticking and bouncing: the bound rule's (its fine
    // step throughout) measured 4.9e-6 and -2.7e-5; the event rule's
    // measured -1.2e-4 and -5.5e-4: it steps at the period limit while the
    // pair vibrates, where the leapfrog's energy swings by up to
    // (omega dt)^2 / 8 = 2e-3 of the vibration's
    for (rule, stick_tol, bounce_tol) in [
        (SpeedRule::Bound, 2e-5, 1e-4),
        (SpeedRule::Events, 5e-4, 1e-3),
    ] {
        let mut stick = head_on_under(0.9 * vc, rule);
        let r = run_collision(&mut stick, &settle(), &mut |_| {}).unwrap();
        let o = &r.outcome;
        assert!(!o.bounced && o.stuck_without_restructuring, "{o:?}");
        assert_eq!((o.fragments.clone(), o.new_contacts), (vec![2], 1));
        // two spheres a distance d apart: R_g = d / 2, porosity 1 - 2 r^3 /
        // (sqrt(5/3) d / 2)^3 (0.0705 touching; the pair vibrates about delta0)
        let porosity = |f: &Frame| {
            let (p, q) = (f.grains[0].position, f.grains[1].position);
            let d = (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>().sqrt();
            1.0 - 2.0 * R.powi(3) / ((5.0f64 / 3.0).sqrt() * d / 2.0).powi(3)
        };
        assert!(
            (o.after.porosity - porosity(&r.last)).abs() < 1e-12,
            "{o:?}"
        );
        assert!(
            (o.before.porosity - porosity(&r.first)).abs() < 1e-12,
            "{o:?}"
        );
        // head-on, undamped: nothing dissipated, the vibration keeps it all
        let b = r.budget;
        assert!(b.residual.abs() < stick_tol, "{rule:?} {b:?}");
        assert_eq!(
            (b.rolling, b.sliding, b.breaking, b.damping),
            (0.0, 0.0, 0.0, 0.0)
        );
        let mut bounce = head_on_under(1.1 * vc, rule);
        let r = run_collision(&mut bounce, &settle(), &mut |_| {}).unwrap();
        let o = &r.outcome;
        assert!(o.bounced && !o.stuck_without_restructuring, "{o:?}");
        assert_eq!(o.fragments, vec![1, 1]);
        let b = r.budget;
        // measured (bound rule): kinetic 0.17355, breaking 0.82648
        assert!(b.residual.abs() < bounce_tol, "{rule:?} {b:?}");
        // what is left to fly apart: 1 - (v_c / v)^2 of the collision energy
        // (e^2, restitution of the loop energy) over the available energy,
        // to 1e-3; under the event rule also the integration error it
        // carries (the residual), which the bound rule's fine step has not
        let e2 = 1.0 - 1.0 / 1.21;
        let k0 = 0.5 * (0.5 * ice().grain_mass(R)) * (1.1 * vc) * (1.1 * vc);
        let carried = match rule {
            SpeedRule::Bound => 0.0,
            SpeedRule::Events => b.residual.abs() * b.available / (k0 * e2),
        };
        // the breaking takes the loop energy, (v_c / v)^2 of it, under both
        // rules (measured 4.2e-5 above it under both)
        let loop_share = 1.0 - e2;
        assert!(
            (b.breaking * b.available / k0 / loop_share - 1.0).abs() < 2e-4,
            "{rule:?} {b:?}"
        );
        assert!(
            (b.kinetic * b.available / k0 / e2 - 1.0).abs() < 1e-3 + carried,
            "{rule:?} {b:?}"
        );
    }
}

/// A 10-grain 3D ice BPCA cluster (at the JKR equilibrium overlap) hit by an
/// ice monomer moving along -x at `v`, aimed at the centre of the grain
/// farthest along +x.
fn cluster_and_monomer(v: f64) -> Simulation {
    let m = ice();
    let delta0 = |a: f64, b: f64| {
        overlap_ratio(1.0) * ContactMaterial::like(&m, a, b).critical_displacement()
    };
    let agg = Aggregate3::bpca(10, &SizeDistribution::Single { radius: R }, 0, 7, &delta0).unwrap();
    let mut grains = at_rest(&agg);
    let right = agg
        .grains
        .iter()
        .max_by(|a, b| a.position[0].total_cmp(&b.position[0]))
        .unwrap()
        .position;
    grains.push(GrainInit {
        material: 0,
        radius: R,
        position: [right[0] + 2.02 * R, right[1], right[2]],
        velocity: [-v, 0.0, 0.0],
        spin: [0.0; 3],
        tag: 1,
    });
    sim(&grains)
}

/// The classes of tests/collisions.rs in 3D: a slow monomer sticks where it
/// hits without restructuring; a fast one breaks at least half of the
/// cluster's contacts, and the fractions of the budget add up to one with
/// the ledger's share. Measured: slow, largest non-rigid displacement 0.017
/// radii, bond angle change 0.0095 rad; fast, kinetic 0.789, sliding 0.132,
/// twisting 0.074, breaking 0.0040, rolling 0.0008, residual -3.4e-6 (the event
/// rule; -1.9e-6 with the bound rule).
#[test]
fn a_monomer_on_a_3d_cluster_sticks_slow_and_disrupts_fast() {
    let settle = Settle {
        window: None,
        dissipation_fraction: 1e-3,
        max_duration: 6e-8,
        min_duration: 2e-9,
    };
    let mut slow = cluster_and_monomer(50.0);
    let r = run_collision(&mut slow, &settle, &mut |_| {}).unwrap();
    let o = &r.outcome;
    assert!(!o.bounced && o.stuck_without_restructuring, "{o:?}");
    assert!(!o.monomer_loss && !o.catastrophic_disruption, "{o:?}");
    assert_eq!((o.initial_contacts, o.broken_contacts), (9, 0));
    assert_eq!((o.new_contacts, o.fragments.clone()), (1, vec![11]));
    assert!(
        o.max_displacement < 0.05 && o.max_bond_angle_change < 0.05,
        "{o:?}"
    );
    let mut fast = cluster_and_monomer(1e5);
    let r = run_collision(&mut fast, &settle, &mut |_| {}).unwrap();
    let o = &r.outcome;
    assert!(o.catastrophic_disruption && o.monomer_loss, "{o:?}");
    assert!(o.visible_restructuring && !o.stuck_without_restructuring);
    // the largest fragment is one grain: no porosity, as one disk in 2D
    assert_eq!((o.fragments[0], o.after.porosity), (1, 0.0), "{o:?}");
    let b = &r.budget;
    let sum = b.kinetic + b.rolling + b.sliding + b.breaking + b.damping + b.twisting;
    let l = fast.ledger();
    let ledger_share = (l.initial_total - l.total) / b.available;
    assert!((sum + ledger_share - 1.0).abs() < 1e-12, "{b:?}");
    // residual measured -1.9e-6 with the bound rule, -3.4e-6 with the event rule
    assert!(b.residual.abs() < 1e-5 && b.breaking > 0.0, "{b:?}");
}

/// Two grains sticking head-on at half the critical velocity, one spinning
/// about the line of centres at 1e9 rad/s: the twisting spring hands the
/// spin to and fro between the grains and slips (the first time at about
/// 1e-9 s, for ice with the critical torque of eq. 26). The budget books the
/// slip in its own channel; the fractions add to one with the ledger's
/// share; and the twisting torques, internal to the pair, can dissipate at
/// most the spin energy of the relative rotation, 1/2 (I/2) w^2, half the
/// spin energy (both grains spinning at w/2). Measured: twisting 0.328 of
/// the available 8.55e-8 erg (0.67 of that bound), residual 1.1e-9.
#[test]
fn a_3d_budget_carries_the_twisting_channel() {
    // |residual| bounds, about four times what each rule measures: the
    // bound rule's 1.1e-9; the event rule's 1.9e-5 with the hold of 128
    // (3.2e-5 with 32; at the period limit while the pair vibrates, the
    // leapfrog's energy swings by up to (omega dt)^2 / 8 = 2e-3 of the
    // vibration's)
    for (rule, tol) in [(SpeedRule::Bound, 5e-9), (SpeedRule::Events, 8e-5)] {
        let mut s = head_on(0.5 * 1771.5);
        let u = [1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0];
        let mut grains: Vec<GrainState> = (0..2).map(|g| s.grain_state(g)).collect();
        grains[0].spin = u.map(|c| 1e9 * c);
        let inits: Vec<GrainInit> = grains
            .iter()
            .map(|g| GrainInit {
                material: 0,
                radius: g.radius,
                position: g.position,
                velocity: g.velocity,
                spin: g.spin,
                tag: g.tag,
            })
            .collect();
        s = sim_under(&inits, rule);
        let r = run_collision(&mut s, &settle(), &mut |_| {}).unwrap();
        let (o, b) = (&r.outcome, &r.budget);
        assert!(!o.bounced, "{o:?}");
        assert!(b.twisting > 0.01, "{b:?}");
        let sum = b.kinetic + b.rolling + b.sliding + b.breaking + b.damping + b.twisting;
        let l = s.ledger();
        let ledger_share = (l.initial_total - l.total) / b.available;
        assert!((sum + ledger_share - 1.0).abs() < 1e-12, "{b:?}");

        assert!(b.residual.abs() < tol, "{rule:?} {b:?}");
        assert_eq!(b.twisting, l.dissipated.twisting / b.available);
        let spin_energy = 0.5 * 0.4 * ice().grain_mass(R) * R * R * 1e18;
        assert!(b.twisting * b.available <= 0.5 * spin_energy, "{b:?}");
    }
}

/// The 2D head-on collision of the same grains along (0.6, 0.8).
fn head_on_2d(v: f64) -> coag::planar::world::Simulation {
    let dc = ContactMaterial::like(&ice(), R, R).critical_displacement();
    let u = [0.6, 0.8];
    let grain = |position: [f64; 2], s: f64, tag| coag::planar::world::GrainInit {
        material: 0,
        radius: R,
        position,
        velocity: u.map(|c| s * 0.5 * v * c),
        spin: 0.0,
        tag,
    };
    let grains = [
        grain([0.0; 2], 1.0, 0),
        grain(u.map(|c| c * (2.0 * R + 0.5 * dc)), -1.0, 1),
    ];
    coag::planar::world::Simulation::new(
        vec![ice()],
        &[],
        &grains,
        ModelOptions::default(),
        &TimeStepControl::default(),
    )
    .unwrap()
}

/// A head-on collision is the same in 3D as in 2D: the same classes,
/// fragments and budget (the residual is the ledger error of the default
/// step, -2.7e-5 at 1.1 v_c in both; the fractions agree to 3e-13).
#[test]
fn a_head_on_outcome_and_budget_are_those_of_2d() {
    for f in [0.9, 1.1] {
        let v = f * 1771.5;
        let r3 = run_collision(&mut head_on(v), &settle(), &mut |_| {}).unwrap();
        let r2 = outcome::run_collision(&mut head_on_2d(v), &settle(), &mut |_| {}).unwrap();
        let (o3, o2) = (&r3.outcome, &r2.outcome);
        assert_eq!(
            (o3.bounced, o3.stuck_without_restructuring, &o3.fragments),
            (o2.bounced, o2.stuck_without_restructuring, &o2.fragments)
        );
        assert_eq!(
            (o3.new_contacts, o3.broken_contacts),
            (o2.new_contacts, o2.broken_contacts)
        );
        let (b3, b2) = (r3.budget, r2.budget);
        assert!(
            (b3.available / b2.available - 1.0).abs() < 1e-9,
            "{b3:?} {b2:?}"
        );
        for (x, y) in [
            (b3.kinetic, b2.kinetic),
            (b3.breaking, b2.breaking),
            (b3.residual, b2.residual),
        ] {
            assert!((x - y).abs() < 1e-9, "{b3:?} {b2:?}");
        }
        assert_eq!(b3.twisting, 0.0);
    }
}
