"""Reference dynamics for the generic-angle and tree test robots, from Pinocchio (pip package
`pin`), built from the same DH tables independently of denavit: one revolute/prismatic z joint per
row, placed at its parent row's part after the motion times this row's part before it (the
parent is the row above unless `parent` names another; rigid bodies: no friction, no rotors).

Run: python3 tests/data/reference/pin_from_dh.py > tests/data/reference/pin_generic.json
(pin 4.1, numpy; the robots' values are written below as in their TOML files).
"""
import json
import math

import numpy as np
import pinocchio as pin


def rz(t):
    return pin.SE3(pin.utils.rotate("z", t), np.zeros(3))


def rx(t):
    return pin.SE3(pin.utils.rotate("x", t), np.zeros(3))


def tz(d):
    return pin.SE3(np.eye(3), np.array([0.0, 0.0, d]))


def tx(a):
    return pin.SE3(np.eye(3), np.array([a, 0.0, 0.0]))


def split(convention, row):
    """(before, after) of a row: A = before * motion(q) * after."""
    kind, off = row["type"], row.get("offset", 0.0)
    th, d, a, al = row.get("theta", 0.0), row.get("d", 0.0), row["a"], row["alpha"]
    if convention == "dh":
        if kind == "revolute":
            return rz(off), tz(d) * tx(a) * rx(al)
        return rz(th) * tz(off), tx(a) * rx(al)
    if kind == "revolute":
        return rx(al) * tx(a) * rz(off), tz(d)
    return rx(al) * tx(a) * rz(th) * tz(off), pin.SE3.Identity()


def model_of(robot):
    model = pin.Model()
    model.gravity.linear = np.array(robot["gravity"], dtype=float)
    ids, afters = [], []
    for i, row in enumerate(robot["joints"]):
        before, after = split(robot["convention"], row)
        parent = row.get("parent", i - 1)
        placement = before if parent < 0 else afters[parent] * before
        joint = pin.JointModelRZ() if row["type"] == "revolute" else pin.JointModelPZ()
        jid = model.addJoint(0 if parent < 0 else ids[parent], joint, placement, f"j{i + 1}")
        inertia = pin.Inertia(row["mass"], np.array(row["com"]), np.array(row["inertia"]))
        model.appendBodyToJoint(jid, inertia, after)
        ids.append(jid)
        afters.append(after)
    return model


def inertia(xx, yy, zz, xy=0.0, yz=0.0, xz=0.0):
    return [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]


GENERIC6 = {
    "name": "generic6", "convention": "dh", "gravity": [0, 0, -9.81],
    "joints": [
        dict(type="revolute", d=0.3, a=0.1, alpha=1.1, mass=2.0, com=[0.01, 0.02, -0.05],
             inertia=inertia(0.02, 0.03, 0.025, xy=0.001)),
        dict(type="revolute", d=0.05, a=0.4, alpha=0.3, mass=1.5, com=[-0.2, 0.0, 0.01],
             inertia=inertia(0.01, 0.04, 0.04)),
        dict(type="revolute", d=0.0, a=0.3, alpha=-0.7, mass=1.2, com=[-0.1, 0.01, 0.0],
             inertia=inertia(0.008, 0.02, 0.02)),
        dict(type="revolute", d=0.25, a=0.0, alpha=-1.25, mass=0.8, com=[0.0, 0.02, -0.05],
             inertia=inertia(0.005, 0.005, 0.003)),
        dict(type="revolute", d=0.0, a=0.05, alpha=0.45, mass=0.5, com=[0.0, 0.0, 0.02],
             inertia=inertia(0.002, 0.002, 0.001)),
        dict(type="revolute", d=0.1, a=0.0, alpha=0.0, mass=0.3, com=[0.0, 0.0, 0.01],
             inertia=inertia(0.001, 0.001, 0.0005)),
    ],
}

