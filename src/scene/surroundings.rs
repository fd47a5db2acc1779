//! Walls and obstacles of a scene: their specs as written and the placement
//! of an impactor shot at a wall (2D). Their validation and the start
//! overlap check are the dimension's (`scene/dim/surfaces.rs`).

use super::{Coords, Turn};
use crate::impact::{Aim, ImpactParameter, Placement, DEFAULT_GAP_FRACTION};
use crate::world::GrainInit;
use serde::{Deserialize, Serialize};

/// A fixed half-plane (half-space in 3D; cgs): the side `normal` points to
/// is free, the wall is behind it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    pub material: String,
    /// A point of the wall's surface (cm).
    pub point: Coords,
    /// Normal pointing out of the wall into the free side (need not be unit).
    pub normal: Coords,
}

fn yes() -> bool {
    true
}

fn is_true(b: &bool) -> bool {
    *b
}

/// A body that is not made of grains (cgs): a box, a ball or (2D) a line
/// strip.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObstacleSpec {
    pub material: String,
    pub shape: ObstacleShape,
    /// Position of the shape's origin (cm).
    #[serde(default, skip_serializing_if = "Coords::is_zero")]
    pub position: Coords,
    /// Rotation about `position` (rad, counter-clockwise in 2D; a rotation
    /// vector, axis times angle, in 3D).
    #[serde(default)]
    pub angle: Turn,
    /// Velocity (cm/s).
    #[serde(default, skip_serializing_if = "Coords::is_zero")]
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
    /// A disc (sphere in 3D) centred on the origin.
    Ball { radius: f64 },
    /// Segments joining consecutive points (open unless the last point
    /// repeats the first). 2D only.
    Polyline { points: Vec<Coords> },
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
    use crate::planar::scene::surfaces::penetration;
    use crate::world::{SurfaceInit, SurfaceShape};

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
