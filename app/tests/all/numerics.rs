//! Time-step control and the convergence machinery (issue: numerics).

use coag::contact::ModelOptions;
use coag::convergence::{fit_order, StudyOptions};
use coag::critical_energy::{Convention, CriticalEnergies, DEFAULT_XI_CRIT};
use coag::material::Material;
use coag::planar::convergence::{study, Setup};
use coag::planar::scene::Prepare;
use coag::planar::world::{GrainInit, Scheme, Simulation, SpeedRule, TimeStepControl};
use coag::scene::Scene;
use coag::spatial;
use coag_figures::testbed;

fn ice() -> Material {
    Material::by_name("ice").unwrap()
}

/// The bound rule (the event rule is the default).
fn bound() -> TimeStepControl {
    TimeStepControl {
        speed_rule: SpeedRule::Bound,
        ..TimeStepControl::default()
    }
}

fn sim(grains: &[GrainInit], control: TimeStepControl) -> Simulation {
    Simulation::new(vec![ice()], &[], grains, ModelOptions::default(), &control).unwrap()
}

#[test]
fn fitted_order_of_a_power_law() {
    let pts: Vec<(f64, f64)> = [1.0, 0.5, 0.25, 0.125]
        .iter()
        .map(|&h| (h, 3.0 * h * h))
        .collect();
    let (p, n) = fit_order(&pts).unwrap();
    assert!((p - 2.0).abs() < 1e-12 && n == 4);
    assert!(fit_order(&[(1.0, 0.0), (0.5, 1.0)]).is_none());
}

#[test]
fn adaptive_step_shrinks_on_impact_and_grows_as_the_system_calms() {
    let g = testbed::cluster_monomer(&ice(), 10, 1e-5, 2000.0, 3);
    let control = TimeStepControl {
        adaptive: true,
        ..TimeStepControl::default()
    };
    let mut s = sim(&g, control);
    // the adaptive step starts at the bound rule's step
    let auto = sim(&g, bound()).time_step();
    assert_eq!(s.time_step(), auto, "starts at the bound rule's step");
    let mut min_dt = f64::INFINITY;
    while s.time() < 1e-8 {
        s.step().unwrap();
        min_dt = min_dt.min(s.time_step());
    }
    let late = s.time_step();
    assert!(s.adhesion.contacts_made() > 0);
    // the approach at 2000 cm/s holds the step at 0.01 delta_c / 2000 cm/s
    // (the automatic step is smaller: it bounds the relative speed by twice
    // the fastest centre-of-mass speed); after the impact the speeds drop and
    // the step grows, up to the period limit
    let dc = s.adhesion.smallest_critical_displacement().unwrap() * s.units().length;
    assert!(auto < 0.01 * dc / 2000.0);
    assert!(
        min_dt <= 0.01 * dc / 2000.0 * (1.0 + 1e-9),
        "min {min_dt:e} vs {:e}",
        0.01 * dc / 2000.0
    );
    assert!(late > 2.0 * min_dt, "late step {late:e} vs min {min_dt:e}");
    let period_limit = s.adhesion.shortest_period().unwrap() * s.units().time / 50.0;
    assert!(late <= period_limit * (1.0 + 1e-12));
}

/// Two ice grains of 1e-5 cm head-on at `v` (cm/s), `gap` delta_c apart.
fn head_on_pair(v: f64, gap: f64) -> Vec<GrainInit> {
    let r = 1e-5;
    let dc = coag::material::ContactMaterial::like(&ice(), r, r).critical_displacement();
    let grain = |x: f64, u: f64, tag: u32| GrainInit {
        material: 0,
        radius: r,
        position: [x, 0.0],
        velocity: [u, 0.0],
        spin: 0.0,
        tag,
    };
    vec![
        grain(0.0, 0.5 * v, 0),
        grain(2.0 * r + gap * dc, -0.5 * v, 1),
    ]
}

