"""The derived functions against Pinocchio, on a model built from the same parsed file."""

import numpy as np
import pinocchio as pin
import pytest

from quadbal_codegen.derive import N_BASE, NQ, contact_set_name, leg_coordinates

N_STATES = 60
TOL = 1e-9


def build_pinocchio(model):
    pm = pin.Model()
    pm.gravity = pin.Motion(np.array([0.0, 0.0, -model.gravity, 0.0, 0.0, 0.0]))
    parent = 0
    root = [pin.JointModelPX(), pin.JointModelPY(), pin.JointModelPZ(),
            pin.JointModelRZ(), pin.JointModelRY(), pin.JointModelRX()]
    names = ["PX", "PY", "PZ", "RZ", "RY", "RX"]
    for jm, name in zip(root, names):
        parent = pm.addJoint(parent, jm, pin.SE3.Identity(), name)
        if name != "RX":
            pm.appendBodyToJoint(parent, pin.Inertia.Zero(), pin.SE3.Identity())
    b = model.body.inertial
    pm.appendBodyToJoint(parent, pin.Inertia(b.mass, np.array(b.com), np.array(b.inertia)),
                         pin.SE3.Identity())
    body = parent
    feet = []
    aligned = {(1.0, 0.0, 0.0): pin.JointModelRX, (0.0, 1.0, 0.0): pin.JointModelRY,
               (0.0, 0.0, 1.0): pin.JointModelRZ}
    for leg in model.legs:
        parent = body
        for j in range(3):
            axis = tuple(float(x) for x in leg.axes[j])
            jm = aligned[axis]() if axis in aligned else pin.JointModelRevoluteUnaligned(np.array(axis))
            placement = pin.SE3(np.eye(3), np.array(leg.origins[j], dtype=float))
            parent = pm.addJoint(parent, jm, placement, f"{leg.name}_{j}")
            link = leg.links[j]
            pm.appendBodyToJoint(parent, pin.Inertia(link.mass, np.array(link.com), np.array(link.inertia)),
                                 pin.SE3.Identity())
        feet.append(pm.addFrame(pin.Frame(f"{leg.name}_foot", parent, 0,
                                          pin.SE3(np.eye(3), np.array(leg.foot, dtype=float)),
                                          pin.FrameType.OP_FRAME)))
    return pm, feet


def random_states(model, n, seed=1):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        q = np.zeros(NQ)
        q[0:3] = rng.uniform(-1.0, 1.0, 3)
        q[2] += 0.5
        q[3:6] = rng.uniform(-0.5, 0.5, 3)
        for l, leg in enumerate(model.legs):
            for j, (lo, hi) in enumerate(leg.position_limits):
                q[leg_coordinates(l)[j]] = rng.uniform(lo, hi)
        v = rng.standard_normal(NQ)
        yield q, v


def rel(a, b):
    return np.linalg.norm(np.asarray(a) - np.asarray(b)) / max(1.0, np.linalg.norm(b))


@pytest.fixture(scope="module")
def pin_model(model):
    return build_pinocchio(model)


def test_pinocchio_model_matches_dimensions(pin_model):
    pm, feet = pin_model
    assert pm.nq == NQ and pm.nv == NQ and len(feet) == 4


def test_against_pinocchio(model, functions, pin_model):
    compare(model, functions, pin_model, N_STATES)


def test_general_model_against_pinocchio(perturbed):
    model, functions = perturbed
    assert model.legs[0].axes[0][1] != 0.0 and model.legs[2].links[0].mass > 0
    compare(model, functions, build_pinocchio(model), 20)


