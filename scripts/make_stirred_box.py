#!/usr/bin/env python3
"""Writes examples/04_stirred_box/case.toml: 300 beads of radius 2.0-2.3 mm on a lattice in a
4 cm box, with random horizontal velocities of up to 0.2 m/s, stirred by a rotating paddle.
The beads' radii and velocities come from Python's random module with a fixed seed, so the
file is the same every time it is made.

  python3 scripts/make_stirred_box.py > examples/04_stirred_box/case.toml
"""
import random

BOX_M = 0.04
COUNT = 300
PER_ROW = 8
FIRST_M = 0.0028          # the first lattice site from the walls
SPACING_M = 0.0049        # lattice spacing (above the largest diameter, 4.6 mm)
FIRST_LAYER_M = 0.0125    # above the paddle
RADIUS_M = (0.0020, 0.0023)
SPEED_M_S = 0.2
SEED = 4

HEADER = """\
# 300 beads (radius 2.0-2.3 mm, on a lattice) in a 4 cm box stirred by a rotating paddle (a
# capsule turning about the box's vertical axis at 200 rpm), with damping, friction and rolling
# resistance. energy.csv shows where the paddle's work goes; summary.json gives the balance
# error of the whole run. Made by scripts/make_stirred_box.py.

[run]
duration_s = 0.1
threads = 2

[output]
energy_interval_s = 0.001
trajectory_interval_s = 0.01

[[material]]
name = "bead"
density_kg_m3 = 4000

[[material]]
name = "steel"
density_kg_m3 = 7800

[contact]
law = "linear"
normal_stiffness_N_m = 1e5
restitution = 0.4
sliding_friction = 0.4
rolling = "epsd"
rolling_friction = 0.05

[[group]]
name = "paddle"
axis_point_m = [0.02, 0.02, 0]
axis = [0, 0, 1]
speed_rpm = 200

[[shape]]
name = "blade"
kind = "capsule"
start_m = [0.006, 0.02, 0.006]
end_m = [0.034, 0.02, 0.006]
radius_m = 0.003
material = "steel"
group = "paddle"
"""

WALLS = [("floor", [0, 0, 0], [0, 0, 1]), ("lid", [0, 0, BOX_M], [0, 0, -1]),
         ("wall_x0", [0, 0, 0], [1, 0, 0]), ("wall_x1", [BOX_M, 0, 0], [-1, 0, 0]),
         ("wall_y0", [0, 0, 0], [0, 1, 0]), ("wall_y1", [0, BOX_M, 0], [0, -1, 0])]


def main():
    rng = random.Random(SEED)
    out = [HEADER]
    for name, point, normal in WALLS:
        out.append(f'\n[[shape]]\nname = "{name}"\nkind = "plane"\npoint_m = {point}\n'
                   f'normal = {normal}\nmaterial = "steel"\n')
    for k in range(COUNT):
        layer, site = divmod(k, PER_ROW * PER_ROW)
        row, col = divmod(site, PER_ROW)
        x = FIRST_M + col * SPACING_M
        y = FIRST_M + row * SPACING_M
        z = FIRST_LAYER_M + layer * SPACING_M
        vx = rng.uniform(-SPEED_M_S, SPEED_M_S)
        vy = rng.uniform(-SPEED_M_S, SPEED_M_S)
        r = rng.uniform(*RADIUS_M)
        out.append(f"\n[[particle]]\nposition_m = [{x:.5f}, {y:.5f}, {z:.5f}]\n"
                   f"velocity_m_s = [{vx:.3f}, {vy:.3f}, 0]\nradius_m = {r:.6f}\n"
                   'material = "bead"\n')
    print("".join(out), end="")


if __name__ == "__main__":
    main()
