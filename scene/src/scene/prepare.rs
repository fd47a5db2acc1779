//! [`Scene::prepare`]: every field checked, names resolved, aggregates
//! generated and relaxed, impactors placed, overlaps refused. One pass per
//! method of [`Preparation`], in the order they run.

use super::checks::{check_generator, finite, positive};
use super::{Body, ImpactorSpec, Projectile, Scene, SceneError, Speed};
use crate::contact::ModelOptions;
use crate::material::Material;
use crate::step_control::TimeStepControl;
use std::path::Path;

/// A scene whose materials, physics and run control are checked and
/// resolved (in either dimension); its bodies are prepared by the
/// dimension's `scene` module (src/scene/dim).
pub struct Preparation<'a> {
    pub scene: &'a Scene,
    pub file: Option<&'a Path>,
    pub materials: Vec<Material>,
    pub interface_energies: Vec<(u32, u32, f64)>,
    /// The material index of each body.
    pub body_material: Vec<u32>,
    pub options: ModelOptions,
    /// Relaxation's control: the run's, with its own automatic step (a
    /// forced run step is checked against the run's speeds when the
    /// simulation is built).
    pub control: TimeStepControl,
    pub sweep_len: usize,
}

impl<'a> Preparation<'a> {
    /// Checks and resolves materials, interface energies, physics, run
    /// control and the sweep.
    pub fn new(scene: &'a Scene, file: Option<&'a Path>) -> Result<Self, SceneError> {
        let err = |field: String, reason: String| scene_error(file, field, reason);
        let mut materials: Vec<Material> = Vec::new();
        for (k, m) in scene.materials.iter().enumerate() {
            if Material::by_name(&m.name).is_some() {
                return Err(err(
                    format!("materials[{k}].name"),
                    format!("'{}' is a Table 1 material; choose another name", m.name),
                ));
            }
            if scene.materials[..k].iter().any(|o| o.name == m.name) {
                return Err(err(
                    format!("materials[{k}].name"),
                    format!("duplicate material '{}'", m.name),
                ));
            }
            m.validate()
                .map_err(|e| err(format!("materials[{k}].{}", e.field), e.reason))?;
            materials.push(m.clone());
        }
        let mut index_of = |name: &str, field: String| -> Result<u32, SceneError> {
            if let Some(i) = materials.iter().position(|m| {
                m.name == name || Material::by_name(name).is_some_and(|t| t.name == m.name)
            }) {
                return Ok(i as u32);
            }
            match scene.materials.iter().find(|m| m.name == name).cloned().or_else(|| Material::by_name(name)) {
                Some(m) => {
                    materials.push(m);
                    Ok(materials.len() as u32 - 1)
                }
                None => Err(err(
                    field,
                    format!("unknown material '{name}' (Table 1: quartz/silicate, polystyrene, graphite, iron, ice; or define it in `materials`)"),
                )),
            }
        };
        // material names first (bodies, then interface energies)
        let mut body_material = Vec::with_capacity(scene.bodies.len());
        for (k, b) in scene.bodies.iter().enumerate() {
            let (name, field) = match b {
                Body::Grain(g) => (&g.material, format!("bodies[{k}].material")),
                Body::Aggregate(a) => (&a.material, format!("bodies[{k}].material")),
                Body::Impactor(i) => match &i.projectile {
                    Projectile::Grain { material, .. } | Projectile::Aggregate { material, .. } => {
                        (material, format!("bodies[{k}].projectile.material"))
                    }
                },
                Body::Wall(w) => (&w.material, format!("bodies[{k}].material")),
                Body::Obstacle(o) => (&o.material, format!("bodies[{k}].material")),
            };
            body_material.push(index_of(name, field)?);
        }
        let mut interface_energies = Vec::new();
        for (k, ie) in scene.interface_energies.iter().enumerate() {
            let a = index_of(
                &ie.materials.0,
                format!("interface_energies[{k}].materials.0"),
            )?;
            let b = index_of(
                &ie.materials.1,
                format!("interface_energies[{k}].materials.1"),
            )?;
            finite(ie.gamma12).map_err(|r| err(format!("interface_energies[{k}].gamma12"), r))?;
            interface_energies.push((a, b, ie.gamma12));
        }
        let mut prep = Preparation {
            scene,
            file,
            materials,
            interface_energies,
            body_material,
            options: scene.physics,
            control: TimeStepControl {
                fixed: None,
                ..scene.run.time_step
            },
            sweep_len: 1,
        };
        prep.check_physics_and_run()?;
        prep.sweep_len = prep.check_sweep()?;
        prep.check_generators()?;
        Ok(prep)
    }

