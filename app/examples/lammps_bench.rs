//! coag against serial LAMMPS on the same aggregate, in 3D (issue 12, item
//! 8) or in 2D (issue 24; docs/lammps.md, "coag against LAMMPS (measured)").
//!
//! ```sh
//! bash bench/lammps/install.sh                                  # once: target/lammps-venv
//! nice -n 10 cargo run --release --example lammps_bench -- 1000 10000 [--rounds 5]
//! nice -n 10 cargo run --release --example lammps_bench -- --dim 2 1000 [--rounds 5]
//! ```
//!
//! For each N: coag's 3D BPCA (ice, r = 1e-5 cm, seed 1, at delta0 and at
//! rest) is written with coag's extended XYZ writer to
//! `out/lammps/coag_bpca_N.xyz`; coag ([`coag_run`], in a child process of
//! its own) and LAMMPS with `twisting marshall` (the issue's choice) and
//! `twisting sds` (coag's twisting spring; the 2x target is judged against
//! it) time it at coag's automatic step, five rounds (`--rounds R`) alternating so
//! that both see the same machine load, and the medians are printed (and
//! the median and range of the ratio within each round): CPU seconds
//! per step, ns per grain-step, bytes per grain, the ratio LAMMPS / coag,
//! and rapier's own share of coag's memory. Without the LAMMPS venv the
//! example stops with a message saying how to make it.
//!
//! `--dim 2` (default 3) does the same in the plane: coag's 2D BPCA (the
//! same grains, seed and overlap; z = 0 in the file
//! `out/lammps/coag_bpca2d_N.xyz`), timed with coag's planar simulation
//! (`coag::planar`, the same options as in 3D, no twisting: there is none in
//! 2D), against LAMMPS in 2D (`granular.py bench --dimension 2`: `dimension
//! 2`, z periodic, `fix enforce2d`, the same pair coefficients with
//! `twisting none`, sphere mass and inertia as coag's 2D grains have). Each
//! round prints, for both codes, the contacts at the start and the end,
//! the step, the translational and rotational kinetic energy after the
//! steps and the grains' rms displacement (coag also its dissipation and
//! ledger error), so that one sees they ran the same system.
//!
//! `lammps_bench [--dim 2] --coag FILE STEPS [STATE.json]` runs the coag
//! half alone and prints its JSON (with a fingerprint of the final state's
//! bits, to check that a speed-up changed nothing; the final state of every
//! grain goes to `STATE.json` if given); `lammps_bench [--dim 2] --rapier
//! FILE` prints the memory of a bare rapier world of the same grains.

use coag::aggregate::{Aggregate, Aggregate3, SizeDistribution};
use coag::contact::{ModelOptions, PullOff};
use coag::material::Material;
use coag::trajectory;
use coag_figures::testbed;
use serde_json::Value;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// Grain radius (cm) of the benchmark aggregate.
const RADIUS: f64 = 1e-5;
/// Seed of the benchmark aggregate.
const SEED: u64 = 1;

/// Timed steps: enough for a stable time per step, short at N = 10 000.
fn steps_for(n: usize) -> usize {
    if n <= 2000 {
        3000
    } else {
        300
    }
}

/// Rounds of both codes unless `--rounds R` says otherwise.
const ROUNDS: usize = 5;

/// One timed run of either code.
#[derive(Clone, Copy, Debug)]
struct Run {
    s_per_step: f64,
    bytes_per_grain: f64,
    dt: f64,
    grains: f64,
    contacts: f64,
    /// What the run ended with (the check that both codes ran the same
    /// system; NaN where a side does not report it).
    end: End,
}

/// The state after the warm-up and timed steps.
#[derive(Clone, Copy, Debug)]
struct End {
    contacts: f64,
    kinetic_translational: f64,
    kinetic_rotational: f64,
    /// Root-mean-square displacement of the grains from the start (cm).
    moved_rms: f64,
}

