use super::*;
use crate::contact::spatial::rotation_by_vector;
use crate::contact::tests::options;
use crate::contact::{FlatGeometry, FlatPointers, ModelOptions, SpatialFlatGeometry};
use crate::material::{ContactMaterial, Material};

/// Constant stiffnesses (no a/a0 factor), so that the stored energies give
/// the displacements: |u| = (2 U / k)^(1/2).
fn constant_k(slip: bool) -> ModelOptions {
    ModelOptions {
        rolling_contact_radius_factor: false,
        ..options(slip)
    }
}

fn ice(ri: f64, rj: f64) -> ContactMaterial {
    ContactMaterial::like(&Material::by_name("ice").unwrap(), ri, rj)
}

fn model3(ri: f64, rj: f64, o: &ModelOptions) -> PairModel {
    let c = ice(ri, rj);
    PairModel::new(&c, ri, rj, o).with_twisting(&c, true)
}

/// The displacements |xi|, |zeta_t|, |phi| from stored energies U = k u^2 / 2.
fn sizes(m: &PairModel, [er, es, et]: [f64; 3]) -> [f64; 3] {
    let kr = m.rolling.unwrap().stiffness * m.reduced_radius.powi(2);
    let ks = m.sliding.unwrap().stiffness;
    let kt = m.twisting.map_or(1.0, |t| t.stiffness);
    // U_r = k_r |xi|^2 / 2 with |xi| = R |u_i - u_j|: k_r R^2 |u_i - u_j|^2 / 2
    [
        (2.0 * er / kr).sqrt() * m.reduced_radius,
        (2.0 * es / ks).sqrt(),
        (2.0 * et / kt).sqrt(),
    ]
}

fn rates(g: &SlipGrowth) -> [f64; 3] {
    [g.rolling.rate, g.sliding.rate, g.twisting.rate]
}

fn close(a: f64, b: f64, scale: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * scale
}

/// The central differences, step 1e-13 s, of the displacements `at(t)`.
fn central<const N: usize>(at: impl Fn(f64) -> [f64; N]) -> [f64; N] {
    let h = 1e-13;
    let (ahead, back) = (at(h), at(-h));
    std::array::from_fn(|k| (ahead[k] - back[k]) / (2.0 * h))
}

/// Each rate against its central difference `fd`, to 1e-5 of it.
fn assert_rates<const N: usize>(what: &str, rates: [f64; N], fd: [f64; N]) {
    for k in 0..N {
        assert!(
            close(rates[k], fd[k], fd[k].abs(), 1e-5),
            "{what} rate {k}: {} {}",
            rates[k],
            fd[k]
        );
    }
}

/// Reach within the window as for touch and pull-off: a growing displacement
/// counts (at rate / critical) when size + rate window >= critical, not
/// one that falls short, recedes, or cannot slip.
#[test]
fn a_displacement_counts_only_within_reach_of_its_slip() {
    let g = |size, rate| Growth { size, rate };
    assert_eq!(g(0.5, 1.0).slip_rate(1.0, 0.4), 0.0);
    assert_eq!(g(0.5, 1.0).slip_rate(1.0, 0.5), 1.0);
    assert_eq!(g(0.9, 4.0).slip_rate(2.0, 1.0), 2.0);
    // at the limit after a slip and receding, or at rest
    assert_eq!(g(1.0, -3.0).slip_rate(1.0, 10.0), 0.0);
    assert_eq!(g(1.0, 0.0).slip_rate(1.0, 10.0), 0.0);
    assert_eq!(g(0.5, 1.0).slip_rate(f64::INFINITY, 1e9), 0.0);
    assert_eq!(g(0.5, 1.0).slip_rate(0.0, 1.0), 0.0);
    // a swing of amplitude A and frequency w: size A|sin|, rate A w cos,
    // reaches size + rate window <= A (1 + (w window)^2)^(1/2)
    let (amp, w, window) = (0.8, 1.0, 0.5);
    let reach = amp * (1.0f64 + (w * window) * (w * window)).sqrt();
    assert!(reach < 1.0);
    for k in 0..100 {
        let t = k as f64 * 0.0314;
        let s = Growth::scalar(amp * (w * t).sin(), amp * w * (w * t).cos());
        assert_eq!(s.slip_rate(1.0, window), 0.0, "t = {t}");
    }
}