/// The event rule is the default step rule: of a scene's `time_step` (so
/// of `coag run`, `sweep`, `grow`, `coag::api` and Python), of `coag
/// collide`'s runs, of the plugin's step rule, and of a simulation built
/// with the default control, whose step it then re-chooses every step.
#[test]
fn the_default_step_rule_is_the_event_rule() {
    use coag::planar::plugin::clock::{Follow, StepRule};
    assert_eq!(TimeStepControl::default().speed_rule, SpeedRule::Events);
    assert_eq!(StepRule::default().speed_rule, SpeedRule::Events);
    let path = crate::common::root().join("scenes/default.ron");
    let scene = Scene::load(&path).unwrap();
    assert_eq!(scene.run.time_step.speed_rule, SpeedRule::Events);
    let tg = coag::collide::TwoGrains::head_on(ice(), 1e-5, 1e-5, 1000.0, ModelOptions::default());
    assert_eq!(tg.control.speed_rule, SpeedRule::Events);
    let s = sim(&head_on_pair(3000.0, 20.0), TimeStepControl::default());
    assert!(
        matches!(s.adhesion.step_follow(), Follow::Events { .. }),
        "{:?}",
        s.adhesion.step_follow()
    );
    assert!(s.adhesion.step_varies());
}

#[test]
fn event_rule_takes_the_period_limit_away_from_events_and_halves_it_at_them() {
    // two grains at 3000 cm/s (above v_c: they bounce), 20 delta_c apart
    let control = TimeStepControl {
        speed_rule: SpeedRule::Events,
        ..TimeStepControl::default()
    };
    let v = 3000.0;
    let g = head_on_pair(v, 20.0);
    let mut s = sim(&g, control);
    let dc = s.adhesion.smallest_critical_displacement().unwrap() * s.units().length;
    let top = s.adhesion.shortest_period().unwrap() * s.units().time / 50.0;
    // the first step: the bound speed 3000 cm/s at 0.1 delta_c, as a level
    let first = s.time_step();
    assert!(first <= 0.1 * dc / v && first > 0.05 * dc / v, "{first:e}");
    let (mut at_touch, mut at_break, mut steps) = (None, None, Vec::new());
    while s.time() < 1e-8 {
        let dt = s.time_step();
        steps.push(dt);
        // every step is the period limit halved k times
        let k = (top / dt).log2();
        assert!(
            (k - k.round()).abs() < 1e-9 && k >= -1e-9,
            "{dt:e} vs {top:e}"
        );
        let bonded = !s.adhesion.contacts().is_empty();
        s.step().unwrap();
        if !bonded && !s.adhesion.contacts().is_empty() {
            at_touch = Some(dt);
        }
        if at_break.is_none() && !s.adhesion.broken_contacts().is_empty() {
            at_break = Some(dt);
        }
    }
    // the step that crossed the touch, and the one that crossed the break
    // (separating at e v, e = 0.80), kept 0.1 delta_c at the pair's speed
    let touch = at_touch.expect("the grains touch");
    assert!(touch <= 0.1 * dc / v * (1.0 + 1e-9), "touch {touch:e}");
    let broke = at_break.expect("the grains bounce");
    assert!(broke <= 0.1 * dc / (0.5 * v), "break {broke:e}");
    // the step grows by one level at a time, after EVENT_HOLD steps of the
    // period limit in a row at the finer level (the shrinks are at once)
    let hold = coag::planar::plugin::step::EVENT_HOLD as f64;
    for held in held_before_doubling(&steps, top) {
        assert!(held >= hold * (1.0 - 1e-9), "{held} < {hold}");
    }
    // far from both events the period limit, before and after
    assert!(steps.iter().take(400).any(|&dt| dt == top));
    assert_eq!(*steps.last().unwrap(), top);
    let fewer = steps.len() as f64;
    let bound = (1e-8 / sim(&g, bound()).time_step()).ceil();
    assert!(fewer < bound / 4.0, "{fewer} steps against {bound}");
    // and the same bytes again
    let mut again = sim(&g, control);
    while again.time() < 1e-8 {
        again.step().unwrap();
    }
    let (a, b) = (s.grain_state(1), again.grain_state(1));
    assert_eq!(a.position, b.position);
    assert_eq!(a.velocity, b.velocity);
    assert_eq!(s.steps(), again.steps());
}

/// How long each level of the event rule's `steps` lasted before the step
/// doubled, in steps of the period limit `top`; every growth of the step
/// is a doubling (the shrinks are at once).
fn held_before_doubling(steps: &[f64], top: f64) -> Vec<f64> {
    let (mut held, mut run) = (Vec::new(), 0.0);
    for w in steps.windows(2) {
        run += w[0] / top;
        if w[1] > w[0] {
            assert_eq!(w[1], 2.0 * w[0]);
            held.push(run);
        }
        if w[1] != w[0] {
            run = 0.0;
        }
    }
    held
}