impl End {
    fn of(v: &Value, translational: &str, rotational: &str) -> End {
        let num = |key: &str| v.get(key).and_then(Value::as_f64).unwrap_or(f64::NAN);
        // LAMMPS gives [start, end] pairs
        let last = |key: &str| {
            v.get(key)
                .and_then(|x| x.as_array().and_then(|a| a.last()?.as_f64()).or(x.as_f64()))
                .unwrap_or(f64::NAN)
        };
        End {
            contacts: num("contacts_end"),
            kinetic_translational: last(translational),
            kinetic_rotational: last(rotational),
            moved_rms: num("displacement_rms_cm"),
        }
    }
}

/// The aggregate of both codes: coag's BPCA of `n` ice grains of radius
/// [`RADIUS`], seed [`SEED`], bonded at the JKR equilibrium overlap delta0
/// and at rest, in 3D ([`Aggregate3`]) or, with `dim` 2, in the plane
/// ([`Aggregate`], z = 0 in the file), written with coag's extended XYZ
/// writer.
fn write_aggregate(n: usize, xyz: &Path, dim: u8) -> Result<(), String> {
    let ice = Material::by_name("ice").expect("ice is a material of Table 1");
    let overlap = |a: f64, b: f64| testbed::equilibrium_overlap(&ice, a, b);
    let sizes = SizeDistribution::Single { radius: RADIUS };
    let bpca = |e| format!("BPCA: {e}");
    let atoms = if dim == 2 {
        let a = Aggregate::bpca(n, &sizes, 0, SEED, &overlap).map_err(bpca)?;
        trajectory::aggregate_atoms(&a, &ice.name)
    } else {
        let a = Aggregate3::bpca(n, &sizes, 0, SEED, &overlap).map_err(bpca)?;
        trajectory::aggregate_atoms(&a, &ice.name)
    };
    let file = std::fs::File::create(xyz).map_err(|e| format!("{}: {e}", xyz.display()))?;
    let mut w = std::io::BufWriter::new(file);
    trajectory::write_frame(&mut w, 0.0, &atoms)
        .and_then(|_| w.flush())
        .map_err(|e| format!("{}: {e}", xyz.display()))
}

/// The coag half: times coag's step (3D, or 2D with `dim` 2) on `xyz` for
/// `steps` steps at coag's automatic step, returned in [`Run::dt`], in a
/// child process of its own (this example, `[--dim 2] --coag FILE STEPS`:
/// `coag_child` of [`spatial_half`] or [`planar_half`]) so that its memory
/// is measured from a fresh process, as LAMMPS's is.
fn coag_run(xyz: &Path, steps: usize, dim: u8) -> Result<Run, String> {
    let steps = steps.to_string();
    let mut args: Vec<&std::ffi::OsStr> = vec!["--coag".as_ref(), xyz.as_os_str(), steps.as_ref()];
    if dim == 2 {
        args.splice(0..0, ["--dim".as_ref(), "2".as_ref()]);
    }
    let v = child(&args)?;
    let get = |key: &str| {
        v.get(key)
            .and_then(Value::as_f64)
            .ok_or_else(|| format!("coag run output: missing number '{key}'"))
    };
    eprintln!(
        "  coag: {:.1} ns per grain-step (thread CPU; process CPU {:.1}, wall {:.1}), {} neighbour-list rebuilds, {} contacts at the end, kinetic {:.2e} erg, dissipated {:.2e} erg, ledger error {:.1e} erg, state {}",
        get("s_per_step")? / get("grains")? * 1e9,
        get("process_cpu_s_per_step")? / get("grains")? * 1e9,
        get("wall_s_per_step")? / get("grains")? * 1e9,
        get("neighbour_rebuilds")?,
        get("contacts_end")?,
        get("kinetic_erg_end")?,
        get("dissipated_erg_end")?,
        get("ledger_error_erg")?,
        v.get("fingerprint").and_then(Value::as_str).unwrap_or("?")
    );
    let end = End::of(
        &v,
        "kinetic_translational_erg_end",
        "kinetic_rotational_erg_end",
    );
    if dim == 2 {
        eprintln!(
            "  coag 2D: {} contacts at the start, step {:.4e} s, kinetic {:.3e} translational + {:.3e} rotational erg after the steps, rms displacement {:.3e} cm",
            get("contacts_start")?,
            get("time_step_s")?,
            end.kinetic_translational,
            end.kinetic_rotational,
            end.moved_rms
        );
    }
    Ok(Run {
        s_per_step: get("s_per_step")?,
        bytes_per_grain: get("bytes_per_grain")?,
        dt: get("time_step_s")?,
        grains: get("grains")?,
        contacts: get("contacts_start")?,
        end,
    })
}

