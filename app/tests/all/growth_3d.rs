//! Growth in 3D (`dimension: 3`): the hit-and-stick plan against the BPCA
//! generator and the literature, the low-velocity limit, the rigid motion
//! removed before cooling, determinism and bad scenes.

use coag::aggregate::{fractal_dimension, touching, Aggregate3, SizeDistribution};
use coag::growth::report::{
    agreeing_impacts, stick_tree, GrowthResult, GrowthResult3, NetworkComparison,
};
use coag::growth::{GrowthRun3, GrowthScene, GrowthSetup, ImpactPlan, ImpactRecord};
use coag::material::{ContactMaterial, Material};
use coag::spatial::growth::grow_all;
use coag::spatial::growth::remove_rigid_motion;
use coag::spatial::world::{GrainInit, Simulation};
use glam::DVec3;

use crate::common::{coag, coag_env};

/// `n` ice monomers of 0.1 micron in 3D, one run per speed (cm/s).
fn setup(n: usize, seed: u64, speeds: &[f64]) -> GrowthSetup {
    setup_with(n, seed, speeds, "")
}

/// [`setup`] with more fields of the scene (`extra`, RON).
fn setup_with(n: usize, seed: u64, speeds: &[f64], extra: &str) -> GrowthSetup {
    let runs: Vec<String> = speeds
        .iter()
        .map(|v| format!("(label: \"v{v}\", velocity: Low({v:?}))"))
        .collect();
    let text = format!(
        r#"(
        dimension: 3,
        material: "ice",
        distribution: (a_min: 1e-5, a_max: 1e-5),
        n_grains: {n},
        seed: {seed},
        runs: [{}],
        physics: (rolling: true, sliding: true, pull_off: displacement),
        settle: (max_duration: 1e-7),
        {extra}
    )"#,
        runs.join(", ")
    );
    GrowthScene::from_ron(&text, None)
        .unwrap()
        .resolve(None)
        .unwrap()
}

/// The plan's 3D hit-and-stick aggregates are BPCA: their mass-radius
/// relation over N = 64 - 1024 (prefixes of one sequence, 4 seeds) has
/// D near 3 (Kozasa et al. 1992) and their filling factor at N = 1024 is
/// that of the BPCA generator (`Aggregate3::bpca`, its own random lines) to
/// the scatter of 4 seeds, near the 0.15 of large BPCA (Kozasa et al. 1993,
/// Wada et al. 2008).
#[test]
fn hit_and_stick_in_3d_is_bpca() {
    let one = SizeDistribution::Single { radius: 1e-5 };
    let (seeds, ks) = (4, 6..=10u32);
    let (mut points, mut phi_plan, mut phi_gen) = (Vec::new(), 0.0, 0.0);
    let mut rg = vec![0.0; ks.clone().count()];
    for seed in 0..seeds {
        let plan = ImpactPlan::new(1 << ks.end(), &one, 40 + seed).unwrap();
        let (agg, hits) = plan.hit_and_stick::<[f64; 3]>(&touching).unwrap();
        assert_eq!(hits.len(), agg.grains.len() - 1);
        for (i, k) in ks.clone().enumerate() {
            let prefix = Aggregate3 {
                grains: agg.grains[..1 << k].to_vec(),
            };
            rg[i] += prefix.radius_of_gyration() / seeds as f64;
        }
        phi_plan += agg.filling_factor().unwrap() / seeds as f64;
        let generated = Aggregate3::bpca(1 << ks.end(), &one, 0, 40 + seed, &touching).unwrap();
        phi_gen += generated.filling_factor().unwrap() / seeds as f64;
    }
    for (i, k) in ks.enumerate() {
        points.push((1usize << k, rg[i]));
    }
    let d = fractal_dimension(&points);
    println!(
        "plan BPCA: D = {d:.3}, phi(1024) = {phi_plan:.4}; generator phi(1024) = {phi_gen:.4}"
    );
    assert!((2.75..=3.2).contains(&d), "D = {d}");
    assert!((0.12..=0.2).contains(&phi_plan), "phi = {phi_plan}");
    assert!(
        (phi_plan / phi_gen - 1.0).abs() < 0.1,
        "{phi_plan} vs {phi_gen}"
    );
}