/// The 3D rates are the time derivatives (central differences, step 1e-7
/// of the motion) of the displacements the stored energies give, for a
/// pose with all three channels strained, moving and spinning generally.
#[test]
fn spatial_rates_are_the_derivatives_of_the_stored_displacements() {
    let (ri, rj) = (1e-5, 1.5e-5);
    let m = model3(ri, rj, &constant_k(false));
    let d0 = ri + rj - 0.5 * m.jkr.equilibrium_overlap();
    let n0 = DVec3::new(1.0, 2.0, -0.5).normalize();
    let ptr = PairModel::make_spatial_pointers(n0, DQuat::IDENTITY, DQuat::IDENTITY);
    // strained: the grains turned away from the frames they bonded in
    let qi = rotation_by_vector(DVec3::new(2e-4, -1e-4, 3e-4));
    let qj = rotation_by_vector(DVec3::new(-1e-4, 3e-4, -2e-4));
    let rel = n0 * d0 + DVec3::new(3e-10, -2e-10, 1e-10);
    let vrel = DVec3::new(20.0, -35.0, 10.0);
    let (wi, wj) = (DVec3::new(3e5, -1e6, 2e5), DVec3::new(-7e5, 4e5, 9e5));
    let at = |t: f64| {
        let e = m.spatial_stored_energy(
            rel + vrel * t,
            rotation_by_vector(wi * t) * qi,
            rotation_by_vector(wj * t) * qj,
            Some(&ptr),
        );
        sizes(&m, [e.rolling, e.sliding, e.twisting])
    };
    let g = m.spatial_slip_growth(rel, vrel, [qi, qj], [wi, wj], &ptr);
    let now = at(0.0);
    let sz = [g.rolling.size, g.sliding.size, g.twisting.size];
    for k in 0..3 {
        assert!(
            close(sz[k], now[k], now[k], 1e-9),
            "size {k}: {} {}",
            sz[k],
            now[k]
        );
    }
    let fd = central(at);
    assert!(fd.iter().all(|d| d.abs() > 0.0), "{fd:?}");
    assert_rates("3D", rates(&g), fd);
}

/// The same in 2D, against [`PairModel::stored_energy`].
#[test]
fn planar_rates_are_the_derivatives_of_the_stored_displacements() {
    let (ri, rj) = (1e-5, 0.7e-5);
    let m = PairModel::new(&ice(ri, rj), ri, rj, &constant_k(false));
    let d0 = ri + rj - 0.5 * m.jkr.equilibrium_overlap();
    let n0 = [0.6, 0.8];
    let ptr = PairModel::make_pointers(n0, [1.0, 0.0], [1.0, 0.0]);
    let rot = |a: f64| [a.cos(), a.sin()];
    let (ai, aj) = (3e-4, -2e-4);
    let rel = [n0[0] * d0 - 2e-10, n0[1] * d0 + 1e-10];
    let (vrel, wi, wj) = ([15.0, -40.0], 6e5, -9e5);
    let at = |t: f64| {
        let (_, er, es) = m.stored_energy(
            [rel[0] + vrel[0] * t, rel[1] + vrel[1] * t],
            rot(ai + wi * t),
            rot(aj + wj * t),
            Some(&ptr),
        );
        let s = sizes(
            &PairModel {
                twisting: None,
                ..m
            },
            [er, es, 0.0],
        );
        [s[0], s[1]]
    };
    let g = m.planar_slip_growth(rel, vrel, [rot(ai), rot(aj)], [wi, wj], &ptr);
    let now = at(0.0);
    for (k, size) in [g.rolling.size, g.sliding.size].into_iter().enumerate() {
        assert!(
            close(size, now[k], now[k], 1e-9),
            "size {k}: {size} {}",
            now[k]
        );
    }
    assert_rates("2D", [g.rolling.rate, g.sliding.rate], central(at));
}

