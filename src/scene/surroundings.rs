//! Walls and obstacles of a scene: their specs as written, their validation,
//! the start overlap check against the grains, and the placement of an
//! impactor shot at a wall.

use super::checks::{finite, finite2, positive};
use super::{Coords, Turn};
use crate::impact::{Aim, ImpactParameter, Placement, DEFAULT_GAP_FRACTION};
use crate::world::{GrainInit, SurfaceInit, SurfaceShape};
use rapier2d_f64::parry::math::{Pose2, Vector};
use rapier2d_f64::parry::query::PointQuery;
use rapier2d_f64::parry::shape::{Cuboid, Polyline};
use serde::{Deserialize, Serialize};

/// A fixed half-plane (cgs): the side `normal` points to is free, the wall
/// is behind it. 2D only: its vectors parse in either length so that a 3D
/// scene fails with "walls are 2D only" ([`super::check_dimension`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    pub material: String,
    /// A point of the wall's surface (cm).
    pub point: Coords,
    /// Normal pointing out of the wall into the free side (need not be unit).
    pub normal: Coords,
}

/// The default position and velocity of an obstacle: (0, 0).
fn origin() -> Coords {
    Coords::Xy(0.0, 0.0)
}

fn yes() -> bool {
    true
}

fn is_true(b: &bool) -> bool {
    *b
}

/// A body that is not made of grains (cgs): a box or a line strip. 2D
/// only, its vectors and turns parsed in either dimension as [`WallSpec`]'s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    pub material: String,
    pub shape: ObstacleShape,
    /// Position of the shape's origin (cm).
    #[serde(default = "origin")]
    pub position: Coords,
    /// Rotation about `position` (rad, counter-clockwise).
    #[serde(default)]
    pub angle: Turn,
    /// Velocity (cm/s).
    #[serde(default = "origin")]
    pub velocity: Coords,
    /// Spin (rad/s).
    #[serde(default)]
    pub spin: Turn,
    /// Fixed (default): moves at its given velocity and is not pushed.
    /// `false`: dynamic, its mass from the material density.
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub fixed: bool,
}

/// The shape of an obstacle, in its own frame (cm).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ObstacleShape {
    /// A box centred on the origin.
    Cuboid { half_extents: Coords },
    /// Segments joining consecutive points (open unless the last point
    /// repeats the first).
    Polyline { points: Vec<Coords> },
}

/// The plane vector of coordinates checked to be 2D.
fn v2(p: Coords) -> [f64; 2] {
    p.to()
}

/// The components of coordinates checked to be 2D.
fn xy(p: Coords) -> (f64, f64) {
    let [x, y] = v2(p);
    (x, y)
}

/// A wall as a surface of the world, its fields checked (`field(name)`
/// names them in errors).
pub(crate) fn wall(
    material: u32,
    w: &WallSpec,
    field: &dyn Fn(&str) -> String,
) -> Result<SurfaceInit, (String, String)> {
    finite2(xy(w.point)).map_err(|r| (field("point"), r))?;
    nonzero(xy(w.normal)).map_err(|r| (field("normal"), r))?;
    Ok(SurfaceInit::fixed(
        material,
        SurfaceShape::HalfSpace {
            normal: v2(w.normal),
        },
        v2(w.point),
    ))
}