/// At 10 cm/s (E about 1e-4 E_roll) 3D growth is hit and stick: every
/// grain sticks to the grain it first touched, no contact breaks or forms
/// between old grains, nothing is lost, the network is the stick tree plus
/// at most two contacts of a projectile that rolled into a second grain;
/// the first impacts stick where the BPCA of the same sequence put them.
/// What rolls is paid by the binding energy of the new contacts: the
/// dissipation of an impact stays below E + F_c delta_c per new contact
/// (about 2e-9 erg of rolling per impact, 1e4 times the impact energy; the
/// 2D runs do the same, see `coag::growth`). The records carry the 3D line
/// and turns.
#[test]
fn low_velocity_3d_growth_is_hit_and_stick() {
    let n = 12;
    let s = setup(n, 5, &[10.0]);
    let runs = grow_all(&s, &|_, _| {}).unwrap();
    let run = &runs[0];
    assert_eq!(run.aggregate.grains.len(), n);
    assert!(run.lost.is_empty());
    let ice = Material::by_name("ice").unwrap();
    let pair = ContactMaterial::like(&ice, 1e-5, 1e-5);
    let fc_delta_c = pair.pull_off_force() * pair.critical_displacement();
    for i in &run.impacts {
        assert!(i.stuck, "impact {}", i.impact);
        assert_eq!(i.broken_contacts, 0, "impact {}", i.impact);
        assert_eq!(i.internal_new_contacts, 0, "impact {}", i.impact);
        assert!((1..=2).contains(&i.new_contacts), "impact {}", i.impact);
        assert!(i.energy < 1e-3 * i.e_roll, "impact {}", i.impact);
        let d = &i.dissipated;
        assert_eq!((d.breaking, d.sliding, d.twisting), (0.0, 0.0, 0.0));
        let budget = i.energy + i.new_contacts as f64 * fc_delta_c;
        assert!(d.total() < budget, "impact {}: {d:?}, {budget:e}", i.impact);
        let (polar, o, t) = (
            i.polar.unwrap(),
            i.orientation_vector.unwrap(),
            i.turned_vector.unwrap(),
        );
        assert!((0.0..=std::f64::consts::PI).contains(&polar));
        assert!((0.0..1.0).contains(&i.fraction));
        assert!((DVec3::from_array(o).length() - i.orientation).abs() < 1e-12);
        assert!((DVec3::from_array(t).length() - i.turned).abs() < 1e-12);
    }
    let own = NetworkComparison::of(&stick_tree(run), &run.contacts);
    assert!(own.missing.is_empty() && own.extra.len() <= 2, "{own:?}");
    let rolled: usize = run.impacts.iter().map(|i| i.new_contacts - 1).sum();
    assert_eq!(rolled, own.extra.len());
    assert_eq!(run.porosity_gyration, None);
    let reference = coag::growth::report::Reference3::of(&s).unwrap();
    let agree = agreeing_impacts(run, &reference);
    println!(
        "3D: first {agree} of {} impacts stuck where the BPCA put them; porosity {:.4} vs BPCA {:.4}",
        run.impacts.len(),
        run.porosity,
        reference.porosity
    );
    assert!(agree >= 2, "{agree}");
}

/// Every impact reports its energy ledger: at the default step (50 per
/// contact period) the largest error of a low-velocity growth, where the
/// snap-in of each new contact rings down undamped, is below 1e-3 of the
/// impact's energy (collision energy plus F_c delta_c), and it grows as
/// dt^2, the order of the leapfrog, when the step is doubled (ratio 4;
/// 4.3 over the 99 impacts of `bpca3d.ron`'s slow run, docs/numerics.md).
#[test]
fn a_growths_ledger_is_below_1e_3_and_grows_as_dt_squared() {
    let max_error = |extra: &str| {
        let runs = grow_all(&setup_with(12, 5, &[10.0], extra), &|_, _| {}).unwrap();
        let run = &runs[0];
        let largest = run
            .impacts
            .iter()
            .map(|i| i.ledger_error)
            .fold(0.0, f64::max);
        assert_eq!(run.max_ledger_error, largest);
        assert!(run.impacts.iter().all(|i| i.ledger_error > 0.0));
        largest
    };
    let fine = max_error("");
    let coarse = max_error("time_step: (steps_per_period: 25),");
    println!("ledger: {fine:.3e} at 50 steps per period, {coarse:.3e} at 25");
    assert!(fine < 1e-3, "{fine:e}");
    assert!(
        (3.0..5.5).contains(&(coarse / fine)),
        "{coarse:e} / {fine:e}"
    );
}

