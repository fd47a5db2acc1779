//! Walls and obstacles of a scene: their specs as written. Their validation
//! and the start overlap check are the dimension's (`scene/dim/surfaces.rs`);
//! an impactor shot at a wall is placed by [`crate::impact::place_on_wall`].

use super::{Coords, Turn};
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

#[cfg(test)]
mod tests {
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
}
