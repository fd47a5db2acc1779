//! `coag check SCENE.ron`: validates a scene (parsing, every field, the
//! aggregates generated and relaxed, the impactors placed, the simulation of
//! every sweep entry built) without running it, and describes it. Writes
//! nothing.

use super::CliResult;
use coag::scene::{Body, Coords, ObstacleShape, Scene};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Scene file (RON).
    pub scene: PathBuf,
}

pub fn run(args: Args) -> CliResult {
    let path = args.scene.as_path();
    let scene = Scene::load(path)?;
    if scene.dimension == 3 {
        super::spatial::check_cmd::check_scene(&scene, path)
    } else {
        super::planar::check_cmd::check_scene(&scene, path)
    }
}

/// One line for a wall or an obstacle (`None` for bodies of grains).
pub(super) fn describe_surface(body: &Body) -> Option<String> {
    // whole numbers as they are (0, 1, -981), others in exponent form (1e-5)
    let num = |x: f64| {
        if x.fract() == 0.0 && x.abs() < 1e6 {
            format!("{x}")
        } else {
            format!("{x:e}")
        }
    };
    let p = |v: Coords| match v.components()[..] {
        [x, y, z] => format!("({}, {}, {})", num(x), num(y), num(z)),
        _ => {
            let [x, y]: [f64; 2] = v.to();
            format!("({}, {})", num(x), num(y))
        }
    };
    match body {
        Body::Wall(w) => Some(format!(
            "wall: {}, through {} cm, normal {} (free side), fixed",
            w.material,
            p(w.point),
            p(w.normal)
        )),
        Body::Obstacle(o) => {
            let shape = match &o.shape {
                ObstacleShape::Cuboid { half_extents } => {
                    format!("cuboid, half extents {} cm", p(*half_extents))
                }
                ObstacleShape::Ball { radius } => format!("ball, radius {} cm", num(*radius)),
                ObstacleShape::Polyline { points } => {
                    format!("polyline of {} points", points.len())
                }
            };
            let motion = if o.velocity != (0.0, 0.0) || o.spin != 0.0 {
                format!(
                    ", velocity {} cm/s, spin {} rad/s",
                    p(o.velocity),
                    match o.spin {
                        coag::scene::Turn::Xyz(..) => o.spin.to_string(),
                        _ => num(o.spin.angle()),
                    }
                )
            } else {
                String::new()
            };
            Some(format!(
                "obstacle: {}, {shape}, at {} cm, angle {} rad, {}{motion}",
                o.material,
                p(o.position),
                o.angle,
                if o.fixed { "fixed" } else { "dynamic" }
            ))
        }
        _ => None,
    }
}