/// Grains moving rigidly (translation V plus rotation w about an arbitrary
/// point) have no kinetic energy left after `remove_rigid_motion` but
/// round-off; after a random (non-rigid) motion the removal leaves zero
/// momentum and zero angular momentum about the mass centre (the 3x3
/// inertia tensor solve).
#[test]
fn rigid_motion_removal_in_3d() {
    let ice = Material::by_name("ice").unwrap();
    let positions = [
        [0.0, 0.0, 0.0],
        [2e-5, 0.1e-5, 0.0],
        [3e-5, 2e-5, 0.5e-5],
        [-1e-5, 1.5e-5, 3e-5],
        [0.5e-5, -2.5e-5, 1e-5],
    ];
    let radii = [1e-5, 0.7e-5, 1.2e-5, 0.5e-5, 0.9e-5];
    let build = |vel: &dyn Fn(usize, DVec3) -> (DVec3, DVec3)| {
        let grains: Vec<GrainInit> = (0..5)
            .map(|k| {
                let (v, w) = vel(k, DVec3::from_array(positions[k]));
                GrainInit {
                    material: 0,
                    radius: radii[k],
                    position: positions[k],
                    velocity: v.to_array(),
                    spin: w.to_array(),
                    tag: 0,
                }
            })
            .collect();
        Simulation::new(
            vec![ice.clone()],
            &[],
            &grains,
            Default::default(),
            &Default::default(),
        )
        .unwrap()
    };
    let members: Vec<u32> = (0..5).collect();
    let (v0, w0, c) = (
        DVec3::new(30.0, -12.0, 7.0),
        DVec3::new(2e5, -3e5, 1e5),
        DVec3::new(1e-5, -2e-5, 0.5e-5),
    );
    let kinetic = |sim: &Simulation| {
        let (lin, rot) = sim.adhesion.kinetic_energy(&sim.world.bodies);
        lin + rot
    };
    let mut sim = build(&|_, x| (v0 + w0.cross(x - c), w0));
    let k0 = kinetic(&sim);
    remove_rigid_motion(&mut sim, &members);
    let k1 = kinetic(&sim);
    println!("rigid: kinetic {k0:e} -> {k1:e}");
    assert!(k1 < 1e-24 * k0, "{k1} of {k0}");

    // a random motion: momentum and angular momentum (cgs) removed
    let r = |k: usize, j: usize| ((k * 7 + j * 3) % 11) as f64 / 11.0 - 0.5;
    let mut sim = build(&|k, _| {
        (
            DVec3::new(r(k, 0), r(k, 1), r(k, 2)) * 40.0,
            DVec3::new(r(k, 3), r(k, 4), r(k, 5)) * 4e6,
        )
    });
    let moments = |sim: &Simulation| {
        let states: Vec<_> = members.iter().map(|&g| sim.grain_state(g)).collect();
        let m: f64 = states.iter().map(|s| s.mass).sum();
        let xc = states
            .iter()
            .map(|s| s.mass * DVec3::from_array(s.position))
            .sum::<DVec3>()
            / m;
        let p: DVec3 = states
            .iter()
            .map(|s| s.mass * DVec3::from_array(s.velocity))
            .sum();
        let l: DVec3 = states
            .iter()
            .map(|s| {
                let x = DVec3::from_array(s.position) - xc;
                s.mass * x.cross(DVec3::from_array(s.velocity))
                    + 0.4 * s.mass * s.radius * s.radius * DVec3::from_array(s.spin)
            })
            .sum();
        (p, l)
    };
    let ((p0, l0), k0) = (moments(&sim), kinetic(&sim));
    remove_rigid_motion(&mut sim, &members);
    let ((p1, l1), k1) = (moments(&sim), kinetic(&sim));
    println!(
        "random: |P| {:e} -> {:e}, |L| {:e} -> {:e}",
        p0.length(),
        p1.length(),
        l0.length(),
        l1.length()
    );
    assert!(p1.length() < 1e-13 * p0.length(), "{p1} of {p0}");
    assert!(l1.length() < 1e-12 * l0.length(), "{l1} of {l0}");
    // the motion was not rigid: some of it is left, less than before
    assert!(0.0 < k1 && k1 < k0, "{k1} of {k0}");
}