/// Runs this example with `args` in a child process and parses the JSON it prints.
fn child(args: &[&std::ffi::OsStr]) -> Result<Value, String> {
    let exe = std::env::current_exe().map_err(|e| format!("own executable: {e}"))?;
    let mut cmd = Command::new(&exe);
    // one thread, as serial LAMMPS (the timer is the thread's CPU clock)
    cmd.args(args).env("RAYON_NUM_THREADS", "1");
    let what = args.iter().map(|a| a.to_string_lossy()).collect::<Vec<_>>();
    let out = output_of(cmd, &format!("lammps_bench {}", what.join(" ")))?;
    serde_json::from_slice(&out).map_err(|e| format!("child output: {e}"))
}

/// The standard output of `cmd`, or an error naming `what` with its standard error.
fn output_of(mut cmd: Command, what: &str) -> Result<Vec<u8>, String> {
    let out = cmd
        .output()
        .map_err(|e| format!("cannot start {}: {e}", cmd.get_program().to_string_lossy()))?;
    if !out.status.success() {
        return Err(format!(
            "{what} failed ({}): {}",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    Ok(out.stdout)
}

/// Warm-up steps before the timed ones (as `granular.py bench`).
const WARMUP: u64 = 10;

/// The halves of the benchmark that run in a child process, for one
/// dimension: expanded in [`spatial_half`] (3D, `coag::spatial`) and
/// [`planar_half`] (2D, `coag::planar`), each of which gives the few
/// things that differ (`grain_init`, `state_values`, `UNIT_INERTIA`).
macro_rules! children {
    ($world:ident, $dim:literal) => {
        use super::*;
        use coag::$world::world::{GrainInit, GrainState, Pipeline, Simulation, TimeStepControl};

        /// The timed coag run on `xyz` (docs/lammps.md, "What the coag side
        /// must add"): rolling, sliding and (3D) twisting with slip, no
        /// damping, force-controlled pull-off (LAMMPS jkr's), the neighbour
        /// list with a skin of 0.1 smallest radius, coag's automatic step
        /// (fixed). The CPU time is the thread's, the memory the peak
        /// resident set of the timed steps above the resident set before the
        /// system is built. Returns the JSON printed.
        pub fn coag_child(xyz: &Path, steps: u64, state: Option<&Path>) -> Result<Value, String> {
            let (materials, grains) = read_xyz(xyz)?;
            let n = grains.len();
            let rss_before = status_kib("VmRSS")?;
            let options = ModelOptions {
                pull_off: PullOff::Force,
                ..ModelOptions::default()
            };
            let control = TimeStepControl {
                pipeline: Pipeline::NeighbourList { skin: 0.1 },
                ..TimeStepControl::default()
            };
            let mut sim = Simulation::new(materials, &[], &grains, options, &control)
                .map_err(|e| format!("{}: {e}", xyz.display()))?;
            let contacts = sim.adhesion.contacts().len();
            sim.step_n(WARMUP).map_err(|e| e.to_string())?;
            let rebuilds = sim.collision_detections();
            let peak_reset = reset_peak_rss();
            let (t0, p0, w0) = (
                cpu_time(CLOCK_THREAD),
                cpu_time(CLOCK_PROCESS),
                Instant::now(),
            );
            sim.step_n(steps).map_err(|e| e.to_string())?;
            let (t1, p1, wall) = (
                cpu_time(CLOCK_THREAD),
                cpu_time(CLOCK_PROCESS),
                w0.elapsed(),
            );
            let peak = status_kib("VmHWM")?;
            let s = steps as f64;
            let ledger = sim.ledger();
            let states: Vec<GrainState> = (0..n as u32).map(|g| sim.grain_state(g)).collect();
            if let Some(path) = state {
                // the final state, to compare two builds grain by grain
                let text = serde_json::to_string(&states).map_err(|e| e.to_string())?;
                std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))?;
            }
            // the bits of the final state: a speed-up that keeps them changed nothing
            let mut fingerprint: u64 = 0;
            for st in &states {
                for v in state_values(st) {
                    fingerprint = fingerprint.rotate_left(7) ^ v.to_bits();
                }
            }
            // how far the grains moved from the start (to compare with LAMMPS)
            let moved: Vec<f64> = states
                .iter()
                .zip(&grains)
                .map(|(st, g)| coag::aggregate::distance(st.position, g.position))
                .collect();
            let moved_max = moved.iter().fold(0.0_f64, |m, d| m.max(*d));
            let moved_rms = (moved.iter().map(|d| d * d).sum::<f64>() / n as f64).sqrt();
            Ok(serde_json::json!({
                "source": xyz.display().to_string(),
                "dimension": $dim,
                "grains": n,
                "contacts_start": contacts,
                "contacts_end": sim.adhesion.contacts().len(),
                "time_step_s": sim.time_step(),
                "steps": steps,
                "s_per_step": (t1 - t0) / s,
                "process_cpu_s_per_step": (p1 - p0) / s,
                "wall_s_per_step": wall.as_secs_f64() / s,
                "neighbour_rebuilds": sim.collision_detections() - rebuilds,
                // at rest at the start: the ledger's error in erg, beside the energy released
                "ledger_error_erg": ledger.initial_total - ledger.total,
                "kinetic_erg_end": ledger.kinetic(),
                "kinetic_translational_erg_end": ledger.kinetic_translational,
                "kinetic_rotational_erg_end": ledger.kinetic_rotational,
                "dissipated_erg_end": ledger.dissipated.total(),
                // over the warm-up and timed steps, from the start
                "displacement_rms_cm": moved_rms,
                "displacement_max_cm": moved_max,
                "fingerprint": format!("{fingerprint:016x}"),
                "rss_before_kib": rss_before,
                "peak_rss_kib": peak,
                "peak_rss_measured_over": if peak_reset { "timed run" } else { "whole process" },
                "bytes_per_grain": (peak as f64 - rss_before as f64) * 1024.0 / n as f64,
            }))
        }

        /// The share of rapier's own structures in coag's memory: the
        /// resident set that a bare rapier world (rapier3d or rapier2d) of
        /// the grains of `xyz` adds (one dynamic body and one ball collider
        /// per grain, built as coag builds them, lengths in grain radii)
        /// after one run of its collision pipeline with coag's skin of 0.1
        /// radius as prediction distance, the run that fills coag's
        /// neighbour list. Returns the JSON printed.
        pub fn rapier_child(xyz: &Path) -> Result<Value, String> {
            use coag::$world::rapier::prelude::*;
            let (_, grains) = read_xyz(xyz)?;
            let n = grains.len();
            let l = grains[0].radius;
            let rss_before = status_kib("VmRSS")?;
            let mut world = PhysicsWorld {
                gravity: Vector::ZERO,
                ..PhysicsWorld::default()
            };
            for g in &grains {
                let body = RigidBodyBuilder::dynamic()
                    .translation(Vector::from_array(g.position.map(|x| x / l)))
                    .can_sleep(false)
                    .additional_mass_properties(MassProperties::new(
                        Vector::ZERO,
                        1.0,
                        unit_inertia(),
                    ))
                    .build();
                let body = world.bodies.insert(body);
                let collider = ColliderBuilder::ball(g.radius / l)
                    .density(0.0)
                    .solver_groups(InteractionGroups::none())
                    .build();
                world
                    .colliders
                    .insert_with_parent(collider, body, &mut world.bodies);
            }
            let rss_sets = status_kib("VmRSS")?;
            world.collision_pipeline.step(
                0.1,
                &mut world.islands,
                &mut world.broad_phase,
                &mut world.narrow_phase,
                &mut world.bodies,
                &mut world.colliders,
                &(),
                &(),
            );
            let rss_after = status_kib("VmRSS")?;
            let pairs = world.narrow_phase.contact_pairs().count();
            let per = |kib: u64| kib as f64 * 1024.0 / n as f64;
            Ok(serde_json::json!({
                "grains": n,
                "narrow_phase_pairs": pairs,
                "bytes_per_grain_bodies_colliders": per(rss_sets - rss_before),
                "bytes_per_grain_collision_pipeline": per(rss_after - rss_sets),
                "bytes_per_grain_rapier": per(rss_after - rss_before),
            }))
        }

        /// The grains of the first frame of an extended XYZ file of coag's
        /// trajectory format (either form: see `coag::trajectory`), with the
        /// materials named by the material column (or by the species in the
        /// first form).
        fn read_xyz(path: &Path) -> Result<(Vec<Material>, Vec<GrainInit>), String> {
            let text =
                std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            let bad = |line: usize, why: String| format!("{}: line {line}: {why}", path.display());
            let atoms = trajectory::read_frame(&text).map_err(|(line, why)| bad(line, why))?;
            let mut materials = Vec::<Material>::new();
            let mut grains = Vec::with_capacity(atoms.len());
            for (k, a) in atoms.iter().enumerate() {
                let material = match materials.iter().position(|m| m.name == a.material) {
                    Some(i) => i,
                    None => {
                        let m = Material::by_name(&a.material).ok_or_else(|| {
                            bad(k + 3, format!("unknown material '{}'", a.material))
                        })?;
                        materials.push(m);
                        materials.len() - 1
                    }
                };
                grains.push(grain_init(material as u32, a).map_err(|why| bad(k + 3, why))?);
            }
            Ok((materials, grains))
        }
    };
}

/// The 3D halves (`coag::spatial`).
mod spatial_half {
    children!(spatial, 3);

    fn grain_init(material: u32, a: &trajectory::Atom) -> Result<GrainInit, String> {
        Ok(GrainInit {
            material,
            radius: a.radius,
            position: a.position,
            velocity: a.velocity,
            spin: [0.0; 3],
            tag: a.tag,
        })
    }

    /// Every number of a grain's state, in the fingerprint's order.
    fn state_values(st: &GrainState) -> impl Iterator<Item = f64> {
        let q = st.angle.to_array();
        st.position
            .into_iter()
            .chain(st.velocity)
            .chain(st.spin)
            .chain(q)
    }

    fn unit_inertia() -> coag::spatial::rapier::math::Vector {
        coag::spatial::rapier::math::Vector::splat(0.4)
    }
}

/// The 2D halves (`coag::planar`): spheres whose centres move in the plane
/// z = 0 (sphere mass and inertia, 2/5 m r^2).
mod planar_half {
    children!(planar, 2);

    fn grain_init(material: u32, a: &trajectory::Atom) -> Result<GrainInit, String> {
        if a.position[2] != 0.0 || a.velocity[2] != 0.0 {
            return Err(format!(
                "a 2D grain needs z = 0 and v_z = 0, got z = {:e}, v_z = {:e}",
                a.position[2], a.velocity[2]
            ));
        }
        Ok(GrainInit {
            material,
            radius: a.radius,
            position: [a.position[0], a.position[1]],
            velocity: [a.velocity[0], a.velocity[1]],
            spin: 0.0,
            tag: a.tag,
        })
    }

    /// Every number of a grain's state, in the fingerprint's order.
    fn state_values(st: &GrainState) -> impl Iterator<Item = f64> {
        st.position
            .into_iter()
            .chain(st.velocity)
            .chain([st.spin, st.angle])
    }

    fn unit_inertia() -> f64 {
        0.4
    }
}

/// A field of /proc/self/status (KiB): VmRSS, or VmHWM (the peak).
fn status_kib(field: &str) -> Result<u64, String> {
    let status = std::fs::read_to_string("/proc/self/status")
        .map_err(|e| format!("/proc/self/status: {e}"))?;
    status
        .lines()
        .find_map(|l| l.strip_prefix(field)?.strip_prefix(':'))
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
        .ok_or_else(|| format!("/proc/self/status: no {field}"))
}

/// Resets VmHWM to the current resident set (Linux 4.0 and later); false
/// if refused.
fn reset_peak_rss() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

const CLOCK_THREAD: libc::clockid_t = libc::CLOCK_THREAD_CPUTIME_ID;
const CLOCK_PROCESS: libc::clockid_t = libc::CLOCK_PROCESS_CPUTIME_ID;

/// CPU time (s) of the calling thread or of the process.
fn cpu_time(clock: libc::clockid_t) -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid timespec for the call to write.
    let rc = unsafe { libc::clock_gettime(clock, &mut t) };
    assert_eq!(rc, 0, "clock_gettime of a CPU clock");
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

/// The workspace root (the application is one of its folders).
fn repo() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

fn python() -> Result<PathBuf, String> {
    let venv = std::env::var_os("LAMMPS_VENV")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo().join("target/lammps-venv"));
    let py = venv.join("bin/python");
    if py.is_file() {
        Ok(py)
    } else {
        Err(format!(
            "no LAMMPS environment at {}: run `bash bench/lammps/install.sh` first",
            venv.display()
        ))
    }
}

