//! `coag run --threads N`: the same bytes for any thread count, with the
//! steps split among the threads (the threshold lowered so that a small
//! world is split, into chunks of a few contacts).

use crate::common::coag;

/// Two 3D BPCA clusters of 12 grains head-on at 300 m/s: contacts break,
/// are made and slip (the lanes of the 3D pair kernel); the relaxation
/// before it steps the same way.
const SCENE: &str = r#"(
    dimension: 3,
    bodies: [
        Aggregate((material: "ice", generator: Bpca(n: 12, sizes: Single(radius: 1e-5), seed: 1))),
        Impactor((
            projectile: Aggregate(
                material: "ice",
                generator: Bpca(n: 12, sizes: Single(radius: 1e-5), seed: 2),
            ),
            target: 0,
            speed: [30000.0],
            aim: CentreOfMass,
            tag: 1,
        )),
    ],
    run: (duration: 2e-8, snapshots: 0),
)"#;

/// The `--json` summary of `SCENE` in dimension `dim` with `threads`
/// threads, every step split among them if more than one.
fn summary(dim: u32, threads: &str) -> String {
    let dir = std::env::temp_dir().join(format!("coag-threads-{}-{dim}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("clusters.ron");
    let text = SCENE.replace("dimension: 3", &format!("dimension: {dim}"));
    std::fs::write(&scene, text).unwrap();
    let out = dir.join(format!("out-{threads}"));
    let (code, json, err) = coag(&[
        "run",
        scene.to_str().unwrap(),
        "--json",
        "--threads",
        threads,
        "--parallel-from",
        "1",
        "--output",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    json
}

/// The same bytes on 1 and 2 threads in dimension `dim`, with contacts
/// broken (the steps where one breaks add the evaluations in order).
fn same_bytes(dim: u32) {
    let one = summary(dim, "1");
    let two = summary(dim, "2");
    assert_eq!(one, two);
    let v: serde_json::Value = serde_json::from_str(one.trim()).unwrap();
    assert!(v["broken_contacts"].as_u64().unwrap() > 0, "{one}");
}

#[test]
fn two_threads_give_the_bytes_of_one_in_3d() {
    same_bytes(3);
}

#[test]
fn two_threads_give_the_bytes_of_one_in_2d() {
    same_bytes(2);
}
