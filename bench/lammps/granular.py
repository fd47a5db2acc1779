#!/usr/bin/env python3
"""Serial LAMMPS (pair style granular) on coag's aggregates: the LAMMPS side
of coag's benchmark against LAMMPS (issue 12, item 8; docs/lammps.md).

  granular.py bench --xyz FILE            time LAMMPS on an aggregate coag wrote
  granular.py bench --generate 1000       ... on the stand-in 3D BPCA cluster
  granular.py bench --xyz FILE --dimension 2   ... on a 2D aggregate (z = 0; twisting none)
  granular.py generate 1000 --out F.xyz   write the stand-in as extended XYZ
  granular.py critical                    critical sticking velocity of a pair
  granular.py springs                     LAMMPS's springs of one bonded pair

Everything is cgs. The contact law: jkr (no damping) + tangential mindlin +
rolling sds + twisting marshall, with coefficients that match coag's model at
the equilibrium contact (params.lammps_coefficients); the step is coag's
automatic step unless --dt is given. One process, one thread.
"""

import argparse
import json
import os
import sys
import time

import numpy as np

os.environ.setdefault("OMP_NUM_THREADS", "1")

import aggregate  # noqa: E402
import params  # noqa: E402
from system import classes_of, count_contacts, energies, new_lammps, reset_peak_rss, rss_kib, setup, state, v_rel_max  # noqa: E402


def materials_options(q):
    """--materials FILE.json and --material-def NAME,key=value,... (params.py)."""
    q.add_argument("--materials", action="append", default=[], metavar="FILE",
                   help="JSON file of custom materials with coag's field names "
                        "(bench/lammps/wada_ice.json); repeatable")
    q.add_argument("--material-def", action="append", default=[], metavar="SPEC",
                   help="a custom material NAME,key=value,... e.g. "
                        "'wada_ice,gamma=100,E=7e10,nu=0.25,rho=1' (G = E/(2(1+nu)) unless given)")


def load_custom_materials(args):
    try:
        for path in getattr(args, "materials", []):
            params.load_materials(path)
        for spec in getattr(args, "material_def", []):
            params.parse_material_def(spec)
    except (OSError, ValueError) as e:
        sys.exit(f"{args.cmd}: {e}")


def grow(args, n):
    """The stand-in aggregate of the command line's options."""
    mat = params.material(args.material)
    c = params.Contact.of(mat, args.radius, mat, args.radius)
    return aggregate.stand_in(n, mat.name, args.radius, c.delta0, args.seed, args.scene, args.speed)


def cmd_generate(args):
    try:
        grains = grow(args, args.n)
    except ValueError as e:
        sys.exit(f"generate: {e}")
    aggregate.write_xyz(args.out, grains, f"seed={args.seed} scene={args.scene}")
    print(f"{args.out}: {len(grains)} grains (stand-in BPCA, {args.scene}, seed {args.seed})")