/// Runs `granular.py ARGS` and returns its standard output.
fn granular(py: &Path, args: &[String]) -> Result<String, String> {
    let mut cmd = Command::new(py);
    cmd.arg(repo().join("bench/lammps/granular.py")).args(args);
    let out = output_of(cmd, &format!("granular.py {}", args.join(" ")))?;
    String::from_utf8(out).map_err(|e| format!("granular.py output: {e}"))
}

fn field(v: &Value, key: &str) -> Result<f64, String> {
    v.get(key)
        .and_then(Value::as_f64)
        .ok_or_else(|| format!("granular.py --json: missing number '{key}'"))
}

/// One timed LAMMPS run (`granular.py bench`) on `xyz`, in 3D or, with
/// `dim` 2, in 2D (`--dimension 2`; `twisting` must be `none` there).
fn lammps_run(
    py: &Path,
    xyz: &Path,
    steps: usize,
    dt: Option<f64>,
    twisting: &str,
    dim: u8,
) -> Result<Run, String> {
    let mut args = vec![
        "bench".to_string(),
        "--xyz".into(),
        xyz.display().to_string(),
        "--steps".into(),
        steps.to_string(),
        "--twisting".into(),
        twisting.into(),
        "--json".into(),
    ];
    if let Some(dt) = dt {
        args.extend(["--dt".to_string(), format!("{dt:e}")]);
    }
    if dim == 2 {
        args.extend(["--dimension".to_string(), "2".into()]);
    }
    let text = granular(py, &args)?;
    let v: Value = serde_json::from_str(&text).map_err(|e| format!("granular.py --json: {e}"))?;
    let run = Run {
        s_per_step: field(&v, "s_per_step")?,
        bytes_per_grain: field(&v, "bytes_per_grain")?,
        dt: field(&v, "time_step_s")?,
        grains: field(&v, "grains")?,
        contacts: field(&v, "contacts_start")?,
        end: End::of(&v, "kinetic_erg_start_end", "rotational_erg_start_end"),
    };
    if dim == 2 {
        eprintln!(
            "  LAMMPS 2D: {} contacts at the start, {} at the end, step {:.4e} s, kinetic {:.3e} translational + {:.3e} rotational erg after the steps, rms displacement {:.3e} cm",
            run.contacts,
            run.end.contacts,
            run.dt,
            run.end.kinetic_translational,
            run.end.kinetic_rotational,
            run.end.moved_rms
        );
    }
    Ok(run)
}

