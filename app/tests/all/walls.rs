//! Grains against walls (issue 11): the flat contact against independent
//! numbers: JKR with R = the grain radius, the loop-energy sticking
//! velocity, restitution, slip on a flat, dynamic walls, non-grain pairs.

use coag::contact::{ModelOptions, PullOff};
use coag::material::Material;
use coag::planar::world::{
    GrainInit, Simulation, SpeedRule, SurfaceInit, SurfaceShape, Surroundings, TimeStepControl,
};

use crate::walls_common;

const R: f64 = 1e-5;

fn floor(material: u32) -> SurfaceInit {
    SurfaceInit::fixed(
        material,
        SurfaceShape::HalfSpace { normal: [0.0, 1.0] },
        [0.0; 2],
    )
}

fn grain_at(y: f64, vy: f64) -> GrainInit {
    GrainInit {
        material: 0,
        radius: R,
        position: [0.0, y],
        velocity: [0.0, vy],
        spin: 0.0,
        tag: 0,
    }
}

/// The loop-energy critical velocity of a grain of radius R on a flat.
fn loop_velocity(m: &Material, pull_off: PullOff) -> f64 {
    walls_common::loop_velocity(m, R, pull_off)
}

/// A grain of `name` thrown head-on at a floor of the same material at `v`
/// (cm/s): (stuck, restitution).
fn throw(name: &str, pull_off: PullOff, v: f64) -> (bool, f64) {
    let m = Material::by_name(name).unwrap();
    let options = ModelOptions {
        pull_off,
        ..ModelOptions::default()
    };
    let s = Surroundings {
        surfaces: vec![floor(0)],
        gravity: [0.0; 2],
    };
    let grains = [grain_at(R * 1.001, -v)];
    let mut sim = Simulation::new_in(
        vec![m],
        &[],
        &grains,
        &s,
        options,
        &TimeStepControl::default(),
    )
    .unwrap();
    let mut touched = false;
    for _ in 0..200_000 {
        sim.step().unwrap();
        let n = sim.wall_contacts();
        touched |= n > 0;
        if touched && n == 0 {
            // the break's event correction acts in the kick of the next
            // step; after it, free flight: the velocity is constant
            sim.step().unwrap();
            let vy = sim.grain_state(0).velocity[1];
            return (false, vy / v);
        }
        if touched && sim.time() > 2e-9 {
            break;
        }
    }
    assert!(touched);
    (true, 0.0)
}

fn check_wall_critical(name: &str, pull_off: PullOff) {
    let m = Material::by_name(name).unwrap();
    let vc = loop_velocity(&m, pull_off);
    assert!(
        throw(name, pull_off, 0.99 * vc).0,
        "{name} {pull_off:?} sticks at 0.99 v_c = {vc}"
    );
    assert!(
        !throw(name, pull_off, 1.01 * vc).0,
        "{name} {pull_off:?} bounces at 1.01 v_c = {vc}"
    );
    // above v_c the grain keeps m v_f^2/2 = m v^2/2 - U_loop: e = sqrt(1 - (v_c/v)^2)
    for f in [1.1, 1.5, 3.0] {
        let (stuck, e) = throw(name, pull_off, f * vc);
        let want = (1.0 - 1.0 / (f * f)).sqrt();
        assert!(
            !stuck && (e / want - 1.0).abs() < 0.01,
            "{name} {pull_off:?} at {f} v_c: e {e} vs {want}"
        );
    }
}

#[test]
fn wall_loop_velocities_are_the_issue_numbers() {
    // issue 11: ice grains of 1e-5 cm on ice, about 1397 cm/s (force-controlled
    // pull-off) and 1988 cm/s (displacement-controlled)
    let ice = Material::by_name("ice").unwrap();
    assert!((loop_velocity(&ice, PullOff::Force) - 1397.0).abs() < 2.0);
    assert!((loop_velocity(&ice, PullOff::Displacement) - 1988.0).abs() < 2.0);
}

#[test]
fn wall_critical_velocity_ice_displacement_pull_off() {
    check_wall_critical("ice", PullOff::Displacement);
}