/// An obstacle as a surface of the world, its fields checked.
pub(crate) fn obstacle(
    material: u32,
    o: &ObstacleSpec,
    field: &dyn Fn(&str) -> String,
) -> Result<SurfaceInit, (String, String)> {
    let shape = match &o.shape {
        ObstacleShape::Cuboid { half_extents: h } => {
            let [hx, hy] = v2(*h);
            positive(hx)
                .and(positive(hy))
                .map_err(|r| (field("shape.half_extents"), r))?;
            SurfaceShape::Cuboid {
                half_extents: v2(*h),
            }
        }
        ObstacleShape::Polyline { points } => {
            if points.len() < 2 {
                return Err((
                    field("shape.points"),
                    format!("a polyline needs at least 2 points, got {}", points.len()),
                ));
            }
            for (i, p) in points.iter().enumerate() {
                finite2(xy(*p)).map_err(|r| (field(&format!("shape.points[{i}]")), r))?;
                if i > 0 && points[i - 1] == *p {
                    return Err((
                        field(&format!("shape.points[{i}]")),
                        format!("repeats points[{}]: a segment of zero length", i - 1),
                    ));
                }
            }
            if !o.fixed {
                return Err((
                    field("fixed"),
                    "a polyline has no area, so no mass: a dynamic obstacle must be a Cuboid"
                        .into(),
                ));
            }
            SurfaceShape::Polyline {
                points: points.iter().copied().map(v2).collect(),
            }
        }
    };
    finite2(xy(o.position)).map_err(|r| (field("position"), r))?;
    finite(o.angle.angle()).map_err(|r| (field("angle"), r))?;
    finite2(xy(o.velocity)).map_err(|r| (field("velocity"), r))?;
    finite(o.spin.angle()).map_err(|r| (field("spin"), r))?;
    Ok(SurfaceInit {
        material,
        shape,
        position: v2(o.position),
        angle: o.angle.angle(),
        velocity: v2(o.velocity),
        spin: o.spin.angle(),
        fixed: o.fixed,
    })
}

/// The field of a surface's body that a start overlap is reported on.
pub(crate) fn placement_field(s: &SurfaceInit) -> &'static str {
    match s.shape {
        SurfaceShape::HalfSpace { .. } => "point",
        _ => "position",
    }
}

/// Depth (cm) by which the disk at `centre` of radius `r` reaches into the
/// surface: r minus the distance of the centre from the surface (plus that
/// distance for a centre inside a cuboid). Negative: apart.
pub(crate) fn penetration(s: &SurfaceInit, centre: [f64; 2], r: f64) -> f64 {
    let pose = Pose2::new(Vector::new(s.position[0], s.position[1]), s.angle);
    let pt = Vector::new(centre[0], centre[1]);
    match &s.shape {
        SurfaceShape::HalfSpace { normal } => {
            let n = Vector::new(normal[0], normal[1]).normalize();
            r - n.dot(pt - pose.translation)
        }
        SurfaceShape::Cuboid { half_extents } => {
            let shape = Cuboid::new(Vector::new(half_extents[0], half_extents[1]));
            let proj = shape.project_point(&pose, pt, false);
            let d = (proj.point - pt).length();
            if proj.is_inside {
                r + d
            } else {
                r - d
            }
        }
        SurfaceShape::Ball { radius } => r - ((pt - pose.translation).length() - radius),
        SurfaceShape::Polyline { points } => {
            let shape = Polyline::new(
                points.iter().map(|p| Vector::new(p[0], p[1])).collect(),
                None,
            );
            let proj = shape.project_point(&pose, pt, false);
            r - (proj.point - pt).length()
        }
    }
}

fn nonzero(v: (f64, f64)) -> Result<(), String> {
    if v.0.is_finite() && v.1.is_finite() && (v.0 != 0.0 || v.1 != 0.0) {
        Ok(())
    } else {
        Err(format!(
            "must be a finite non-zero vector, got ({}, {})",
            v.0, v.1
        ))
    }
}

/// A grain reaching into a surface at the start is an error (grains may
/// touch a surface, their contact made at zero overlap, as the world
/// requires): `(surface, grain, reason)`.
pub(crate) fn check_surface_overlaps(
    surfaces: &[SurfaceInit],
    grains: &[GrainInit],
) -> Result<(), (usize, usize, String)> {
    for (s, surface) in surfaces.iter().enumerate() {
        for (g, grain) in grains.iter().enumerate() {
            let depth = penetration(surface, grain.position, grain.radius);
            if depth > 0.0 {
                return Err((
                    s,
                    g,
                    format!("by {depth:.4e} cm (grains may touch a wall or obstacle at the start, not reach into it)"),
                ));
            }
        }
    }
    Ok(())
}