fn median(mut v: Vec<Run>) -> Run {
    v.sort_by(|a, b| a.s_per_step.total_cmp(&b.s_per_step));
    v[v.len() / 2]
}

fn print_row(name: &str, r: &Run) {
    println!(
        "  {name:24} {:10.4e} s/step {:8.1} ns per grain-step {:8.0} bytes per grain (step {:.4e} s, {} grains, {} contacts)",
        r.s_per_step,
        r.s_per_step / r.grains * 1e9,
        r.bytes_per_grain,
        r.dt,
        r.grains,
        r.contacts
    );
}

/// The median of `v` (not empty).
fn median_of(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// The within-round ratios `lammps[k] / coag[k]` (both codes under the same
/// load), with their smallest and largest.
fn paired_ratios(lammps: &[Run], coag: &[Run]) -> (Vec<f64>, f64, f64) {
    let paired: Vec<f64> = lammps
        .iter()
        .zip(coag)
        .map(|(l, c)| l.s_per_step / c.s_per_step)
        .collect();
    let (lo, hi) = paired.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), r| {
        (lo.min(*r), hi.max(*r))
    });
    (paired, lo, hi)
}

/// rapier's own share of coag's memory (`[--dim 2] --rapier FILE`), printed.
fn print_rapier_share(xyz: &Path, dim: u8) -> Result<(), String> {
    let mut args: Vec<&std::ffi::OsStr> = vec!["--rapier".as_ref(), xyz.as_os_str()];
    if dim == 2 {
        args.splice(0..0, ["--dim".as_ref(), "2".as_ref()]);
    }
    let r = child(&args)?;
    let share = |key: &str| r.get(key).and_then(Value::as_f64).unwrap_or(f64::NAN);
    println!(
        "  of coag's memory, rapier's own structures: {:.0} bytes per grain ({:.0} bodies and colliders, {:.0} broad and narrow phase, {} narrow-phase pairs)",
        share("bytes_per_grain_rapier"),
        share("bytes_per_grain_bodies_colliders"),
        share("bytes_per_grain_collision_pipeline"),
        share("narrow_phase_pairs")
    );
    Ok(())
}

