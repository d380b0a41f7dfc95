"""Time Pinocchio's articulated-body algorithm on the rigid-body skeleton of cable's chain.

This is a measurement tool for comparing against `cable bench`, not a test: it
checks nothing and is not run by CI.

Run it with Pinocchio (PyPI package `pin`) and numpy installed, e.g.

    python3 -m venv /tmp/pinvenv
    /tmp/pinvenv/bin/pip install pin numpy
    /tmp/pinvenv/bin/python benches/peers/pinocchio_3d.py            # 80 links
    /tmp/pinvenv/bin/python benches/peers/pinocchio_3d.py --links 40

and then, on the same machine and in the same session,

    target/release/cable bench --links 80 --dimensions 3

The model is the paper's cable (240 m, radius 0.01 m, steel 7850 kg/m^3) with
a 6000 kg platform and a 60 kg tip mass:

* a prismatic joint along z (platform heave) carrying the 6000 kg platform;
* n links, each hung from the previous body by a universal joint (about x,
  then about y), a thin uniform rod of length l = 240 / n along -z with its
  centre of mass at l/2 below the joint and inertia m l^2 / 12 about x and y
  (and 0 about its own axis); the next joint sits at l below;
* a 60 kg point mass at the tip of the last link.

3D: 1 + 2n DOF (161 for n = 80). Planar reference: the prismatic joint plus n
revolute joints about y, 1 + n DOF (81 for n = 80).

Only the rigid-body part is modelled: no buoyancy, drag, added mass or joint
springs, which cable's `accelerations` includes. Pinocchio's ABA here gets the
joint torques as an input. Each figure is the median over batches of the time
per call of `pinocchio.aba(model, data, q, v, tau)` from Python, so it includes
the cost of the Python binding; the "binding floor" line times the same call on
a 1-DOF model to show how large that cost is.
"""

import argparse
import platform
import statistics
import time

import numpy as np
import pinocchio as pin

CABLE_LENGTH = 240.0
CABLE_RADIUS = 0.01
STEEL_DENSITY = 7850.0
PLATFORM_MASS = 6000.0
TIP_MASS = 60.0


def rod_inertia(mass, length):
    """A thin uniform rod hanging along -z from the joint frame."""
    i = mass * length**2 / 12.0
    return pin.Inertia(mass, np.array([0.0, 0.0, -length / 2.0]), np.diag([i, i, 0.0]))


def point_mass(mass, z):
    return pin.Inertia(mass, np.array([0.0, 0.0, z]), np.zeros((3, 3)))


def chain(n, kind):
    """The platform plus n links. kind: 'universal', 'two-revolute' or 'planar'."""
    length = CABLE_LENGTH / n
    mass = STEEL_DENSITY * np.pi * CABLE_RADIUS**2 * length
    model = pin.Model()
    model.gravity = pin.Motion(np.array([0.0, 0.0, -9.81, 0.0, 0.0, 0.0]))

    parent = model.addJoint(0, pin.JointModelPZ(), pin.SE3.Identity(), "heave")
    model.appendBodyToJoint(parent, point_mass(PLATFORM_MASS, 0.0), pin.SE3.Identity())

    for k in range(n):
        # The first link hangs from the platform's origin, the others from the
        # previous link's far end.
        at = pin.SE3(np.eye(3), np.array([0.0, 0.0, 0.0 if k == 0 else -length]))
        if kind == "universal":
            joint = model.addJoint(
                parent,
                pin.JointModelUniversal(np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])),
                at,
                f"u{k}",
            )
        elif kind == "two-revolute":
            # About x into a massless intermediate body, then about y.
            middle = model.addJoint(parent, pin.JointModelRX(), at, f"rx{k}")
            joint = model.addJoint(middle, pin.JointModelRY(), pin.SE3.Identity(), f"ry{k}")
        elif kind == "planar":
            joint = model.addJoint(parent, pin.JointModelRY(), at, f"ry{k}")
        else:
            raise ValueError(kind)
        model.appendBodyToJoint(joint, rod_inertia(mass, length), pin.SE3.Identity())
        parent = joint

    model.appendBodyToJoint(parent, point_mass(TIP_MASS, -length), pin.SE3.Identity())
    return model


def one_dof():
    model = pin.Model()
    joint = model.addJoint(0, pin.JointModelPZ(), pin.SE3.Identity(), "heave")
    model.appendBodyToJoint(joint, point_mass(PLATFORM_MASS, 0.0), pin.SE3.Identity())
    return model


def time_aba(model, batches, calls, rng, convention=None):
    data = model.createData()
    # Angles (and the heave) within +-0.5, rates within +-1: a generic state.
    q = rng.uniform(-0.5, 0.5, model.nq)
    v = rng.uniform(-1.0, 1.0, model.nv)
    tau = rng.uniform(-100.0, 100.0, model.nv)
    if convention is None:
        aba = pin.aba
    else:
        # The wrapper adds one Python call, about 0.1 us.
        def aba(model, data, q, v, tau):
            return pin.aba(model, data, q, v, tau, convention)

    ddq = aba(model, data, q, v, tau)
    if not np.all(np.isfinite(ddq)):
        raise RuntimeError("ABA returned a non-finite acceleration")
    for _ in range(calls):  # warm-up
        aba(model, data, q, v, tau)
    per_call = []
    for _ in range(batches):
        start = time.perf_counter()
        for _ in range(calls):
            aba(model, data, q, v, tau)
        per_call.append((time.perf_counter() - start) / calls)
    return statistics.median(per_call), min(per_call), ddq


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--links", type=int, default=80)
    parser.add_argument("--batches", type=int, default=20)
    parser.add_argument("--calls", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    print(f"pinocchio {pin.__version__}, numpy {np.__version__}, python {platform.python_version()}")
    print(f"{args.links} links, median of {args.batches} batches of {args.calls} calls")
    rng = np.random.default_rng(args.seed)

    universal = chain(args.links, "universal")
    revolute = chain(args.links, "two-revolute")
    planar = chain(args.links, "planar")
    # The default call (LOCAL convention) first; the WORLD convention is an
    # alternative Pinocchio offers and is shown for reference.
    runs = [
        ("universal (3D)", universal, None),
        ("two-revolute (3D)", revolute, None),
        ("planar", planar, None),
        ("universal, WORLD", universal, pin.Convention.WORLD),
        ("planar, WORLD", planar, pin.Convention.WORLD),
        ("binding floor", one_dof(), None),
    ]
    for name, model, convention in runs:
        median, best, _ = time_aba(model, args.batches, args.calls, rng, convention)
        print(
            f"{name:>18}: {model.nv:4d} DOF, {model.njoints - 1:4d} joints, "
            f"aba {median * 1e6:8.3f} us/call median ({best * 1e6:.3f} best)"
        )

    # The two 3D models are the same mechanism: check they agree at one state.
    # The mass matrix's condition number is about 4e8 at 80 links, so a
    # relative difference up to about 1e-7 (eps times that) is rounding, not a
    # modelling mismatch.
    q = rng.uniform(-0.5, 0.5, universal.nq)
    v = rng.uniform(-1.0, 1.0, universal.nv)
    tau = rng.uniform(-100.0, 100.0, universal.nv)
    a = pin.aba(universal, universal.createData(), q, v, tau)
    b = pin.aba(revolute, revolute.createData(), q, v, tau)
    scale = max(1.0, float(np.max(np.abs(a))))
    print(f"universal vs two-revolute max |ddq difference| / scale: {np.max(np.abs(a - b)) / scale:.2e}")


if __name__ == "__main__":
    main()
