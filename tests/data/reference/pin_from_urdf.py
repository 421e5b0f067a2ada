"""Pinocchio reference dynamics for the URDF files in tests/data/urdf/ (the keys and conventions
of tests/data/reference/urdf/README.md: M, g, Cqd, tau at seeded random states, joints by name,
the base-parameter count as the rank of the stacked joint-torque regressor).

Mimic joints (q_j = multiplier * q_i + offset) are not degrees of freedom: the model is
Pinocchio's with `mimic=True`, whose crba and rnea give M, g, Cqd and tau. Pinocchio 4.1 has no
derivatives, aba or regressor for mimic joints, so those come from the model without the
coupling (every joint free) at q_full = G q + o, v_full = G v, a_full = G a, through the chain
rule: dtau = G^T dtau_full G, the regressor G^T Y_full, and qdd_forward solves M qdd = tau_in - nle.

With `--floating-base` the model has Pinocchio's free flyer at its root (q = [position,
quaternion x y z w, joints], v in the base frame) and the file is `NAME_floating.json`, with M,
g, Cqd, tau and the base-parameter count only.

    pip install pin numpy   # pin 4.1.0
    python3 tests/data/reference/pin_from_urdf.py tests/data/urdf/tilted_tree.urdf
    python3 tests/data/reference/pin_from_urdf.py tests/data/urdf/mimic_gripper.urdf --floating-base
"""
import json, sys, os
import numpy as np
import pinocchio as pin

import xml.etree.ElementTree as ET

path = sys.argv[1]
model = pin.buildModelFromUrdf(path, mimic=True)
data = model.createData()
full = pin.buildModelFromUrdf(path)
fdata = full.createData()
# q_full = G q + o from the file's <mimic> elements.
free = [model.names[j] for j in range(1, model.njoints) if model.joints[j].nv > 0]
every = [full.names[j] for j in range(1, full.njoints)]
G = np.zeros((full.nv, len(free))); o = np.zeros(full.nv)
mimics = {}
for j in ET.parse(path).getroot().iter("joint"):
    m = j.find("mimic")
    if m is not None:
        mimics[j.get("name")] = (m.get("joint"), float(m.get("multiplier", "1")), float(m.get("offset", "0")))
for k, n in enumerate(every):
    if n in mimics:
        master, mult, off = mimics[n]
        G[k, free.index(master)] = mult; o[k] = off
    else:
        G[k, free.index(n)] = 1.0
assert not mimics or full.nq == full.nv, "continuous joints with mimic joints are not handled here"
rng = np.random.default_rng(20261216)
names = free

if "--floating-base" in sys.argv[2:]:
    ff = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer(), mimic=True)
    ffd = ff.createData()
    fff = pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())
    fffd = fff.createData()
    assert ff.nq == ff.nv + 1, "continuous joints are not handled with a floating base here"
    n = ff.nv - 6
    Gf = np.zeros((fff.nv, ff.nv)); Gf[:6, :6] = np.eye(6); Gf[6:, 6:] = G
    of = np.concatenate([np.zeros(6), o])
    def sample_ff():
        u = rng.normal(size=4)
        return np.concatenate([rng.uniform(-1, 1, 3), u / np.linalg.norm(u), rng.uniform(-np.pi, np.pi, n)])
    samples = []
    for _ in range(6):
        q = sample_ff(); v = rng.uniform(-2, 2, ff.nv); a = rng.uniform(-2, 2, ff.nv)
        M = pin.crba(ff, ffd, q); M = np.triu(M) + np.triu(M, 1).T
        g = pin.computeGeneralizedGravity(ff, ffd, q)
        nle = pin.nonLinearEffects(ff, ffd, q, v)
        tau = pin.rnea(ff, ffd, q, v, a)
        samples.append({"q": q.tolist(), "qd": v.tolist(), "qdd": a.tolist(), "M": M.tolist(),
                        "g": g.tolist(), "Cqd": (nle - g).tolist(), "tau": tau.tolist()})
    rows = []
    for _ in range(60):
        q = sample_ff(); v = rng.uniform(-2, 2, ff.nv); a = rng.uniform(-2, 2, ff.nv)
        q_full = np.concatenate([q[:7], G @ q[7:] + o])
        rows.append(Gf.T @ pin.computeJointTorqueRegressor(fff, fffd, q_full, Gf @ v, Gf @ a))
    sv = np.linalg.svd(np.vstack(rows), compute_uv=False)
    rank = int(np.sum(sv > 1e-8 * sv[0]))
    out = {"robot": ff.name, "generator": f"Pinocchio {pin.__version__} (buildModelFromUrdf, JointModelFreeFlyer)",
           "urdf": os.path.basename(path), "joints": names, "mimic": {k: list(v) for k, v in mimics.items()},
           "nq": ff.nq, "nv": ff.nv, "gravity": ff.gravity.linear.tolist(), "base_parameter_count": rank,
           "samples": samples}
    name = os.path.splitext(os.path.basename(path))[0]
    target = os.path.join(os.path.dirname(__file__), "urdf", name + "_floating.json")
    json.dump(out, open(target, "w"), indent=1)
    print(target, names, "rank", rank)
    sys.exit(0)