    /// The error at `field`, in this scene's file.
    pub fn err(&self, field: String, reason: String) -> SceneError {
        scene_error(self.file, field, reason)
    }

    fn check_physics_and_run(&self) -> Result<(), SceneError> {
        let err = |field: &str, reason: String| self.err(field.into(), reason);
        let p = &self.scene.physics;
        positive(p.xi_crit).map_err(|r| err("physics.xi_crit", r))?;
        if let Some(a) = p.damping_time {
            if !(a.is_finite() && a >= 0.0) {
                return Err(err(
                    "physics.damping_time",
                    format!("must be a non-negative finite time (s), got {a}"),
                ));
            }
        }
        let r = &self.scene.run;
        positive(r.duration).map_err(|e| err("run.duration", e))?;
        r.time_step
            .check()
            .map_err(|(f, why)| err(&format!("run.time_step.{f}"), why))?;
        if r.ledger_every == 0 {
            return Err(err("run.ledger_every", "must be at least 1".into()));
        }
        for x in r.gravity.components() {
            finite(x).map_err(|e| err("run.gravity", format!("{e} (cm s^-2)")))?;
        }
        for (i, &d) in r.durations.iter().enumerate() {
            positive(d).map_err(|e| self.err(format!("run.durations[{i}]"), e))?;
        }
        Ok(())
    }

    /// The sweep's length: every list of speeds has the same length, and
    /// so has `run.durations` if given.
    fn check_sweep(&self) -> Result<usize, SceneError> {
        let err = |field: String, reason: String| self.err(field, reason);
        let mut sweep: Option<(usize, usize)> = None; // (length, body)
        for (k, b) in self.scene.bodies.iter().enumerate() {
            let Body::Impactor(imp) = b else { continue };
            let values = imp.speed.values();
            if values.is_empty() {
                return Err(err(
                    format!("bodies[{k}].speed"),
                    "the list of speeds is empty".into(),
                ));
            }
            for (i, &v) in values.iter().enumerate() {
                let field = match imp.speed {
                    Speed::One(_) => format!("bodies[{k}].speed"),
                    Speed::Sweep(_) => format!("bodies[{k}].speed[{i}]"),
                };
                positive(v).map_err(|e| err(field, format!("{e} (cm/s)")))?;
            }
            for (i, v) in imp.shown.iter().enumerate() {
                if !values.contains(v) {
                    return Err(err(
                        format!("bodies[{k}].shown[{i}]"),
                        format!("{v} is not one of the speeds {values:?}"),
                    ));
                }
            }
            if let Speed::Sweep(v) = &imp.speed {
                match sweep {
                    Some((n, j)) if n != v.len() => {
                        return Err(err(
                            format!("bodies[{k}].speed"),
                            format!(
                                "a sweep of {} speeds, but bodies[{j}].speed has {n}: sweeps must have the same length",
                                v.len()
                            ),
                        ))
                    }
                    _ => sweep = Some((v.len(), k)),
                }
            }
        }
        let sweep_len = sweep.map_or(1, |s| s.0);
        let durations = &self.scene.run.durations;
        if !durations.is_empty() && durations.len() != sweep_len {
            return Err(err(
                "run.durations".into(),
                format!(
                    "{} durations for a sweep of {sweep_len} entries",
                    durations.len()
                ),
            ));
        }
        Ok(sweep_len)
    }

    /// Every generator within the grain limit before any is run.
    fn check_generators(&self) -> Result<(), SceneError> {
        for (k, b) in self.scene.bodies.iter().enumerate() {
            let (prefix, generator) = match b {
                Body::Aggregate(a) => ("", &a.generator),
                Body::Impactor(ImpactorSpec {
                    projectile: Projectile::Aggregate { generator, .. },
                    ..
                }) => ("projectile.", generator),
                _ => continue,
            };
            check_generator(generator)
                .map_err(|(f, r)| self.err(format!("bodies[{k}].{prefix}generator.{f}"), r))?;
        }
        Ok(())
    }
}

fn scene_error(file: Option<&Path>, field: String, reason: String) -> SceneError {
    SceneError {
        file: file.map(Path::to_path_buf),
        position: None,
        field: Some(field),
        reason,
    }
}