/// `time_step.event_hold` is the event rule's hold: with 512 every doubling
/// of the step of the bouncing pair comes after at least 512 steps of the
/// period limit at the finer level, where the default of 128 doubles the
/// step sooner; a hold of 0 is refused, naming the field.
#[test]
fn the_event_hold_is_the_scenes() {
    let g = head_on_pair(3000.0, 20.0);
    let holds = |hold: u64| {
        let mut s = sim(
            &g,
            TimeStepControl {
                event_hold: hold,
                ..TimeStepControl::default()
            },
        );
        let top = s.adhesion.shortest_period().unwrap() * s.units().time / 50.0;
        let mut steps = Vec::new();
        while s.time() < 4e-8 {
            steps.push(s.time_step());
            s.step().unwrap();
        }
        held_before_doubling(&steps, top)
    };
    let (default, long) = (holds(128), holds(512));
    assert!(!default.is_empty() && !long.is_empty());
    assert!(
        default.iter().all(|&h| h >= 128.0 * (1.0 - 1e-9)),
        "{default:?}"
    );
    assert!(long.iter().all(|&h| h >= 512.0 * (1.0 - 1e-9)), "{long:?}");
    assert!(default.iter().any(|&h| h < 512.0), "{default:?}");
    let mut scene = Scene::load(&crate::common::root().join("scenes/default.ron")).unwrap();
    scene.run.time_step.event_hold = 0;
    let e = scene.prepare(None).map(|_| ()).unwrap_err();
    assert!(e.to_string().contains("run.time_step.event_hold"), "{e}");
}

/// The event rule never steps finer than the bound rule: where the bound
/// step is the period limit (a monomer at 50 cm/s onto a 10-grain cluster,
/// hit off centre) the rolling spring about to slip does not halve it, and
/// the run is the bound rule's, step for step and bit for bit. (The bound
/// step resolves every approach at overlap_fraction delta_c; a change of
/// level costs up to (omega dt)^2 / 8 of what the contacts vibrate with.
/// Without the cap 11 812 of these steps were finer.)
#[test]
fn event_rule_is_never_finer_than_the_bound_rule() {
    let g = testbed::cluster_monomer(&ice(), 10, 1e-5, 50.0, 3);
    let control = TimeStepControl {
        speed_rule: SpeedRule::Events,
        ..TimeStepControl::default()
    };
    let (mut e, mut b) = (sim(&g, control), sim(&g, bound()));
    let top = e.adhesion.shortest_period().unwrap() * e.units().time / 50.0;
    assert_eq!(b.time_step(), top, "the bound step is the period limit");
    while e.time() < 2e-7 {
        assert_eq!(e.time_step(), top);
        e.step().unwrap();
        b.step().unwrap();
    }
    assert!(e.adhesion.contacts_made() > 0);
    let slips = e.ledger().dissipated.rolling;
    assert!(slips > 0.0, "the rolling spring slips");
    for k in 0..g.len() as u32 {
        let (p, q) = (e.grain_state(k), b.grain_state(k));
        assert_eq!(
            (p.position, p.velocity, p.spin),
            (q.position, q.velocity, q.spin)
        );
    }
}

/// A restructuring impact followed through its ring-down keeps the ledger
/// within the event rule's bound, 1e-3 of the impact's kinetic energy
/// (docs/numerics.md, "The hold"): a monomer at 2000 cm/s onto the
/// outermost grain of a 40-grain 3D BPCA, 5e-7 s. With the hold of 32 this
/// one reached 2.7e-3 (the step's changes, not its size); with 128, 7.5e-4.
#[test]
fn a_restructuring_ring_down_keeps_the_ledger_within_its_bound() {
    let text = r#"(
        dimension: 3,
        bodies: [
            Aggregate((material: "ice", generator: Bpca(n: 40, sizes: Single(radius: 1e-5), seed: 4))),
            Impactor((projectile: Grain(material: "ice", radius: 1e-5), target: 0, speed: 2000.0, aim: Outermost)),
        ],
        run: (duration: 5e-7, snapshots: 0, ledger_every: 100, output: None),
    )"#;
    let s = Scene::from_ron(text, None).unwrap();
    let control = s.run_control_at(0);
    assert_eq!(control.time_step.speed_rule, SpeedRule::Events);
    let r = spatial::scene::resolve_at(&s, None, 0).unwrap();
    let out = spatial::run::run(&r, &control, &mut |_| {}).unwrap();
    let e = &out.summary;
    // eq. (15): E_roll of two 0.1 um ice grains (reduced radius 5e-6 cm)
    let e_roll =
        CriticalEnergies::like_grains(&ice(), 5e-6, DEFAULT_XI_CRIT, Convention::Equations)
            .unwrap()
            .E_roll;
    let rolled = e.energy.dissipated.rolling / e_roll;
    assert!(rolled > 2.0, "the impact restructures: {rolled} E_roll");
    assert!(
        e.max_ledger_error < 1e-3,
        "ledger {:e} over the ring-down",
        e.max_ledger_error
    );
}