/// On a moving, spinning flat (2D and 3D): the rates against the
/// displacements the flat stored energies give as grain and surface move.
#[test]
fn flat_rates_are_the_derivatives_of_the_stored_displacements() {
    let r = 1e-5;
    let m = PairModel::flat(&ice(r, r), r, &constant_k(false));
    // 2D: a half-space whose free side is +y in its frame, at angle phi
    let geo2 = |x: [f64; 2], thi: f64, xw: [f64; 2], phi: f64| {
        let mw = [-phi.sin(), phi.cos()];
        FlatGeometry {
            normal: [-mw[0], -mw[1]],
            distance: mw[0] * (x[0] - xw[0]) + mw[1] * (x[1] - xw[1]),
            centre: x,
            rot_i: [thi.cos(), thi.sin()],
            origin: xw,
            rot_j: [phi.cos(), phi.sin()],
            normal_speed: 0.0,
        }
    };
    let x0 = [1e-6, r - 0.5 * m.jkr.equilibrium_overlap()];
    let ptr = FlatPointers::new(&geo2(x0, 0.0, [0.0, 0.0], 0.0));
    let (vi, wi, vs, ws) = ([30.0, -5.0], 4e5, [-10.0, 2.0], 2e4);
    let (x1, th1, xw1, ph1) = ([x0[0] + 2e-10, x0[1] - 1e-10], 2e-4, [1e-10, 0.0], 1e-5);
    let at = |t: f64| {
        let g = geo2(
            [x1[0] + vi[0] * t, x1[1] + vi[1] * t],
            th1 + wi * t,
            [xw1[0] + vs[0] * t, xw1[1] + vs[1] * t],
            ph1 + ws * t,
        );
        let (_, er, es) = m.flat_stored_energy(&g, Some(&ptr));
        let s = sizes(&m, [er, es, 0.0]);
        [s[0], s[1]]
    };
    let g = geo2(x1, th1, xw1, ph1);
    // the surface's velocity at the anchor
    let a = crate::contact::rotate(ptr.anchor, g.rot_j);
    let va = [vs[0] - ws * a[1], vs[1] + ws * a[0]];
    let gr = m.flat_slip_growth(&g, &ptr, [vi, va], [wi, ws]);
    assert_rates("2D", [gr.rolling.rate, gr.sliding.rate], central(at));

    // 3D: a half-space with free side +z in its frame, the surface turned
    let m = PairModel::flat(&ice(r, r), r, &constant_k(false)).with_twisting(&ice(r, r), true);
    let geo3 = |x: DVec3, qi: DQuat, xw: DVec3, qs: DQuat| {
        let mw = qs * DVec3::Z;
        SpatialFlatGeometry {
            normal: -mw,
            distance: mw.dot(x - xw),
            centre: x,
            rot_i: qi,
            origin: xw,
            rot_j: qs,
            normal_speed: 0.0,
        }
    };
    let x0 = DVec3::new(1e-6, -2e-6, r - 0.5 * m.jkr.equilibrium_overlap());
    let ptr = crate::contact::SpatialFlatPointers::spatial(&geo3(
        x0,
        DQuat::IDENTITY,
        DVec3::ZERO,
        DQuat::IDENTITY,
    ));
    let (vi, wi) = (DVec3::new(30.0, -5.0, 8.0), DVec3::new(4e5, -2e5, 6e5));
    let (vs, ws) = (DVec3::new(-10.0, 2.0, 1.0), DVec3::new(2e4, 1e4, -3e4));
    let (x1, qi1) = (
        x0 + DVec3::new(2e-10, -1e-10, 1e-10),
        rotation_by_vector(DVec3::new(2e-4, 1e-4, -3e-4)),
    );
    let (xw1, qs1) = (
        DVec3::new(1e-10, 0.0, 0.0),
        rotation_by_vector(DVec3::new(1e-5, -2e-5, 1e-5)),
    );
    let at = |t: f64| {
        let g = geo3(
            x1 + vi * t,
            rotation_by_vector(wi * t) * qi1,
            xw1 + vs * t,
            rotation_by_vector(ws * t) * qs1,
        );
        let e = m.flat_spatial_stored_energy(&g, Some(&ptr));
        sizes(&m, [e.rolling, e.sliding, e.twisting])
    };
    let g = geo3(x1, qi1, xw1, qs1);
    let anchor = g.origin + g.rot_j * ptr.anchor;
    let va = vs + ws.cross(anchor - xw1);
    let gr = m.flat_spatial_slip_growth(&g, &ptr, [vi, va], [wi, ws]);
    let fd = central(at);
    assert!(fd.iter().all(|d| d.abs() > 0.0), "{fd:?}");
    assert_rates("3D", rates(&gr), fd);
}

/// The critical displacements are where the 3D kernel slips: each channel
/// strained alone (pure rolling, pure sliding, pure twist of equal grains
/// at a = a0) to 0.98 of its critical value does not slip, to 1.02 does.
#[test]
fn the_critical_displacements_are_the_kernels_slip_limits() {
    let r = 1e-5;
    let m = model3(r, r, &options(true));
    let d = 2.0 * r - m.jkr.equilibrium_overlap();
    let n = DVec3::X;
    let rel = n * d;
    let ptr0 = PairModel::make_spatial_pointers(n, DQuat::IDENTITY, DQuat::IDENTITY);
    let eval = |qi: DQuat, qj: DQuat| {
        let mut p = ptr0;
        m.evaluate_spatial(rel, DVec3::ZERO, qi, qj, Some(&mut p), 1.0, 0.0)
            .unwrap()
    };
    let o = eval(DQuat::IDENTITY, DQuat::IDENTITY);
    let crit = m.critical_displacements(o.radius_root, o.normal_force);
    assert!(crit.iter().all(|c| c.is_finite() && *c > 0.0), "{crit:?}");
    assert_eq!(crit[0], crate::contact::tests::XI_CRIT);
    for f in [0.98, 1.02] {
        // rolling: i and j turned oppositely about z, |xi| = 2 R sin(theta)
        // (R reduced = r / 2), zeta_t = 0
        let th = (f * crit[0] / r).asin();
        let o = eval(DQuat::from_rotation_z(th), DQuat::from_rotation_z(-th));
        assert_eq!(o.rolling_dissipated > 0.0, f > 1.0, "rolling at {f}");
        // sliding: both turned alike, |zeta_t| = 2 r sin(theta), xi = 0
        let th = (f * crit[1] / (2.0 * r)).asin();
        let q = DQuat::from_rotation_z(th);
        let o = eval(q, q);
        assert_eq!(o.sliding_dissipated > 0.0, f > 1.0, "sliding at {f}");
        assert_eq!(o.rolling_dissipated, 0.0);
        // twisting: j turned about n
        let o = eval(DQuat::IDENTITY, DQuat::from_rotation_x(f * crit[2]));
        assert_eq!(o.twisting_dissipated > 0.0, f > 1.0, "twisting at {f}");
    }
}
