#!/usr/bin/env python3
"""Single impacts in stirdem and in LIGGGHTS: the same scene case run by `stirdem run` and, through
`stirdem export liggghts`, by LIGGGHTS; the rebound measured in both at the 20-steps-per-contact
step stirdem picks and at a fiftieth of it, and by stirdem with LIGGGHTS's conventions
(contact.convention = "liggghts"), which should give LIGGGHTS's numbers to round-off. Writes a Markdown table (stdout, and --out FILE).

    python3 validation/impacts.py [--out validation/results/impacts.md]

docs/validation.md explains the differences."""
import argparse
import re
import sys
import tempfile
from pathlib import Path

from common import liggghts_dump, run_liggghts, run_stirdem, stirdem_final, write_table

# The demo mill's beads and law (linear, e = 0.2, mu = 0.4; with each code's defaults, and with the
# two laws made the same: no tangential dashpot, the normal force held >= 0) and alumina spheres
# under Hertz-Mindlin (Chung & Ooi 2011's, e = 0.98, mu = 0.3) on a steel wall.
LAWS = {
    "linear e=0.2": dict(radius=0.0075, law='''law = "linear"
normal_stiffness_N_m = 1e7
restitution = 0.2
sliding_friction = 0.4''', bead='density_kg_m3 = 4000', wall='density_kg_m3 = 7800'),
    "linear e=0.2, no t-dashpot, Fn>=0": dict(radius=0.0075, law='''law = "linear"
normal_stiffness_N_m = 1e7
restitution = 0.2
sliding_friction = 0.4
tangential_damping = "ratio"
tangential_damping_ratio = 0
limit_normal_force = true''', bead='density_kg_m3 = 4000', wall='density_kg_m3 = 7800'),
    "Hertz e=0.98": dict(radius=0.0025, law='''law = "hertz_mindlin"
restitution = 0.98
sliding_friction = 0.3''', bead='''density_kg_m3 = 4000
youngs_modulus_Pa = 3.8e11
poisson_ratio = 0.23''', wall='''density_kg_m3 = 7800
youngs_modulus_Pa = 2.1e11
poisson_ratio = 0.3'''),
}

# Impacts at 1 m/s normal speed: on the wall (tangential speed over normal 0, 1 and 5: the first
# partly sticking, the second sliding throughout) and two beads head-on.
IMPACTS = {
    "normal, wall": dict(tangential=0.0),
    "oblique vt/vn=1, wall": dict(tangential=1.0),
    "oblique vt/vn=5, wall": dict(tangential=5.0),
    "normal, bead-bead": dict(pair=True),
}


def case_text(law, impact, duration_s):
    r = law["radius"]
    particles = ""
    if impact.get("pair"):
        for x, v in ((-r - 1e-9, 0.5), (r + 1e-9, -0.5)):
            particles += f'''
[[particle]]
position_m = [{x!r}, 0, 0]
velocity_m_s = [{v}, 0, 0]
radius_m = {r}
material = "bead"
'''
        shapes = ""
    else:
        particles = f'''
[[particle]]
position_m = [0, 0, {r + 1e-9!r}]
velocity_m_s = [{impact["tangential"]}, 0, -1]
radius_m = {r}
material = "bead"
'''
        shapes = '''
[[shape]]
name = "floor"
kind = "plane"
point_m = [0, 0, 0]
normal = [0, 0, 1]
material = "steel"
'''
    return f'''[run]
duration_s = {duration_s!r}
gravity_m_s2 = [0, 0, 0]

[output]
trajectory_interval_s = {duration_s!r}

[[material]]
name = "bead"
{law["bead"]}

[[material]]
name = "steel"
{law["wall"]}

[contact]
{law["law"]}
{shapes}{particles}'''


def measures(final, impact, radius, first_id):
    """e_n, and for an oblique impact the tangential speed after over before and the spin's
    surface speed after over the tangential speed before."""
    if impact.get("pair"):
        a, b = final[first_id], final[first_id + 1]
        return {"e_n": (b["vx"] - a["vx"]) / 1.0}
    p = final[first_id]
    out = {"e_n": p["vz"] / 1.0}
    if impact["tangential"] > 0:
        out["vt'/vt"] = p["vx"] / impact["tangential"]
        out["w'R/vt"] = p["wy"] * radius / impact["tangential"]
    return out


def stirdem_state(run_dir):
    return {i: {"vx": r["vx_m_s"], "vz": r["vz_m_s"], "wy": r["wy_rad_s"]}
            for i, r in stirdem_final(run_dir).items()}


def liggghts_state(deck_dir):
    return {i: {"vx": r["vx"], "vz": r["vz"], "wy": r["omegay"]}
            for i, r in liggghts_dump(Path(deck_dir) / "final.txt").items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path)
    ap.add_argument("--law", choices=LAWS, help="only this law")
    ap.add_argument("--impact", choices=IMPACTS, help="only this impact")
    ap.add_argument("--check", action="store_true",
                    help="exit 1 unless stirdem with LIGGGHTS's conventions gives LIGGGHTS's "
                         "numbers within 1e-8")
    args = ap.parse_args()
    worst = 0.0
    rows = ["| law | impact | step | measure | stirdem | LIGGGHTS | LIGGGHTS / stirdem | "
            "stirdem, convention = liggghts: / LIGGGHTS - 1 |",
            "|---|---|---|---|---|---|---|---|"]
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for law_name, law in LAWS.items():
            if args.law and law_name != args.law:
                continue
            for imp_name, imp in IMPACTS.items():
                if args.impact and imp_name != args.impact:
                    continue
                tag = re.sub(r"[^a-z0-9]+", "_", f"{law_name} {imp_name}".lower())
                case = tmp / f"{tag}.toml"
                # The step stirdem picks (from a first run), then the case at it and at a 50th.
                case.write_text(case_text(law, imp, 1e-3))
                probe = run_stirdem(case, tmp / f"{tag}_probe")
                dt = float(re.search(r"time_step_s = ([0-9.e+-]+)",
                                     (probe / "case.resolved.toml").read_text()).group(1))
                case.write_text(case_text(law, imp, 60 * dt))
                for label, step in (("20/contact", dt), ("1000/contact", dt / 50)):
                    sets = [f"run.time_step_s={step!r}"]
                    s = measures(stirdem_state(run_stirdem(case, tmp / f"{tag}_s", sets)), imp,
                                 law["radius"], 0)
                    g = measures(liggghts_state(run_liggghts(case, tmp / f"{tag}_l", sets)), imp,
                                 law["radius"], 1)
                    c = measures(stirdem_state(run_stirdem(
                        case, tmp / f"{tag}_c", sets + ['contact.convention="liggghts"'])), imp,
                        law["radius"], 0)
                    for k in s:
                        worst = max(worst, abs(c[k] / g[k] - 1))
                        rows.append(f"| {law_name} | {imp_name} | {label} | {k} | {s[k]:.5f} | "
                                    f"{g[k]:.5f} | {g[k] / s[k]:.4f} | {c[k] / g[k] - 1:.1e} |")
    write_table(rows, args.out)
    if args.check and not worst < 1e-8:
        sys.exit(f"impacts: stirdem with convention = liggghts is {worst:.2g} off LIGGGHTS")


if __name__ == "__main__":
    main()