def compare(model, functions, pin_model, n_states):
    pm, feet = pin_model
    data = pm.createData()
    worst = {}

    def check(name, ours, ref):
        e = rel(ours, ref)
        worst[name] = max(worst.get(name, 0.0), e)
        assert e < TOL, f"{name}: relative error {e:.3e}"

    for q, v in random_states(model, n_states):
        M = np.array(functions["mass_matrix"](q))
        Mp = pin.crba(pm, data, q)
        Mp = np.triu(Mp) + np.triu(Mp, 1).T
        check("mass_matrix", M, Mp)
        assert np.allclose(M, M.T, rtol=0, atol=1e-12)
        assert np.linalg.eigvalsh(M).min() > 0

        check("nonlinear_effects", np.array(functions["nonlinear_effects"](q, v)).ravel(),
              pin.rnea(pm, data, q, v, np.zeros(NQ)))
        check("nonlinear_effects_nle", np.array(functions["nonlinear_effects"](q, v)).ravel(),
              pin.nonLinearEffects(pm, data, q, v))
        check("gravity", np.array(functions["gravity"](q)).ravel(),
              pin.computeGeneralizedGravity(pm, data, q))

        pin.forwardKinematics(pm, data, q, v, np.zeros(NQ))
        pin.updateFramePlacements(pm, data)
        pin.computeJointJacobians(pm, data, q)
        P = np.array(functions["foot_positions"](q))
        J = np.array(functions["foot_jacobians"](q))
        jdv = np.array(functions["foot_jdot_v"](q, v)).ravel()
        dets = np.array(functions["leg_jacobian_determinants"](q)).ravel()
        for l, fid in enumerate(feet):
            check("foot_positions", P[:, l], data.oMf[fid].translation)
            Jp = pin.getFrameJacobian(pm, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
            check("foot_jacobians", J[3 * l:3 * l + 3], Jp)
            acc = pin.getFrameClassicalAcceleration(pm, data, fid, pin.LOCAL_WORLD_ALIGNED).linear
            check("foot_jdot_v", jdv[3 * l:3 * l + 3], acc)
            JL = Jp[:, leg_coordinates(l)]
            check("leg_jacobian_determinants", dets[l], np.linalg.det(JL))

        # the fused function, against Pinocchio too
        Mf, hf, Pf, Jf, detf = (np.array(x) for x in functions["all_terms"](q, v))
        check("all_terms: M", Mf, Mp)
        check("all_terms: h", hf.ravel(), pin.rnea(pm, data, q, v, np.zeros(NQ)))
        detf = detf.ravel()
        for l, fid in enumerate(feet):
            check("all_terms: foot positions", Pf[:, l], data.oMf[fid].translation)
            Jp = pin.getFrameJacobian(pm, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
            check("all_terms: foot Jacobians", Jf[3 * l:3 * l + 3], Jp)
            check("all_terms: det J_L", detf[l], np.linalg.det(Jp[:, leg_coordinates(l)]))

        # the fused tick functions, against Pinocchio: M, h and the feet as above; chi's stance
        # rows -J_L^-1 J_b; chidot v's stance rows -J_L^-1 a_foot, a_foot the classical foot
        # acceleration at qd = chi v_ind, qdd = 0 (the stance feet must not accelerate)
        Jp = [pin.getFrameJacobian(pm, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3] for fid in feet]
        for bits in TICK_SETS:
            name = contact_set_name(bits)
            Mt, ht, Pt, Jt, dett, chi, cdv = (np.array(x) for x in
                                               functions[f"tick_terms_{name}"](q, v))
            check("tick_terms: M", Mt, Mp)
            check("tick_terms: h", ht.ravel(), pin.rnea(pm, data, q, v, np.zeros(NQ)))
            ind = independent_coordinates(bits)
            v_ind = v[ind]
            qd = np.zeros(NQ)
            qd[ind] = v_ind
            stance = [l for l in range(len(feet)) if bits >> l & 1]
            for l in stance:
                JL, Jb = Jp[l][:, leg_coordinates(l)], Jp[l][:, :N_BASE]
                check("tick_terms: chi", chi[leg_coordinates(l), :N_BASE], -np.linalg.solve(JL, Jb))
                qd[leg_coordinates(l)] = chi[leg_coordinates(l)] @ v_ind
            pin.forwardKinematics(pm, data, q, qd, np.zeros(NQ))
            pin.updateFramePlacements(pm, data)
            for l, fid in enumerate(feet):
                check("tick_terms: foot positions", Pt[:, l], data.oMf[fid].translation)
                check("tick_terms: foot Jacobians", Jt[3 * l:3 * l + 3], Jp[l])
                check("tick_terms: det J_L", dett.ravel()[l],
                      np.linalg.det(Jp[l][:, leg_coordinates(l)]))
                rows = leg_coordinates(l)
                if l in stance:
                    a = pin.getFrameClassicalAcceleration(pm, data, fid,
                                                          pin.LOCAL_WORLD_ALIGNED).linear
                    check("tick_terms: chidot v", cdv.ravel()[rows],
                          -np.linalg.solve(Jp[l][:, rows], a))
                else:
                    assert not np.any(cdv.ravel()[rows])
            assert not np.any(cdv.ravel()[:N_BASE])
    print({k: f"{e:.1e}" for k, e in worst.items()})


#: The contact sets whose tick function ``compare`` checks: four, three, two diagonal feet,
#: one foot and none (the other sets are the same code with other legs).
TICK_SETS = (15, 7, 9, 2, 0)


def independent_coordinates(bits):
    """The body coordinates, then the swing legs' joints: v_ind's entries in v."""
    cols = list(range(N_BASE))
    for l in range(4):
        if not bits >> l & 1:
            cols.extend(leg_coordinates(l))
    return cols


def test_foot_jacobian_matches_computeFrameJacobian(model, functions, pin_model):
    pm, feet = pin_model
    data = pm.createData()
    for q, _ in random_states(model, 5, seed=7):
        J = np.array(functions["foot_jacobians"](q))
        for l, fid in enumerate(feet):
            Jp = pin.computeFrameJacobian(pm, data, q, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
            assert rel(J[3 * l:3 * l + 3], Jp) < TOL
            assert np.all(J[3 * l:3 * l + 3, N_BASE:][:, [c - N_BASE for c in range(N_BASE, NQ)
                                                         if c not in leg_coordinates(l)]] == 0)