#[test]
fn runs_are_bit_identical_and_velocity_verlet_moves_free_grains_as_symplectic_euler() {
    let g = testbed::cluster_monomer(&ice(), 6, 1e-5, 2000.0, 5);
    let control = TimeStepControl {
        adaptive: true,
        ..TimeStepControl::default()
    };
    let state = |s: &Simulation| {
        (0..7u32)
            .flat_map(|i| {
                let st = s.grain_state(i);
                [st.position[0], st.position[1], st.velocity[0], st.spin]
            })
            .map(f64::to_bits)
            .collect::<Vec<u64>>()
    };
    let (mut a, mut b) = (sim(&g, control), sim(&g, control));
    for _ in 0..3000 {
        a.step().unwrap();
        b.step().unwrap();
    }
    assert_eq!(state(&a), state(&b));
    // two free grains: no force at the start, so the half kick of velocity
    // Verlet changes nothing and the positions agree bit for bit
    let pair = testbed::head_on_pair(1e-5, 1500.0);
    let vv = TimeStepControl {
        scheme: Scheme::VelocityVerlet,
        ..TimeStepControl::default()
    };
    let (mut se, mut v) = (sim(&pair, TimeStepControl::default()), sim(&pair, vv));
    for _ in 0..20000 {
        se.step().unwrap();
        v.step().unwrap();
    }
    assert!(se.adhesion.is_bonded(0, 1));
    for i in 0..2 {
        assert_eq!(se.grain_state(i).position, v.grain_state(i).position);
        assert_eq!(
            se.grain_state_synchronized(i).velocity,
            v.grain_state(i).velocity
        );
    }
}

#[test]
fn convergence_scene_files_are_the_testbed_scenes() {
    for (file, grains) in [
        ("pair_1750", testbed::head_on_pair(1e-5, 1750.0)),
        (
            "monomer_40_2000",
            testbed::cluster_monomer(&ice(), 40, 1e-5, 2000.0, 1),
        ),
        (
            "clusters_40_1000",
            testbed::cluster_cluster(&ice(), 40, 1e-5, 1000.0, 1),
        ),
    ] {
        let path = crate::common::root().join(format!("scenes/convergence/{file}.ron"));
        let scene = Scene::load(&path).unwrap();
        let r = scene.resolve(None).unwrap();
        assert_eq!(r.grains, grains, "{file}");
    }
}

/// A short ladder: 8, 4, 2 and 1 x the automatic step, the reference at
/// 1/8, no bisection.
fn short_study() -> StudyOptions {
    StudyOptions {
        coarsest: 3,
        finest: 0,
        reference: 8.0,
        no_critical: true,
        ..StudyOptions::default()
    }
}

#[test]
fn a_short_study_runs_the_ladder_and_the_controllers() {
    let setup = Setup {
        name: "pair".into(),
        materials: vec![ice()],
        interface_energies: vec![],
        grains: testbed::head_on_pair(1e-5, 1500.0),
        options: ModelOptions::default(),
        // the ladder is the bound rule's step times 2^k (from 8 x down)
        control: bound(),
        duration: 4e-9,
    };
    let opts = short_study();
    let s = study(&setup, &opts, &mut |_| {}).unwrap();
    assert_eq!(s.rows.iter().filter(|r| r.label == "fixed").count(), 4);
    assert_eq!(
        s.rows.len(),
        4 + 4,
        "ladder, auto, auto VV, adaptive, adaptive VV"
    );
    let fixed: Vec<_> = s.rows.iter().filter(|r| r.label == "fixed").collect();
    assert!(fixed
        .iter()
        .all(|r| r.position_error.is_finite() && r.velocity_error.is_finite()));
    // the ledger error falls with the step
    assert!(fixed[3].ledger_error < fixed[0].ledger_error);
    assert!(s.orders.iter().any(|o| o.measure == "position"));
    assert!(s.table().contains("observed orders"));
}