/// The benchmark at `n` grains in dimension `dim`: coag's BPCA, then
/// `rounds` rounds of coag's step against LAMMPS's (in 3D with `twisting
/// marshall` and `sds`, the 2x target judged against `sds`; in 2D with
/// `twisting none`), alternating so that both see the same load.
fn bench(py: &Path, n: usize, rounds: usize, dim: u8) -> Result<(), String> {
    let (stem, variants, target): (&str, &[&str], usize) = if dim == 2 {
        ("coag_bpca2d", &["none"], 0)
    } else {
        ("coag_bpca", &["marshall", "sds"], 1)
    };
    let dir = repo().join("out/lammps");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let xyz = dir.join(format!("{stem}_{n}.xyz"));
    write_aggregate(n, &xyz, dim)?;
    let steps = steps_for(n);
    let mut coag = Vec::new();
    let mut lammps: Vec<Vec<Run>> = vec![Vec::new(); variants.len()];
    for round in 0..rounds {
        eprintln!("N = {n} ({dim}D), round {}", round + 1);
        // coag first: LAMMPS then runs at coag's step
        let c = coag_run(&xyz, steps, dim)?;
        for (v, runs) in variants.iter().zip(&mut lammps) {
            let l = lammps_run(py, &xyz, steps, Some(c.dt), v, dim)?;
            eprintln!(
                "  LAMMPS ({v}): {:.1} ns per grain-step; LAMMPS / coag {:.2}",
                l.s_per_step / l.grains * 1e9,
                l.s_per_step / c.s_per_step
            );
            runs.push(l);
        }
        coag.push(c);
    }
    // the ratio within each round (both codes under the same load), beside
    // the ratio of the medians
    let (paired, lo, hi) = paired_ratios(&lammps[target], &coag);
    println!(
        "N = {n}, {dim}D ({}, {steps} steps, median of {rounds} rounds, CPU time)",
        xyz.display()
    );
    let c = median(coag);
    let ls: Vec<Run> = lammps.into_iter().map(median).collect();
    print_row(&format!("coag {dim}D"), &c);
    for (v, l) in variants.iter().zip(&ls) {
        print_row(&format!("LAMMPS {dim}D twisting {v}"), l);
    }
    if dim == 2 {
        // the same system: the same grains, contacts and step, and after
        // the steps the same kinetic energies and displacements
        for (name, r) in [("coag", &c), ("LAMMPS", &ls[0])] {
            println!(
                "  {name:6} after {} steps: {} contacts, kinetic {:.4e} translational + {:.4e} rotational erg, rms displacement {:.4e} cm",
                steps as u64 + WARMUP,
                r.end.contacts,
                r.end.kinetic_translational,
                r.end.kinetic_rotational,
                r.end.moved_rms
            );
        }
    }
    for (k, (v, l)) in variants.iter().zip(&ls).enumerate() {
        if l.grains != c.grains || l.contacts != c.contacts || l.dt != c.dt {
            println!(
                "  note: LAMMPS ({v}) starts with {} grains, {} contacts and a step of {:e} s, coag with {}, {} and {:e} s",
                l.grains, l.contacts, l.dt, c.grains, c.contacts, c.dt
            );
        }
        println!(
            "  ratio LAMMPS ({v}) / coag: {:.2}{}",
            l.s_per_step / c.s_per_step,
            if k == target {
                " (the target: at least 2)"
            } else {
                ""
            }
        );
    }
    println!(
        "  ratio LAMMPS ({}) / coag within each round: median {:.2}, from {lo:.2} to {hi:.2}",
        variants[target],
        median_of(paired)
    );
    print_rapier_share(&xyz, dim)
}