/// Where an impactor (grains about its centre of mass) starts to hit the
/// wall through `point` with normal `normal`: coming from `from_direction`,
/// its centre of mass on the line through `point` shifted by the impact
/// parameter b across the motion, `gap` of travel before its first grain
/// touches (default [`DEFAULT_GAP_FRACTION`] of that grain's radius).
/// Errors `(field, reason)`.
pub(crate) fn place_on_wall(
    grains: &[GrainInit],
    point: [f64; 2],
    normal: [f64; 2],
    from_direction: f64,
    aim: Aim,
    impact_parameter: ImpactParameter,
    gap: Option<f64>,
) -> Result<Placement, (&'static str, String)> {
    let b = match impact_parameter {
        ImpactParameter::Fixed(b) => b,
        ImpactParameter::Random { .. } => {
            return Err((
                "impact_parameter",
                "a wall is the same all along: give a Fixed impact parameter".into(),
            ))
        }
    };
    if aim != Aim::default() {
        return Err((
            "aim",
            "a wall has no grains to aim at: leave `aim` out".into(),
        ));
    }
    let len = normal[0].hypot(normal[1]);
    let n = [normal[0] / len, normal[1] / len];
    let (s, c) = from_direction.sin_cos();
    let u = [c, s];
    let cos_incidence = n[0] * u[0] + n[1] * u[1];
    if cos_incidence <= 0.0 {
        return Err((
            "from_direction",
            format!(
                "the impactor would come from behind the wall: from_direction {from_direction} rad makes an angle of {:.1} degrees with the wall's normal (less than 90 needed)",
                cos_incidence.clamp(-1.0, 1.0).acos().to_degrees()
            ),
        ));
    }
    // centre of mass at P + b w + L u (w across the motion); grain i touches
    // after travelling s_i = L + (b n.w - r_i + n.x_i) / (n.u)
    let (first, reach) = grains
        .iter()
        .enumerate()
        .map(|(i, g)| {
            (
                i,
                (g.radius - (n[0] * g.position[0] + n[1] * g.position[1])) / cos_incidence,
            )
        })
        .fold((0, f64::NEG_INFINITY), |a, x| if x.1 > a.1 { x } else { a });
    let gap = gap.unwrap_or(DEFAULT_GAP_FRACTION * grains[first].radius);
    let across = [-u[1], u[0]];
    let l = gap + reach - b * (n[0] * across[0] + n[1] * across[1]) / cos_incidence;
    Ok(Placement {
        offset: [
            point[0] + b * across[0] + l * u[0],
            point[1] + b * across[1] + l * u[1],
        ],
        impact_parameter: b,
        aim_point: point,
        first_touch: (first, 0),
        gap,
        from: u,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn surface(shape: SurfaceShape, position: [f64; 2], angle: f64) -> SurfaceInit {
        SurfaceInit {
            material: 0,
            shape,
            position,
            angle,
            velocity: [0.0; 2],
            spin: 0.0,
            fixed: true,
        }
    }

    #[test]
    fn penetration_of_a_disk_into_each_shape() {
        // a floor through (1, 2) facing +y (normal not unit)
        let floor = surface(
            SurfaceShape::HalfSpace { normal: [0.0, 3.0] },
            [1.0, 2.0],
            0.0,
        );
        assert!((penetration(&floor, [7.0, 2.5], 1.0) - 0.5).abs() < 1e-15);
        assert!((penetration(&floor, [-7.0, 4.0], 1.0) + 1.0).abs() < 1e-15);
        // a tilted wall: normal (1, 1)/sqrt 2 through the origin
        let tilted = surface(
            SurfaceShape::HalfSpace { normal: [1.0, 1.0] },
            [0.0, 0.0],
            0.0,
        );
        assert!((penetration(&tilted, [1.0, 1.0], 2.0) - (2.0 - 2f64.sqrt())).abs() < 1e-15);
        // a 2 x 1 box (half extents) at (10, 0) turned by 90 degrees: its
        // faces are at x = 10 +- 1 and y = +- 2
        let q = std::f64::consts::FRAC_PI_2;
        let boxed = surface(
            SurfaceShape::Cuboid {
                half_extents: [2.0, 1.0],
            },
            [10.0, 0.0],
            q,
        );
        assert!((penetration(&boxed, [12.0, 0.0], 1.5) - 0.5).abs() < 1e-12);
        assert!((penetration(&boxed, [10.0, 2.5], 1.0) - 0.5).abs() < 1e-12);
        // centre inside, 0.25 from the face x = 11
        assert!((penetration(&boxed, [10.75, 0.0], 1.0) - 1.25).abs() < 1e-12);
        // off a corner (11, 2): distance sqrt(2) * 0.5
        let d = 0.5 * 2f64.sqrt();
        assert!((penetration(&boxed, [11.5, 2.5], 1.0) - (1.0 - d)).abs() < 1e-12);
        // a polyline: an L from (0, 0) to (4, 0) to (4, 4), shifted by (1, 1)
        let l = surface(
            SurfaceShape::Polyline {
                points: vec![[0.0, 0.0], [4.0, 0.0], [4.0, 4.0]],
            },
            [1.0, 1.0],
            0.0,
        );
        assert!((penetration(&l, [3.0, 1.5], 1.0) - 0.5).abs() < 1e-12);
        assert!((penetration(&l, [4.0, 3.0], 1.0) - 0.0).abs() < 1e-12);
        assert!((penetration(&l, [-1.0, 1.0], 1.0) + 1.0).abs() < 1e-12);
    }

    fn grain(x: f64, y: f64, r: f64) -> GrainInit {
        GrainInit {
            material: 0,
            radius: r,
            position: [x, y],
            velocity: [0.0; 2],
            spin: 0.0,
            tag: 1,
        }
    }

    #[test]
    fn an_impactor_placed_on_a_wall_touches_after_the_gap() {
        // a floor through (3, -1) facing +y; a two-grain impactor about its centre
        let grains = [grain(-1.0, 0.0, 1.0), grain(1.0, -0.4, 0.5)];
        let (point, normal) = ([3.0, -1.0], [0.0, 2.0]);
        for (phi, b) in [(std::f64::consts::FRAC_PI_2, 0.0), (1.2, 0.3), (2.5, -1.0)] {
            let p = place_on_wall(
                &grains,
                point,
                normal,
                phi,
                Aim::default(),
                ImpactParameter::Fixed(b),
                Some(0.01),
            )
            .unwrap();
            let u = [phi.cos(), phi.sin()];
            // after travelling the gap along -u, the lowest grain bottom is on the floor
            let lowest = grains
                .iter()
                .map(|g| p.offset[1] - 0.01 * u[1] + g.position[1] - g.radius)
                .fold(f64::INFINITY, f64::min);
            assert!((lowest - point[1]).abs() < 1e-12, "{phi}: {lowest}");
            assert_eq!(p.first_touch.0, 0, "the big grain reaches lowest");
            // the centre-of-mass line passes b across the motion from `point`
            let d = [p.offset[0] - point[0], p.offset[1] - point[1]];
            assert!(((-u[1] * d[0] + u[0] * d[1]) - b).abs() < 1e-12);
        }
        let gap = place_on_wall(
            &grains[1..],
            point,
            normal,
            1.0,
            Aim::default(),
            ImpactParameter::Fixed(0.0),
            None,
        )
        .unwrap()
        .gap;
        assert_eq!(gap, DEFAULT_GAP_FRACTION * 0.5);
        let behind = place_on_wall(
            &grains,
            point,
            normal,
            -0.1,
            Aim::default(),
            ImpactParameter::Fixed(0.0),
            None,
        );
        assert_eq!(behind.unwrap_err().0, "from_direction");
    }
}