/// A grain added to a running simulation sets the step of the grains now
/// present, and the steps after it keep that step: a smaller, faster grain
/// shortens it for good, as a simulation built with it from the start has.
#[test]
fn added_grain_sets_the_step_for_the_steps_that_follow() {
    let big = GrainInit {
        material: 0,
        radius: 3e-6,
        position: [0.0, 0.0],
        velocity: [0.0, 0.0],
        spin: 0.0,
        tag: 0,
    };
    let small = GrainInit {
        radius: 2e-6,
        position: [1e-5, 0.0],
        velocity: [-700.0, 0.0],
        tag: 1,
        ..big.clone()
    };
    let control = TimeStepControl {
        overlap_fraction: 0.02,
        ..TimeStepControl::default()
    };
    let mut s = sim(std::slice::from_ref(&big), control);
    let alone = s.time_step();
    for _ in 0..10 {
        s.step().unwrap();
    }
    s.add_grain(&small, &control).unwrap();
    let both = sim(&[big, small], control).time_step();
    assert!(both < 0.9 * alone, "the pair needs a shorter step");
    assert_eq!(s.time_step(), both);
    for _ in 0..10 {
        s.step().unwrap();
        assert_eq!(s.time_step(), both, "the step reverted");
    }
}

/// Two ice grains of 0.1 µm in 3D, grain 2 coming in along -x with its path
/// offset out of the plane (z) and grain 1 spinning about an oblique axis:
/// rolling, sliding and twisting all loaded.
fn oblique_spinning_pair_3d(speed: f64) -> Vec<spatial::world::GrainInit> {
    let r = 1e-5;
    vec![
        spatial::world::GrainInit {
            material: 0,
            radius: r,
            position: [0.0, 0.0, 0.0],
            velocity: [0.5 * speed, 0.0, 0.0],
            spin: [3e7, -2e7, 4e7],
            tag: 0,
        },
        spatial::world::GrainInit {
            material: 0,
            radius: r,
            // 2.01 r from grain 1: apart, as the 2D pairs start
            position: [(2.01f64.powi(2) - 0.29).sqrt() * r, 0.2 * r, 0.5 * r],
            velocity: [-0.5 * speed, 0.0, 0.0],
            spin: [0.0; 3],
            tag: 1,
        },
    ]
}

/// The study of a 3D scene shows the scheme's orders over its fixed ladder:
/// the ledger is second order (the leapfrog's shadow energy is conserved to
/// O(dt^2), docs/numerics.md), positions at least first order (symplectic
/// Euler) and at most second (the leapfrog in smooth motion).
#[test]
fn a_3d_study_shows_the_orders_of_the_scheme() {
    let setup = spatial::convergence::Setup {
        name: "oblique pair 3D".into(),
        materials: vec![ice()],
        interface_energies: vec![],
        grains: oblique_spinning_pair_3d(1500.0),
        options: ModelOptions::default(),
        control: TimeStepControl::default(),
        duration: 4e-9,
    };
    let opts = short_study();
    let s = spatial::convergence::study(&setup, &opts, &mut |_| {}).unwrap();
    assert_eq!(s.rows.iter().filter(|r| r.label == "fixed").count(), 4);
    assert_eq!(s.rows.len(), 4 + 4);
    let fixed: Vec<_> = s.rows.iter().filter(|r| r.label == "fixed").collect();
    assert!(fixed[0].contacts == 1, "the pair is in contact at the end");
    let order = |m: &str| s.orders.iter().find(|o| o.measure == m).unwrap().order;
    // measured: ledger 1.99, position 1.79 (velocity 1.66, synchronized
    // 1.46); the ledger error 3.4e-4 at 8 x the automatic step, 5.4e-6 at it
    let (ledger, position) = (order("ledger"), order("position"));
    assert!((ledger - 2.0).abs() < 0.2, "ledger order {ledger}");
    assert!((1.0..2.2).contains(&position), "position order {position}");
    assert!(fixed[3].ledger_error < fixed[0].ledger_error);
    // the grains start apart (no force): the half kick of velocity Verlet
    // changes nothing, the positions are those of symplectic Euler
    let row = |l: &str| s.rows.iter().find(|r| r.label == l).unwrap();
    assert_eq!(row("auto").position_error, row("auto VV").position_error);
}