GENERIC_MDH5 = {
    "name": "generic_mdh5", "convention": "mdh", "gravity": [0.3, -0.2, -9.81],
    "joints": [
        dict(type="revolute", offset=0.4, d=0.2, a=0.0, alpha=0.0, mass=1.7,
             com=[0.02, -0.01, 0.1], inertia=inertia(0.02, 0.025, 0.015, xy=0.002, xz=-0.001, yz=0.0015)),
        dict(type="prismatic", theta=0.6, offset=0.1, a=0.15, alpha=0.9, mass=1.1,
             com=[0.0, 0.05, -0.1], inertia=inertia(0.012, 0.01, 0.006, xy=-0.001)),
        dict(type="revolute", offset=-0.3, d=0.05, a=0.3, alpha=-1.2, mass=0.9,
             com=[0.15, 0.0, 0.02], inertia=inertia(0.004, 0.02, 0.019, xz=0.0008)),
        dict(type="prismatic", theta=-0.25, a=0.05, alpha=math.pi / 2, mass=0.6,
             com=[0.0, 0.0, -0.05], inertia=inertia(0.003, 0.003, 0.001)),
        dict(type="revolute", d=0.12, a=0.0, alpha=0.35, mass=0.4,
             com=[0.01, 0.02, 0.03], inertia=inertia(0.001, 0.0012, 0.0009, yz=0.0001)),
    ],
}


# tests/data/tree5.toml with m3 = 0.9 and g = 9.81, rigid (its friction and rotor left out).
TREE5 = {
    "name": "tree5", "convention": "dh", "gravity": [0, 0, -9.81],
    "joints": [
        dict(type="revolute", d=0.4, a=0.0, alpha=math.pi / 2, mass=3.0, com=[0, -0.1, 0],
             inertia=inertia(0.05, 0.04, 0.06, xy=0.002)),
        dict(type="revolute", d=0.15, a=0.3, alpha=0.0, mass=1.4, com=[-0.15, 0, 0.01],
             inertia=inertia(0.003, 0.012, 0.012, xz=0.0005)),
        dict(type="revolute", d=0.0, a=0.25, alpha=-math.pi / 2, mass=0.9, com=[-0.1, 0.01, 0],
             inertia=inertia(0.002, 0.008, 0.008)),
        dict(type="revolute", parent=0, offset=math.pi / 2, d=-0.15, a=0.3, alpha=math.pi / 2,
             mass=1.3, com=[-0.14, 0, 0.02], inertia=inertia(0.003, 0.011, 0.011, yz=0.0004)),
        dict(type="prismatic", parent=3, theta=math.pi / 2, a=0.05, alpha=0.0, mass=0.7,
             com=[0, 0, -0.1], inertia=inertia(0.004, 0.004, 0.001)),
    ],
}


def samples(robot, count=10, seed=7):
    model = model_of(robot)
    data = model.createData()
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        q = rng.uniform(-math.pi, math.pi, model.nq)
        qd, qdd = rng.uniform(-2, 2, model.nv), rng.uniform(-2, 2, model.nv)
        m = pin.crba(model, data, q)
        m = np.triu(m) + np.triu(m, 1).T
        g = pin.computeGeneralizedGravity(model, data, q)
        nle = pin.nonLinearEffects(model, data, q, qd)
        tau = pin.rnea(model, data, q, qd, qdd)
        out.append({"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "M": m.tolist(),
                    "g": g.tolist(), "Cqd": (nle - g).tolist(), "tau": tau.tolist()})
    return out


print(json.dumps({
    "source": f"pinocchio {pin.__version__}, tests/data/reference/pin_from_dh.py",
    "conventions": "as shared/refdata: g on the left-hand side, Cqd = C(q, qd) qd, M row-major",
    "generic6": samples(GENERIC6),
    "generic_mdh5": samples(GENERIC_MDH5),
    "tree5": samples(TREE5),
}, indent=1))
