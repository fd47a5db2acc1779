"""The LAMMPS system of a set of grains: data file, pair coefficients,
neighbour settings, integrator; and the memory readings of this process."""

import os
import tempfile

import numpy as np

import params


def rss_kib(field):
    """VmRSS or VmHWM (peak) of this process, KiB."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(field + ":"):
                return int(line.split()[1])
    raise RuntimeError(f"no {field} in /proc/self/status")


def reset_peak_rss():
    """Resets VmHWM to the current RSS (Linux >= 4.0); False if refused."""
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return True
    except OSError:
        return False


def new_lammps():
    from lammps import lammps

    return lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])


def classes_of(grains):
    """Atom types: one per (species, radius) class; returns (type of each
    grain, [(material, radius)] by type - 1)."""
    keys, types = {}, np.empty(len(grains), dtype=int)
    for i, (s, r) in enumerate(zip(grains.species, grains.radius)):
        k = (s.lower(), float(r))
        if k not in keys:
            keys[k] = len(keys) + 1
        types[i] = keys[k]
    classes = [None] * len(keys)
    for (s, r), t in keys.items():
        classes[t - 1] = (params.material(s), r)
    return types, classes


def write_data(path, grains, types, ntypes, dimension=3):
    """A LAMMPS data file for atom_style sphere (id type diameter density x y z).
    In 2D (all z = 0) the box is -4 r_max to 4 r_max in z, periodic there (as
    LAMMPS requires in 2D): thicker than the pair cutoff, so no grain meets a
    periodic image of another."""
    lo = grains.pos.min(axis=0) - 4.0 * grains.radius.max()
    hi = grains.pos.max(axis=0) + 4.0 * grains.radius.max()
    if dimension == 2:
        lo[2], hi[2] = -4.0 * grains.radius.max(), 4.0 * grains.radius.max()
    with open(path, "w") as f:
        f.write("coag grains\n\n")
        f.write(f"{len(grains)} atoms\n{ntypes} atom types\n")
        for k, ax in enumerate("xyz"):
            f.write(f"{lo[k]:.17g} {hi[k]:.17g} {ax}lo {ax}hi\n")
        f.write("\nAtoms # sphere\n\n")
        for i in range(len(grains)):
            m = params.material(grains.species[i])
            p = grains.pos[i]
            f.write(f"{i + 1} {types[i]} {2.0 * grains.radius[i]:.17g} {m.density:.17g} "
                    f"{p[0]:.17g} {p[1]:.17g} {p[2]:.17g}\n")
        f.write("\nVelocities\n\n")
        for i in range(len(grains)):
            v, w = grains.velo[i], grains.omega[i]
            f.write(f"{i + 1} {v[0]:.17g} {v[1]:.17g} {v[2]:.17g} {w[0]:.17g} {w[1]:.17g} {w[2]:.17g}\n")


def pair_lines(classes, xi_crit, twisting):
    """pair_style and pair_coeff commands for every pair of atom types."""
    lines = ["pair_style granular"]
    for i, (mi, ri) in enumerate(classes):
        for j in range(i, len(classes)):
            mj, rj = classes[j]
            c = params.Contact.of(mi, ri, mj, rj)
            like = (mi.young_modulus, mi.poisson_ratio) if mi == mj else None
            lines.append(f"pair_coeff {i + 1} {j + 1} "
                         + params.lammps_coefficients(c, xi_crit, twisting, like))
    return lines


def v_rel_max(grains):
    """coag's bound of any relative speed: 2 max |v - v_cm| + max |omega| r."""
    m = np.array([params.grain_mass(params.material(s), r)
                  for s, r in zip(grains.species, grains.radius)])
    v_cm = (m[:, None] * grains.velo).sum(axis=0) / m.sum()
    dv = np.linalg.norm(grains.velo - v_cm, axis=1).max()
    return 2.0 * dv + (np.linalg.norm(grains.omega, axis=1) * grains.radius).max()


def setup(lmp, grains, dt, xi_crit, twisting, skin, dimension=3):
    """Builds the LAMMPS system; returns the commands issued.

    dimension 2: the grains are spheres whose centres move in the plane z = 0
    (coag's 2D grains): `dimension 2`, z periodic (LAMMPS requires it in 2D),
    `fix enforce2d` (no z force or velocity; the torques of in-plane contacts
    are along z). The data file's density is per volume in 2D as in 3D
    (LAMMPS 2025.7.22 sets the mass 4/3 pi r^3 rho), and fix nve/sphere
    without its `disc` keyword takes I = 2/5 m r^2: sphere mass and inertia,
    as coag's 2D grains have."""
    if dimension not in (2, 3):
        raise ValueError(f"dimension: expected 2 or 3, got {dimension}")
    if dimension == 2:
        if np.any(grains.pos[:, 2] != 0.0) or np.any(grains.velo[:, 2] != 0.0):
            raise ValueError("dimension 2: every grain needs z = 0 and v_z = 0")
        if np.any(grains.omega[:, :2] != 0.0):
            raise ValueError("dimension 2: every grain's spin must be along z")
        if twisting != "none":
            raise ValueError(f"dimension 2: no twisting in the plane (--twisting none), got '{twisting}'")
    types, classes = classes_of(grains)
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "grains.data")
        write_data(data, grains, types, len(classes), dimension)
        cmds = [
            "units cgs",
            f"dimension {dimension}",
            # shrink-wrapped, never below the data file's box; in 2D z periodic
            "boundary m m m" if dimension == 3 else "boundary m m p",
            "atom_style sphere",
            "atom_modify map array",
            "comm_modify vel yes",
            f"read_data {data}",
            *pair_lines(classes, xi_crit, twisting),
            f"neighbor {skin:.17g} bin",
            "neigh_modify delay 0 every 1 check yes",
            "fix integrate all nve/sphere",
            *(["fix planar all enforce2d"] if dimension == 2 else []),
            f"timestep {dt:.17g}",
            "thermo 0",
        ]
        for c in cmds:
            lmp.command(c)
    return [c if not c.startswith("read_data") else "read_data grains.data" for c in cmds]


def count_contacts(lmp):
    """Contacts (pairs with a contact history) now, from compute contact/atom."""
    lmp.command("compute ncont all contact/atom")
    lmp.command("compute ncsum all reduce sum c_ncont")
    lmp.command("run 0")
    total = lmp.extract_compute("ncsum", 0, 0)
    for c in ("uncompute ncsum", "uncompute ncont"):
        lmp.command(c)
    return int(round(total / 2))


def energies(lmp):
    """(translational, rotational) kinetic energy of all grains now (erg)."""
    lmp.command("compute eke all ke")
    lmp.command("compute erot all erotate/sphere")
    lmp.command("run 0")
    out = (lmp.extract_compute("eke", 0, 0), lmp.extract_compute("erot", 0, 0))
    lmp.command("uncompute eke")
    lmp.command("uncompute erot")
    return out


def state(lmp, n):
    """(centres, velocities, spins) now, each (n, 3) and ordered by atom id (cgs)."""
    order = np.asarray(lmp.numpy.extract_atom("id")[:n]) - 1
    out = []
    for name in ("x", "v", "omega"):
        a = np.empty((n, 3))
        a[order] = np.array(lmp.numpy.extract_atom(name)[:n])
        out.append(a)
    return tuple(out)