/// `coag grow` runs a 3D scene; the same bytes (wall times aside) with one
/// or two threads; bad 3D scenes name the file and the field.
#[test]
fn coag_grow_in_3d_is_deterministic_and_explains_bad_scenes() {
    let dir = std::env::temp_dir().join(format!("coag-grow3d-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = r#"(
        dimension: 3,
        material: "ice",
        distribution: (a_min: 1e-5, a_max: 1e-5),
        n_grains: 5,
        seed: 2,
        runs: [(label: "low", velocity: Low(10.0)), (label: "fast", velocity: Low(2000.0))],
        settle: (max_duration: 5e-8),
    )"#;
    let threads = |args: &[&str], n: &str| coag_env(args, &[("RAYON_NUM_THREADS", n)]);
    let scene = dir.join("g3.ron");
    std::fs::write(&scene, good).unwrap();
    let path = scene.to_str().unwrap();
    let (code, one, stderr) = threads(&["grow", path, "--json", "--quiet"], "1");
    assert_eq!(code, 0, "{stderr}");
    let (code, two, stderr) = threads(&["grow", path, "--json", "--quiet"], "2");
    assert_eq!(code, 0, "{stderr}");
    let bare = |s: &str| {
        let mut r: GrowthResult3 = serde_json::from_str(s).unwrap();
        for run in &mut r.runs {
            run.wall_seconds = 0.0;
        }
        serde_json::to_string(&r).unwrap()
    };
    assert_eq!(bare(&one), bare(&two));
    let result: GrowthResult3 = serde_json::from_str(&one).unwrap();
    let low: &GrowthRun3 = &result.runs[0];
    assert_eq!(low.aggregate.grains.len(), 5);
    assert!(result.reference.porosity_gyration.is_none());
    // a 3D result is not read as a 2D one
    assert!(serde_json::from_str::<GrowthResult>(&one).is_err());
    let (code, stdout, _) = coag(&["grow", path, "--quiet"]);
    assert_eq!(code, 0);
    assert!(stdout.contains("filling factor"), "{stdout}");

    let bad = dir.join("bad.ron");
    for (from, to, want) in [
        // a pair where a number goes: the place of the syntax error
        ("a_min: 1e-5", "a_min: (1e-5, 2e-5)", "bad.ron:4:"),
        ("n_grains: 5", "n_grains: 0", "bad.ron: field `n_grains`"),
        (
            "Low(2000.0)",
            "Low(-1.0)",
            "bad.ron: field `runs[1].velocity.Low`",
        ),
        (
            "dimension: 3",
            "dimension: 1",
            "bad.ron:2:20: field `dimension`: must be 2 or 3, got 1",
        ),
    ] {
        std::fs::write(&bad, good.replace(from, to)).unwrap();
        let (code, stdout, stderr) = coag(&["grow", bad.to_str().unwrap()]);
        assert_eq!(code, 2, "{to}: {stderr}");
        assert!(stdout.is_empty(), "{stdout}");
        assert!(stderr.contains(want), "{to}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A 2D driver refuses a 3D scene (and the other way round), naming the field.
#[test]
fn the_dimension_of_the_driver_is_the_scenes() {
    let s = setup(3, 1, &[10.0]);
    let quiet = |_: &str, _: &ImpactRecord| {};
    let e = coag::planar::growth::run(&s, &quiet).unwrap_err();
    assert!(e.to_string().contains("dimension"), "{e}");
    assert!(coag::planar::growth::grow(&s, &s.scene.runs[0], &quiet).is_err());
}

#[test]
fn the_bpca3d_scene_loads() {
    let p = crate::common::root().join("scenes/growth/bpca3d.ron");
    let s = GrowthSetup::load(&p).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.dimension(), coag::scene::Dimension::Three);
    assert_eq!(s.scene.runs.len(), 2);
}
