"""Time MoorDyn-C on a mooring line lying partly on the seabed, against `cable run`.

This is a measurement tool, not a test: it checks nothing and is not run by CI.

Run it with MoorDyn (PyPI package `moordyn`) and numpy installed, after
`cargo build --release -p cable-cli`, e.g.

    python3 -m venv /tmp/mdvenv
    /tmp/mdvenv/bin/pip install moordyn numpy
    /tmp/mdvenv/bin/python benches/peers/moordyn_seabed.py
    /tmp/mdvenv/bin/python benches/peers/moordyn_seabed.py --planar

The line is `mooring-seabed-3d`'s: 240 m of 2 cm steel (2.466 kg/m in air),
60 segments, from a fairlead at the origin to an anchor 200 m out on a flat
seabed 100 m down, MoorDyn's default contact (kBot 3e6 Pa/m, cBot 3e5 Pa s/m)
and Coulomb friction 0.5 (MoorDyn's FricDamp 100 s/m is cable's
v_eps = 0.01 m/s). The fairlead is driven the same way in both: sway
3 sin(2 pi t / 12) m along y (none with --planar) and heave 1.5 sin(2 pi t / 9) m
down, for 60 s, reported every 0.05 s.

The models differ where their formulations do: MoorDyn's segments are
elastic (EA of 2 cm steel, 6.28e7 N, 80 % of critical axial damping) with
bending stiffness EI = k l = 104.7 N m/rad x 4 m; cable's links are rigid with
joint springs k = 104.7 N m/rad. Both use Morison drag (Cd_n 1.2, Cd_t 0.008,
normal added mass 1). cable starts from its static solve (`shape =
"static"`), MoorDyn from its own initial-condition solver (timed apart).

Printed: MoorDyn's time-stepping wall time at each fixed step `dtM` (RK2,
its default scheme; the largest step is the largest that did not fail),
the fairlead tension's mean, and its rms difference from the smallest step's
series after the first 2 s (how far the step is from converged), then
`cable run`'s simulation wall time (run.json) for the same motion, and the
ratios, all measured in this one session.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import moordyn
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CABLE = os.path.join(ROOT, "target", "release", "cable")

LINE = """--------------------- MoorDyn Input File ------------------------------------
240 m of 2 cm steel from a moving fairlead to an anchor 200 m out on a bed 100 m down
----------------------- LINE TYPES ------------------------------------------
TypeName   Diam    Mass/m     EA         BA/-zeta    EI         Cd     Ca     CdAx    CaAx
(name)     (m)     (kg/m)     (N)        (N-s/-)     (N-m^2)    (-)    (-)    (-)     (-)
steel      0.02    2.4661502  6.2832e7   -0.8        418.8      1.2    1.0    0.008   0.0
---------------------- POINT PROPERTIES --------------------------------
ID     Type      X        Y         Z         Mass   Volume   CdA    Ca
(#)    (-)       (m)      (m)       (m)       (kg)   (m^3)    (m^2)  (-)
1      Fixed     200      0         -100      0      0        0      0
2      Coupled   0        0         0         0      0        0      0
---------------------- LINES ----------------------------------------
ID   LineType   AttachA  AttachB  UnstrLen  NumSegs  LineOutputs
(#)   (name)     (ID)     (ID)      (m)       (-)      (-)
1     steel      1        2        240       60       -
---------------------- OPTIONS -----------------------------------------
0        writeLog
{dtm}    dtM
RK2      tScheme
9.81     g
1025     rho
100      WtrDpth
3e6      kBot
3e5      cBot
0.5      FrictionCoefficient
100      FricDamp
1.0      dtIC
60       TmaxIC
1        disableOutput
1        disableOutTime
---------------------- OUTPUTS -----------------------------------------
FAIRTEN1
------------------------- need this line -------------------------------------
"""

SWAY = (3.0, 2 * math.pi / 12)
HEAVE = (1.5, 2 * math.pi / 9)
DURATION, FRAME = 60.0, 0.05


def fairlead(t, planar):
    (a, w), (b, v) = SWAY, HEAVE
    side = 0.0 if planar else 1.0
    pos = [0.0, side * a * math.sin(w * t), -b * math.sin(v * t)]
    vel = [0.0, side * a * w * math.cos(w * t), -b * v * math.cos(v * t)]
    return np.array(pos), np.array(vel)


def moordyn_run(dtm, planar, work):
    path = os.path.join(work, f"line_{dtm}.dat")
    with open(path, "w") as f:
        f.write(LINE.format(dtm=repr(dtm)))
    system = moordyn.Create(path)
    start = time.perf_counter()
    moordyn.Init(system, *fairlead(0.0, planar))
    init = time.perf_counter() - start
    tensions, t = [], 0.0
    start = time.perf_counter()
    try:
        for _ in range(int(round(DURATION / FRAME))):
            force = moordyn.Step(system, *fairlead(t + FRAME, planar), t, FRAME)
            t += FRAME
            tensions.append(math.sqrt(sum(x * x for x in force)))
    except RuntimeError:
        return None
    finally:
        moordyn.Close(system)
    return init, time.perf_counter() - start, np.array(tensions)


def scenario(planar, integrator):
    """mooring-seabed-3d with the harmonic heave, Morison drag and a static start."""
    text = subprocess.run(
        [CABLE, "init", "mooring-seabed-3d"], check=True, capture_output=True, text=True
    ).stdout
    lines, skip = [], False
    for line in text.splitlines():
        if line.startswith("["):
            skip = line.strip() in ("[drag]", "[initial]")
            if skip:
                lines.append(line)
                lines += {
                    "[drag]": ['model = "morison"', "normal = 1.2", "tangential = 0.008"],
                    "[initial]": ['shape = "static"', "anchor = [200.0, -100.0]", "angle_rate = 0.0"],
                }[line.strip()]
                continue
        if skip:
            continue
        if line.startswith("heave = "):
            line = f'heave = {{ kind = "harmonic", amplitude = {HEAVE[0]}, omega = {HEAVE[1]!r} }}'
        if line.startswith("sway = ") and planar:
            continue
        if line.startswith("dimensions = ") and planar:
            line = "dimensions = 2"
        if line.startswith("integrator = "):
            line = f'integrator = "{integrator}"'
        lines.append(line)
    return "\n".join(lines) + "\n"


def cable_run(planar, integrator, work):
    path = os.path.join(work, f"cable_{integrator}.toml")
    with open(path, "w") as f:
        f.write(scenario(planar, integrator))
    out = os.path.join(work, f"out_{integrator}")
    subprocess.run([CABLE, "run", path, "--out", out, "--no-pictures", "-q"], check=True)
    with open(os.path.join(out, "run.json")) as f:
        info = json.load(f)
    series = np.genfromtxt(os.path.join(out, "series.csv"), delimiter=",", names=True)
    return info["wall_time_s"]["simulation"], info["integrator"], series["top_tension"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--planar", action="store_true", help="heave only, cable's planar model")
    parser.add_argument("--steps", default="1e-3,5e-4,2.5e-4,1e-4", help="MoorDyn dtM values, s")
    args = parser.parse_args()
    if not os.path.exists(CABLE):
        sys.exit(f"{CABLE} not found: run `cargo build --release -p cable-cli` first")
    print(f"moordyn {getattr(moordyn, '__version__', '?')}, numpy {np.__version__}")
    with tempfile.TemporaryDirectory() as work:
        runs = {}
        for dtm in [float(s) for s in args.steps.split(",")]:
            result = moordyn_run(dtm, args.planar, work)
            if result is None:
                print(f"MoorDyn RK2 dtM {dtm:g} s: failed (unstable)")
                continue
            runs[dtm] = result
        finest = runs[min(runs)][2] if runs else None
        for dtm, (init, wall, ten) in sorted(runs.items(), reverse=True):
            rms = np.sqrt(np.mean((ten[40:] - finest[40:]) ** 2))
            print(
                f"MoorDyn RK2 dtM {dtm:g} s: {wall:.3f} s for {DURATION:g} s (init {init:.2f} s); "
                f"fairlead tension mean {ten[40:].mean():.1f} N, rms off the finest {rms:.1f} N"
            )
        # Radau5 in 3D forms dense 183 x 183 Newton matrices: slower (BENCHMARKS.md).
        integrators = ["radau5", "dopri5"] if args.planar else ["dopri5"]
        for integrator in integrators:
            wall, stats, ten = cable_run(args.planar, integrator, work)
            ratios = ", ".join(f"{wall / w:.2f}x MoorDyn at {d:g} s" for d, (_, w, _) in sorted(runs.items(), reverse=True))
            print(
                f"cable {'2D' if args.planar else '3D'} {integrator} 1e-7: {wall:.3f} s "
                f"({stats['accepted_steps']} steps, {stats['rejected_steps']} rejected); "
                f"top tension mean {ten[41:].mean():.1f} N; {ratios}"
            )


if __name__ == "__main__":
    main()
