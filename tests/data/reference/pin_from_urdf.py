"""Pinocchio reference dynamics for the URDF files in tests/data/urdf/ (the keys and conventions
of tests/data/reference/urdf/README.md: M, g, Cqd, tau at seeded random states, joints by name,
the base-parameter count as the rank of the stacked joint-torque regressor).

    pip install pin numpy   # pin 4.1.0
    python3 tests/data/reference/pin_from_urdf.py tests/data/urdf/tilted_tree.urdf
"""
import json, sys, os
import numpy as np
import pinocchio as pin

path = sys.argv[1]
model = pin.buildModelFromUrdf(path)
data = model.createData()
rng = np.random.default_rng(20261216)
names = [model.names[j] for j in range(1, model.njoints)]
kinds = [model.joints[j].shortname() for j in range(1, model.njoints)]

def sample_q():
    q = []
    for j in range(1, model.njoints):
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
    for j, x in zip(range(1, model.njoints), q):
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
    dq, dv, _ = pin.computeRNEADerivatives(model, data, qp, qd, qdd)
    tau_in = pin.rnea(model, data, qp, qd, rng.uniform(-2, 2, model.nv))
    fwd = pin.aba(model, data, qp, qd, tau_in)
    samples.append({"q": q.tolist(), "qd": qd.tolist(), "qdd": qdd.tolist(), "M": M.tolist(),
                    "g": g.tolist(), "Cqd": (nle - g).tolist(), "tau": tau.tolist(),
                    "dtau_dq": np.array(dq).tolist(), "dtau_dqd": np.array(dv).tolist(),
                    "tau_in": tau_in.tolist(), "qdd_forward": np.array(fwd).tolist()})

rows = []
for _ in range(60):
    qp = to_pin(sample_q())
    rows.append(pin.computeJointTorqueRegressor(model, data, qp, rng.uniform(-2, 2, model.nv),
                                                rng.uniform(-2, 2, model.nv)))
s = np.linalg.svd(np.vstack(rows), compute_uv=False)
rank = int(np.sum(s > 1e-8 * s[0]))
out = {"robot": model.name, "generator": f"Pinocchio {pin.__version__} (buildModelFromUrdf)",
       "urdf": os.path.basename(path), "joints": names, "nq": model.nv, "nv": model.nv,
       "gravity": model.gravity.linear.tolist(), "base_parameter_count": rank, "samples": samples}
name = os.path.splitext(os.path.basename(path))[0]
target = os.path.join(os.path.dirname(__file__), "urdf", name + ".json")
json.dump(out, open(target, "w"), indent=1)
print(target, names, "rank", rank)