joint_ids = [j for j in range(1, model.njoints) if model.joints[j].nv > 0]

def sample_q():
    q = []
    for j in joint_ids:
        k = model.joints[j].shortname()
        if model.joints[j].nq == 2:  # continuous: (cos, sin)
            q.append(rng.uniform(-np.pi, np.pi))
        elif k.startswith("JointModelP"):
            q.append(rng.uniform(-0.5, 0.5))
        else:
            q.append(rng.uniform(-np.pi, np.pi))
    return np.array(q)

def to_pin(q):
    out = []
    for j, x in zip(joint_ids, q):
        if model.joints[j].nq == 2:
            out += [np.cos(x), np.sin(x)]
        else:
            out.append(x)
    return np.array(out)

samples = []
for _ in range(8):
    q = sample_q(); qp = to_pin(q)
    qd = rng.uniform(-2, 2, model.nv); qdd = rng.uniform(-2, 2, model.nv)
    M = pin.crba(model, data, qp); M = np.triu(M) + np.triu(M, 1).T
    g = pin.computeGeneralizedGravity(model, data, qp)
    nle = pin.nonLinearEffects(model, data, qp, qd)
    tau = pin.rnea(model, data, qp, qd, qdd)
    tau_in = pin.rnea(model, data, qp, qd, rng.uniform(-2, 2, model.nv))
    if mimics:
        dq, dv, _ = pin.computeRNEADerivatives(full, fdata, G @ qp + o, G @ qd, G @ qdd)
        dq, dv = G.T @ dq @ G, G.T @ dv @ G
        fwd = np.linalg.solve(M, tau_in - nle)
    else:
        dq, dv, _ = pin.computeRNEADerivatives(model, data, qp, qd, qdd)
        fwd = pin.aba(model, data, qp, qd, tau_in)
    samples.append({"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "M": M.tolist(),
                    "g": g.tolist(), "Cqd": (nle - g).tolist(), "tau": tau.tolist(),
                    "dtau_dq": np.array(dq).tolist(), "dtau_dqd": np.array(dv).tolist(),
                    "tau_in": tau_in.tolist(), "qdd_forward": np.array(fwd).tolist()})

rows = []
for _ in range(60):
    qp = to_pin(sample_q())
    v, a = rng.uniform(-2, 2, model.nv), rng.uniform(-2, 2, model.nv)
    if mimics:
        rows.append(G.T @ pin.computeJointTorqueRegressor(full, fdata, G @ qp + o, G @ v, G @ a))
    else:
        rows.append(pin.computeJointTorqueRegressor(model, data, qp, v, a))
s = np.linalg.svd(np.vstack(rows), compute_uv=False)
rank = int(np.sum(s > 1e-8 * s[0]))
out = {"robot": model.name, "generator": f"Pinocchio {pin.__version__} (buildModelFromUrdf)",
       "urdf": os.path.basename(path), "joints": names, "mimic": {k: list(v) for k, v in mimics.items()}, "nq": model.nv, "nv": model.nv,
       "gravity": model.gravity.linear.tolist(), "base_parameter_count": rank, "samples": samples}
name = os.path.splitext(os.path.basename(path))[0]
target = os.path.join(os.path.dirname(__file__), "urdf", name + ".json")
json.dump(out, open(target, "w"), indent=1)
print(target, names, "rank", rank)
