#!/usr/bin/python3
"""Writes a small LAMMPS data file (units si, atom_style sphere) for in.paper_bench.

Mobile spheres (type 1: 0.9 d, type 2: 1.1 d, each of mass m as in docs/model.md section 1) sit on a
loose cubic lattice, spacing 1.2 d, so that nothing overlaps; two walls of fixed spheres of
diameter d on a square lattice of spacing d, type 3 centred at z = 0 and type 4 at z = Z0.
Random initial velocities make the spheres collide so that the contact law is exercised.
This is a smoke test of the LAMMPS script, not a packing at the paper's phi: for that,
export a compressed packing from the simulator with sim::write_lammps_data.

Standard library only, so Debian's /usr/bin/python3 runs it as is.
"""
import argparse
import math
import random


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("output", help="data file to write")
    ap.add_argument("--d", type=float, default=0.01, help="length unit d [m] (default 0.01)")
    ap.add_argument("--mass", type=float, default=1e-3,
                    help="mass of every mobile sphere [kg] (default 1e-3)")
    ap.add_argument("--nx", type=int, default=12, help="wall spheres along x (X0 = nx d)")
    ap.add_argument("--ny", type=int, default=8, help="wall spheres along y (Y0 = ny d)")
    ap.add_argument("--layers", type=int, default=5, help="mobile layers along z")
    ap.add_argument("--vrand", type=float, default=0.005,
                    help="initial random speed scale [m/s] (default 0.005)")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()

    rng = random.Random(a.seed)
    d = a.d
    x0, y0 = a.nx * d, a.ny * d
    # Mobile lattice: as many 1.2 d cells as fit in each periodic span, spread evenly.
    mx, my = int(x0 / (1.2 * d)), int(y0 / (1.2 * d))
    sx, sy, sz = x0 / mx, y0 / my, 1.2 * d
    z0 = (a.layers + 1) * sz  # top wall centre plane

    def density(diameter):
        return a.mass / (math.pi / 6.0 * diameter ** 3)

    atoms = []  # (type, diameter, density, x, y, z, vx, vy, vz)
    for k in range(a.layers):
        for j in range(my):
            for i in range(mx):
                t = rng.choice((1, 2))
                dia = 0.9 * d if t == 1 else 1.1 * d
                v = [rng.uniform(-a.vrand, a.vrand) for _ in range(3)]
                atoms.append((t, dia, density(dia), (i + 0.5) * sx, (j + 0.5) * sy,
                              (k + 1) * sz, *v))
    for t, z in ((3, 0.0), (4, z0)):
        for j in range(a.ny):
            for i in range(a.nx):
                # Wall mass does not matter: the script freezes the walls for the pair style.
                atoms.append((t, d, density(d), (i + 0.5) * d, (j + 0.5) * d, z, 0.0, 0.0, 0.0))

    with open(a.output, "w") as f:
        f.write("in.paper_bench smoke test: %d mobile spheres between lattice walls, Z0 = %r m\n\n"
                % (len(atoms) - 2 * a.nx * a.ny, z0))
        f.write("%d atoms\n4 atom types\n\n" % len(atoms))
        # z is not periodic in the script (boundary p p f): leave a margin of d round the walls.
        f.write("0 %r xlo xhi\n0 %r ylo yhi\n%r %r zlo zhi\n\n" % (x0, y0, -d, z0 + d))
        f.write("Atoms # sphere\n\n")
        for n, (t, dia, rho, x, y, z, *_) in enumerate(atoms, 1):
            f.write("%d %d %r %r %r %r %r\n" % (n, t, dia, rho, x, y, z))
        f.write("\nVelocities\n\n")
        for n, (*_, vx, vy, vz) in enumerate(atoms, 1):
            f.write("%d %r %r %r 0 0 0\n" % (n, vx, vy, vz))


if __name__ == "__main__":
    main()