#[test]
fn wall_critical_velocity_ice_force_pull_off() {
    check_wall_critical("ice", PullOff::Force);
}

#[test]
fn wall_critical_velocity_quartz_displacement_pull_off() {
    check_wall_critical("quartz", PullOff::Displacement);
}

#[test]
fn wall_critical_velocity_quartz_force_pull_off() {
    check_wall_critical("quartz", PullOff::Force);
}

/// A grain touching the floor at equilibrium, spun gently: below xi_crit the
/// rolling spring only oscillates (no slip, no loss: the ledger closes with
/// nothing dissipated, and the spin changes sign); spun harder it slips
/// and books the loss as rolling.
#[test]
fn rolling_on_a_flat_below_xi_crit_oscillates_without_loss() {
    let ice = Material::by_name("ice").unwrap();
    let run = |spin: f64| {
        // touching, not overlapping, at the start: it snaps in to oscillate about delta0
        let mut g0 = grain_at(R, 0.0);
        g0.spin = spin;
        let s = Surroundings {
            surfaces: vec![floor(0)],
            gravity: [0.0; 2],
        };
        let mut sim = Simulation::new_in(
            vec![ice.clone()],
            &[],
            &[g0],
            &s,
            ModelOptions::default(),
            &TimeStepControl::default(),
        )
        .unwrap();
        let (mut turned, mut max_err, mut scale) = (false, 0.0f64, 0.0f64);
        for _ in 0..20_000 {
            sim.step().unwrap();
            turned |= sim.grain_state(0).spin * spin < 0.0;
            // the contact snaps in from touching: measure against the stored energy
            let l = sim.ledger();
            scale = scale.max(l.stored.normal.abs());
            max_err = max_err.max((l.initial_total - l.total).abs());
        }
        (sim.ledger(), turned, max_err / scale)
    };
    // xi = R b for a small b = omega t: stay well below xi_crit = 1 A
    let (l, turned, err) = run(2e3);
    assert!(turned, "the rolling spring turns the spin back");
    assert_eq!(l.dissipated.rolling, 0.0);
    assert_eq!(l.dissipated.sliding, 0.0);
    // 2.4e-4 measured
    assert!(err < 1e-3, "ledger error {err:e}");
    let (l, _, err) = run(2e7);
    assert!(l.dissipated.rolling > 0.0);
    // 7.9e-5 measured: the slips on a flat are booked at the work they
    // take out of the stepped motion, as for grain pairs
    assert!(err < 1e-3, "ledger error {err:e} with rolling slip");
}