def cmd_bench(args):
    if (args.xyz is None) == (args.generate is None):
        sys.exit("bench: give exactly one of --xyz FILE or --generate N")
    if args.xyz:
        try:
            grains = aggregate.read_xyz(args.xyz)
        except (OSError, ValueError) as e:
            sys.exit(f"bench: {e}")
        for s in sorted(set(grains.species)):
            try:
                params.material(s)
            except ValueError as e:
                sys.exit(f"bench: {args.xyz}: field 'material' (or 'species'): {e}")
        source = args.xyz
    else:
        if args.dimension == 2:
            sys.exit("bench: --dimension 2 needs --xyz FILE (the stand-in generator is 3D)")
        t0 = time.perf_counter()
        try:
            grains = grow(args, args.generate)
        except ValueError as e:
            sys.exit(f"bench: {e}")
        source = (f"stand-in BPCA ({args.scene}, N = {args.generate}, seed {args.seed}, "
                  f"{time.perf_counter() - t0:.1f} s to grow)")
        if args.write_xyz:
            aggregate.write_xyz(args.write_xyz, grains, f"seed={args.seed} scene={args.scene}")
    n = len(grains)
    twisting = args.twisting or ("marshall" if args.dimension == 3 else "none")
    _, classes = classes_of(grains)
    auto, t_min, limit = params.coag_step(classes, v_rel_max(grains))
    dt = args.dt if args.dt else auto
    skin = args.skin * grains.radius.min()

    rss_before = rss_kib("VmRSS")
    lmp = new_lammps()
    rss_lib = rss_kib("VmRSS")
    try:
        cmds = setup(lmp, grains, dt, args.xi_crit, twisting, skin, args.dimension)
    except ValueError as e:
        sys.exit(f"bench: {source}: {e}")
    lmp.command("run 0")  # builds neighbour lists and contact histories
    contacts = count_contacts(lmp)
    energies_start = energies(lmp)
    x_start = state(lmp, n)[0]
    if args.warmup:
        lmp.command(f"run {args.warmup}")
    peak_reset = reset_peak_rss()
    t0, c0 = time.perf_counter(), time.process_time()
    lmp.command(f"run {args.steps}")
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    peak = rss_kib("VmHWM")
    contacts_end = count_contacts(lmp)
    energies_end = energies(lmp)
    x_end, v_end, w_end = state(lmp, n)
    lmp.close()
    moved = np.linalg.norm(x_end - x_start, axis=1)
    if args.write_final:
        final = aggregate.Grains(grains.species, x_end, grains.radius, v_end, w_end, grains.tag, grains.body)
        aggregate.write_xyz(args.write_final, final, f"steps={args.warmup + args.steps}")

    # CPU time of this (one-thread) process: on a shared machine the wall
    # time also counts the time other processes held the core
    per_step = cpu / args.steps
    out = {
        "source": source,
        "lammps": "2025.7.22 (PyPI wheel), serial, OMP_NUM_THREADS=" + os.environ["OMP_NUM_THREADS"],
        "dimension": args.dimension,
        "twisting": twisting,
        "grains": n,
        "contacts_start": contacts,
        "contacts_end": contacts_end,
        "kinetic_erg_start_end": [energies_start[0], energies_end[0]],
        "rotational_erg_start_end": [energies_start[1], energies_end[1]],
        # over the warm-up and timed steps, from the start
        "displacement_rms_cm": float(np.sqrt(np.mean(moved**2))),
        "displacement_max_cm": float(moved.max()),
        "time_step_s": dt,
        "coag_automatic_step_s": auto,
        "coag_step_limit": limit,
        "shortest_period_s": t_min,
        "steps": args.steps,
        "wall_s": wall,
        "cpu_s": cpu,
        "cpu_share": cpu / wall,
        "s_per_step": per_step,
        "wall_s_per_step": wall / args.steps,
        "ns_per_grain_step": per_step / n * 1e9,
        "grain_steps_per_s": n / per_step,
        "rss_before_lammps_kib": rss_before,
        "rss_after_lammps_loaded_kib": rss_lib,
        "peak_rss_kib": peak,
        "peak_rss_measured_over": "timed run" if peak_reset else "whole process",
        "bytes_per_grain": (peak - rss_lib) * 1024.0 / n,
        "commands": cmds,
    }
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        print(f"LAMMPS {out['lammps']}: {source}")
        print(f"  {n} grains, {contacts} contacts at the start, {contacts_end} at the end")
        print(f"  {args.dimension}D, twisting {twisting}")
        print(f"  kinetic energy {energies_start[0]:.3e} -> {energies_end[0]:.3e} erg, "
              f"rotational {energies_start[1]:.3e} -> {energies_end[1]:.3e} erg")
        print(f"  displacement after {args.warmup + args.steps} steps: rms {out['displacement_rms_cm']:.3e} cm, "
              f"max {out['displacement_max_cm']:.3e} cm")
        print(f"  step {dt:.4e} s (coag's automatic step {auto:.4e} s, {limit} limit; "
              f"T_min {t_min:.4e} s)")
        print(f"  {args.steps} steps in {cpu:.3f} s CPU ({wall:.3f} s wall, {100 * cpu / wall:.0f} % of a core): "
              f"{per_step:.4e} s/step, "
              f"{out['ns_per_grain_step']:.1f} ns per grain-step "
              f"({out['grain_steps_per_s'] / 1e6:.2f} M grain-steps/s)")
        print(f"  peak RSS {peak / 1024:.1f} MiB, {(peak - rss_lib) / 1024:.1f} MiB above the loaded "
              f"library: {out['bytes_per_grain']:.0f} bytes per grain")
        for c in cmds:
            if c.startswith("pair_coeff") or c.startswith("pair_style"):
                print("  " + c)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)

    def common(q):
        q.add_argument("--xi-crit", type=float, default=params.DEFAULT_XI_CRIT,
                       help="critical rolling displacement (cm), default 1e-8")
        q.add_argument("--twisting", default="marshall", choices=["marshall", "sds", "none"],
                       help="LAMMPS twisting model (sds: coag's spring and M_crit); "
                            "bench --dimension 2: none (the default there, and the only one allowed)")
        materials_options(q)

    def stand_in(q):
        q.add_argument("--scene", default="relax", choices=["relax", "collide"])
        q.add_argument("--speed", type=float, default=100.0, help="collide: relative speed (cm/s)")
        q.add_argument("--seed", type=int, default=1)
        q.add_argument("--material", default="ice")
        q.add_argument("--radius", type=float, default=1e-5, help="grain radius (cm)")

    g = sub.add_parser("generate", help="write the stand-in BPCA of N grains as extended XYZ")
    g.add_argument("n", type=int, metavar="N")
    g.add_argument("--out", required=True, help="XYZ file to write")
    stand_in(g)
    g.set_defaults(func=cmd_generate)

    b = sub.add_parser("bench", help="time LAMMPS on an aggregate")
    b.add_argument("--xyz", help="extended XYZ file written by coag (first frame)")
    b.add_argument("--generate", type=int, metavar="N", help="grow the stand-in BPCA of N grains")
    stand_in(b)
    b.add_argument("--write-xyz", help="write the stand-in aggregate to this XYZ file")
    b.add_argument("--steps", type=int, default=300)
    b.add_argument("--warmup", type=int, default=10)
    b.add_argument("--dt", type=float, help="time step (s); default coag's automatic step")
    b.add_argument("--skin", type=float, default=0.1, help="neighbour skin in smallest radii")
    b.add_argument("--dimension", type=int, default=3, choices=[2, 3],
                   help="2: dimension 2, z periodic, fix enforce2d, twisting none; "
                        "the grains are spheres (sphere mass and inertia) with z = 0")
    b.add_argument("--write-final", metavar="FILE",
                   help="write the final centres and velocities as extended XYZ (coag's format)")
    b.add_argument("--json", action="store_true")
    common(b)
    b.set_defaults(func=cmd_bench, twisting=None)  # marshall in 3D, none in 2D

    import crosscheck  # noqa: E402 (after the bench parser: its subcommands follow)

    crosscheck.add_parsers(sub, common)
    args = p.parse_args(argv)
    load_custom_materials(args)
    args.func(args)


if __name__ == "__main__":
    main()