/// The study of `scenes/convergence/pair_1750.ron` and of its 3D twin in
/// the plane z = 0 give the same table: the same ladder, steps, contacts and
/// critical velocities, and errors that differ by no more than the 2D limit
/// allows (positions and ledger to 1e-10 R and 1e-10 of the kinetic energy,
/// `tests/dim3.rs`; an RMS error differs by at most the RMS of the two
/// runs' discrepancies plus the two references', so positions by
/// 2e-10 R / delta_c = 9.9e-9). Velocities, outside that contract, to 1e-9
/// of the velocity scale. Measured: ledger 3.1e-13, position 5.8e-11,
/// velocities 1.7e-10; the critical velocities and orders agree.
#[test]
fn a_3d_scene_in_the_plane_has_the_convergence_table_of_its_2d_twin() {
    let path = crate::common::root().join("scenes/convergence/pair_1750.ron");
    let scene = Scene::load(&path).unwrap();
    let flat = coag::planar::convergence::Setup::of_scene(&scene, &path, "pair".into()).unwrap();
    let twin = spatial::convergence::Setup {
        name: flat.name.clone(),
        materials: flat.materials.clone(),
        interface_energies: flat.interface_energies.clone(),
        grains: flat
            .grains
            .iter()
            .map(|g| spatial::world::GrainInit {
                material: g.material,
                radius: g.radius,
                position: [g.position[0], g.position[1], 0.0],
                velocity: [g.velocity[0], g.velocity[1], 0.0],
                spin: [0.0, 0.0, g.spin],
                tag: g.tag,
            })
            .collect(),
        options: flat.options,
        control: flat.control,
        duration: flat.duration,
    };
    let opts = StudyOptions {
        finest: 0,
        reference: 8.0,
        ..StudyOptions::default()
    };
    let a = study(&flat, &opts, &mut |_| {}).unwrap();
    let b = spatial::convergence::study(&twin, &opts, &mut |_| {}).unwrap();
    assert_eq!(a.auto_step, b.auto_step);
    assert_eq!(a.max_forced_step, b.max_forced_step);
    assert_eq!(a.velocity_scale, b.velocity_scale);
    assert_eq!(a.analytic_critical_velocity, b.analytic_critical_velocity);
    assert_eq!(a.rows.len(), b.rows.len());
    let radius = flat.grains[0].radius;
    let position_tol = 2e-10 * radius / a.critical_displacement;
    for (x, y) in a.rows.iter().zip(&b.rows) {
        assert_eq!((&x.label, x.step, x.steps), (&y.label, y.step, y.steps));
        assert_eq!((x.broken, x.contacts), (y.broken, y.contacts));
        let d = [
            (x.ledger_error - y.ledger_error).abs(),
            (x.position_error - y.position_error).abs(),
            (x.velocity_error - y.velocity_error).abs(),
            (x.velocity_error_synchronized - y.velocity_error_synchronized).abs(),
        ];
        assert!(d[0] < 1e-10, "{}: ledger {d:?}", x.label);
        assert!(d[1] < position_tol, "{}: position {d:?}", x.label);
        assert!(d[2] < 1e-9 && d[3] < 1e-9, "{}: velocity {d:?}", x.label);
        match (x.critical_velocity, y.critical_velocity) {
            (Some(u), Some(v)) => assert!((u / v - 1.0).abs() < 1e-9, "{u} against {v}"),
            (u, v) => assert_eq!(u, v),
        }
    }
    // at least the rungs a bisection may use have a critical velocity
    assert!(
        a.rows
            .iter()
            .filter(|r| r.critical_velocity.is_some())
            .count()
            >= 4
    );
    for (o, p) in a.orders.iter().zip(&b.orders) {
        assert_eq!(o.measure, p.measure);
        assert!((o.order - p.order).abs() < 1e-4, "{o:?} against {p:?}");
    }
}