/// Takes `--dim D` (2 or 3; default 3) out of `args`, wherever it is.
fn take_dim(args: &mut Vec<String>) -> Result<u8, String> {
    let Some(k) = args.iter().position(|a| a == "--dim") else {
        return Ok(3);
    };
    let dim = match args.get(k + 1).map(String::as_str) {
        Some("2") => 2,
        Some("3") => 3,
        _ => return Err("--dim takes 2 or 3".into()),
    };
    args.drain(k..k + 2);
    Ok(dim)
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let dim = take_dim(&mut args).unwrap_or_else(|e| {
        eprintln!("lammps_bench: {e}");
        std::process::exit(2);
    });
    if args
        .first()
        .is_some_and(|a| a == "--coag" || a == "--rapier")
    {
        // the coag half in a process of its own (see `coag_run`), or the
        // memory of rapier's structures alone (`rapier_child`)
        let steps = args.get(2).and_then(|s| s.parse::<u64>().ok());
        let result = match (args[0].as_str(), args.get(1), steps, dim) {
            ("--coag", Some(xyz), Some(steps), 3) => {
                spatial_half::coag_child(Path::new(xyz), steps, args.get(3).map(Path::new))
            }
            ("--coag", Some(xyz), Some(steps), _) => {
                planar_half::coag_child(Path::new(xyz), steps, args.get(3).map(Path::new))
            }
            ("--rapier", Some(xyz), _, 3) => spatial_half::rapier_child(Path::new(xyz)),
            ("--rapier", Some(xyz), _, _) => planar_half::rapier_child(Path::new(xyz)),
            _ => Err(
                "usage: lammps_bench [--dim 2] --coag FILE STEPS [STATE.json] | [--dim 2] --rapier FILE"
                    .into(),
            ),
        };
        match result {
            Ok(v) => println!("{v}"),
            Err(e) => {
                eprintln!("lammps_bench: {e}");
                std::process::exit(1);
            }
        }
        return;
    }
    let mut sizes = Vec::new();
    let mut rounds = ROUNDS;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if a == "--rounds" {
            match it.next().map(|r| r.parse::<usize>()) {
                Some(Ok(r)) if r >= 1 => rounds = r,
                _ => {
                    eprintln!("lammps_bench: --rounds takes a count >= 1");
                    std::process::exit(2);
                }
            }
            continue;
        }
        match a.parse::<usize>() {
            Ok(n) if n >= 2 => sizes.push(n),
            _ => {
                eprintln!(
                    "lammps_bench: expected grain counts >= 2, --rounds R or --dim 2, got '{a}'"
                );
                std::process::exit(2);
            }
        }
    }
    if sizes.is_empty() {
        sizes = vec![1000, 10_000];
    }
    let result = python().and_then(|py| sizes.iter().try_for_each(|&n| bench(&py, n, rounds, dim)));
    if let Err(e) = result {
        eprintln!("lammps_bench: {e}");
        std::process::exit(1);
    }
}