/// A grain thrown off-centre at a free box sticks; the grain and the box
/// keep their total momentum and angular momentum to rounding, and the
/// ledger (with the box's kinetic energy) closes.
#[test]
fn grain_stuck_to_a_dynamic_box_conserves_momentum() {
    // ledger bounds: the bound rule's measured 4.2e-5 (the deferred,
    // second-order event corrections); the event rule's measured 4.1e-4, at the
    // period limit while the grain vibrates on the box, where the
    // leapfrog's energy swings by up to (omega dt)^2 / 8 = 2e-3 of the
    // vibration's (the issue's bound 1e-3)
    for (rule, tol) in [(SpeedRule::Bound, 1e-4), (SpeedRule::Events, 1e-3)] {
        let ice = Material::by_name("ice").unwrap();
        let vc = loop_velocity(&ice, PullOff::Displacement);
        let b = SurfaceInit {
            material: 0,
            shape: SurfaceShape::Cuboid {
                half_extents: [2.0 * R, 2.0 * R],
            },
            position: [0.0, -2.0 * R],
            angle: 0.0,
            velocity: [0.0, 0.0],
            spin: 0.0,
            fixed: false,
        };
        let s = Surroundings {
            surfaces: vec![b],
            gravity: [0.0; 2],
        };
        let mut g = grain_at(R * 1.001, -0.5 * vc);
        g.position[0] = 1.3 * R;
        g.velocity[0] = 0.1 * vc;
        let mut sim = Simulation::new_in(
            vec![ice],
            &[],
            &[g],
            &s,
            ModelOptions::default(),
            &TimeStepControl {
                speed_rule: rule,
                ..TimeStepControl::default()
            },
        )
        .unwrap();
        let momenta = |sim: &Simulation| {
            let gs = sim.grain_state(0);
            let (x, th, v, w) = sim.surface_state(0).unwrap();
            let _ = th;
            let c = sim.world.colliders[sim.surface_collider(0).unwrap()]
                .parent()
                .unwrap();
            let body = &sim.world.bodies[c];
            let u = sim.units();
            let (mb, ib) = (
                body.mass() * u.mass,
                body.mass_properties().effective_angular_inertia() * u.mass * u.length * u.length,
            );
            let ig = 0.4 * gs.mass * gs.radius * gs.radius;
            let p = [
                gs.mass * gs.velocity[0] + mb * v[0],
                gs.mass * gs.velocity[1] + mb * v[1],
            ];
            let cross = |r: [f64; 2], v: [f64; 2]| r[0] * v[1] - r[1] * v[0];
            let l = gs.mass * cross(gs.position, gs.velocity)
                + ig * gs.spin
                + mb * cross(x, v)
                + ib * w;
            (p, l, mb * v[0].hypot(v[1]))
        };
        let (p0, l0, _) = momenta(&sim);
        let mut max_err = 0.0f64;
        for _ in 0..5000 {
            sim.step().unwrap();
            max_err = max_err.max(sim.ledger().relative_error.abs());
        }
        assert_eq!(sim.wall_contacts(), 1, "sticks");
        let (p1, l1, pb) = momenta(&sim);
        let scale = p0[0].hypot(p0[1]);
        assert!(pb > 0.1 * scale, "the box was pushed");
        for k in 0..2 {
            assert!(
                (p1[k] - p0[k]).abs() < 1e-12 * scale,
                "momentum {k}: {:e} -> {:e}",
                p0[k],
                p1[k]
            );
        }
        assert!(
            (l1 - l0).abs() < 1e-12 * scale * R,
            "angular momentum {l0:e} -> {l1:e}"
        );
        assert!(sim.ledger().kinetic_surfaces > 0.0);
        assert!(max_err < tol, "{rule:?} ledger error {max_err:e}");
    }
}

/// A grain dropped on the floor under gravity: the neighbour-list pipeline
/// (gravity integrated by the plugin) and rapier's (gravity by rapier)
/// agree, and the ledger with the potential energy closes.
#[test]
fn gravity_drop_same_in_both_pipelines() {
    let ice = Material::by_name("ice").unwrap();
    let s = Surroundings {
        surfaces: vec![floor(0)],
        gravity: [0.0, -1e14],
    };
    let run = |pipeline| {
        // the bound rule's constant step: the pipelines are compared step
        // for step (the event rule's level follows the pairs each watches)
        let control = TimeStepControl {
            pipeline,
            speed_rule: SpeedRule::Bound,
            ..TimeStepControl::default()
        };
        let mut sim = Simulation::new_in(
            vec![ice.clone()],
            &[],
            &[grain_at(R * 1.01, 0.0)],
            &s,
            ModelOptions::default(),
            &control,
        )
        .unwrap();
        let mut max_err = 0.0f64;
        for _ in 0..3000 {
            sim.step().unwrap();
            let l = sim.ledger();
            max_err =
                max_err.max(((l.initial_total - l.total) / l.potential.abs().max(1e-300)).abs());
        }
        (
            sim.grain_state(0),
            sim.wall_contacts(),
            sim.ledger(),
            max_err,
        )
    };
    let (a, na, la, ea) = run(coag::planar::world::Pipeline::default());
    let (b, nb, _, eb) = run(coag::planar::world::Pipeline::Rapier);
    assert_eq!((na, nb), (1, 1), "lands and sticks");
    assert!(
        (a.position[1] - b.position[1]).abs() < 1e-9 * R,
        "{:e} vs {:e}",
        a.position[1],
        b.position[1]
    );
    assert!(la.potential != 0.0);
    eprintln!("ledger error / |potential|: {ea:e} {eb:e}");
    // 1.6e-4 measured in both
    assert!(ea < 1e-3 && eb < 1e-3);
}
