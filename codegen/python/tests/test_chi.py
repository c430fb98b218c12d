"""The contact maps: chi, chidot v_ind and chidot for all 16 contact sets (docs/method.md, section 3),
and the fused functions against the separate ones."""

import numpy as np
import pytest

from quadbal_codegen.derive import N_BASE, N_LEGS, NQ, contact_set_name, leg_coordinates

from test_pinocchio import random_states

SETS = range(1 << N_LEGS)


def independent(bits):
    cols = list(range(N_BASE))
    for l in range(N_LEGS):
        if not bits >> l & 1:
            cols.extend(leg_coordinates(l))
    return cols


def stance_rows(bits):
    return [3 * l + r for l in range(N_LEGS) if bits >> l & 1 for r in range(3)]


@pytest.fixture(scope="module")
def states(model):
    return list(random_states(model, 20, seed=3))


@pytest.fixture(scope="module")
def perturbed_states(perturbed):
    """Random states away from leg singularities (finite differences of chi need that)."""
    _, functions = perturbed
    dets = functions["leg_jacobian_determinants"]
    states = [s for s in random_states(perturbed[0], 40, seed=4)
              if np.abs(np.array(dets(s[0]))).min() > 2e-3]
    assert len(states) >= 10
    return states[:10]


@pytest.mark.parametrize("bits", [1, 6, 11, 15])
def test_general_model(bits, perturbed, perturbed_states):
    _, functions = perturbed
    test_chi_structure_and_constraint(bits, functions, perturbed_states)
    test_chidot_v_is_the_derivative_of_chi_along_qd(bits, functions, perturbed_states)


@pytest.mark.parametrize("bits", SETS)
def test_chi_structure_and_constraint(bits, functions, states):
    chi_f = functions[f"chi_{contact_set_name(bits)}"]
    ind = independent(bits)
    assert chi_f.size_out(0) == (NQ, len(ind))
    rows = stance_rows(bits)
    for q, _ in states:
        chi = np.array(chi_f(q))
        # identity on the body rows and on the swing legs' own columns
        for col, i in enumerate(ind):
            e = np.zeros(len(ind))
            e[col] = 1.0
            assert np.array_equal(chi[i], e)
        # stance legs' rows: only the body columns
        for l in range(N_LEGS):
            if bits >> l & 1:
                assert not np.any(chi[leg_coordinates(l), N_BASE:])
        J = np.array(functions["foot_jacobians"](q))
        if rows:
            Js = J[rows]
            assert np.linalg.norm(Js @ chi) < 1e-10 * max(1.0, np.linalg.norm(chi))
            # the forces drop out: chi^T J^T = 0
            assert np.linalg.norm(chi.T @ Js.T) < 1e-10 * max(1.0, np.linalg.norm(chi))


@pytest.mark.parametrize("bits", SETS)
def test_chidot_v_is_the_derivative_of_chi_along_qd(bits, functions, states):
    name = contact_set_name(bits)
    chi_f = functions[f"chi_{name}"]
    chidot_v_f = functions[f"chidot_v_{name}"]
    chidot_f = functions.get(f"chidot_{name}")
    n_ind = chi_f.size_out(0)[1]
    rng = np.random.default_rng(bits)
    h = 1e-6
    for q, _ in states[:10]:
        v_ind = rng.standard_normal(n_ind)
        qd = np.array(chi_f(q)) @ v_ind
        dchi = (np.array(chi_f(q + h * qd)) - np.array(chi_f(q - h * qd))) / (2 * h)
        ours = np.array(chidot_v_f(q, v_ind)).ravel()
        ref = dchi @ v_ind
        assert np.linalg.norm(ours - ref) <= 1e-6 * max(1.0, np.linalg.norm(ref)), bits
        if chidot_f is not None:
            chidot = np.array(chidot_f(q, v_ind))
            assert np.linalg.norm(chidot - dchi) <= 1e-6 * max(1.0, np.linalg.norm(dchi))
            assert np.allclose(chidot @ v_ind, ours, rtol=0, atol=1e-10 * max(1.0, np.linalg.norm(ours)))
            swing_or_body = [i for i in range(NQ) if i not in set(np.add(N_BASE, stance_rows(bits)))]
            assert not np.any(chidot[swing_or_body]) and not np.any(chidot[:, N_BASE:])
        assert not np.any(ours[[i for i in range(NQ) if i not in set(np.add(N_BASE, stance_rows(bits)))]])


#: The fused functions evaluate the same expressions as the separate ones (each part by the
#: formulation its own function kept); today they agree bit for bit. The tolerance, relative,
#: only leaves room for a CasADi whose CSE regroups an equal-valued subexpression; a different
#: formulation or a wrong output order would differ by far more.
FUSED_TOL = 1e-12


def close(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return np.abs(a - b).max(initial=0.0) <= FUSED_TOL * max(1.0, np.abs(b).max(initial=0.0))


@pytest.mark.parametrize("bits", SETS)
def test_contact_terms_equal_chi_and_chidot_v(bits, functions, states):
    name = contact_set_name(bits)
    fused = functions[f"contact_terms_{name}"]
    n_ind = functions[f"chi_{name}"].size_out(0)[1]
    rng = np.random.default_rng(100 + bits)
    for q, _ in states:
        v_ind = rng.standard_normal(n_ind)
        chi, chidot_v = fused(q, v_ind)
        assert close(chi, functions[f"chi_{name}"](q))
        assert close(chidot_v, functions[f"chidot_v_{name}"](q, v_ind))


def test_all_terms_equal_the_separate_functions(functions, perturbed, states):
    for fns in (functions, perturbed[1]):
        for q, v in states:
            M, h, P, J, det = fns["all_terms"](q, v)
            assert close(M, fns["mass_matrix"](q))
            assert close(h, fns["nonlinear_effects"](q, v))
            assert close(P, fns["foot_positions"](q))
            assert close(J, fns["foot_jacobians"](q))
            assert close(det, fns["leg_jacobian_determinants"](q))


@pytest.mark.parametrize("bits", SETS)
def test_tick_terms_equal_all_terms_and_contact_terms(bits, functions, perturbed, states):
    """The controller's one call per tick against the two it replaces, v_ind taken from v."""
    name = contact_set_name(bits)
    for fns in (functions, perturbed[1]):
        for q, v in states:
            out = fns[f"tick_terms_{name}"](q, v)
            v_ind = np.asarray(v).ravel()[independent(bits)]
            ref = list(fns["all_terms"](q, v)) + list(fns[f"contact_terms_{name}"](q, v_ind))
            assert len(out) == len(ref) == 7
            for a, b in zip(out, ref):
                assert close(a, b)


@pytest.fixture(scope="module")
def with_chidot(model):
    """``derive --with-chidot``: the chidot_<set> matrices the default build leaves out."""
    from quadbal_codegen.derive import derive

    return {s.name: s.function for s in derive(model, with_chidot=True).specs}


def test_chidot_matrices_only_with_the_option(functions, with_chidot, states):
    assert not any(n.startswith("chidot_stance") or n == "chidot_flight" for n in functions)
    for bits in SETS:
        assert f"chidot_{contact_set_name(bits)}" in with_chidot
    for bits in (1, 6, 11, 15):
        test_chidot_v_is_the_derivative_of_chi_along_qd(bits, with_chidot, states)


def test_chi_matches_a_dense_solve(functions, states):
    """chi's stance rows against -J_L^-1 J_b from the foot Jacobians, by numpy."""
    for q, _ in states:
        J = np.array(functions["foot_jacobians"](q))
        chi = np.array(functions["chi_stance_lf_rf_lh_rh"](q))
        for l in range(N_LEGS):
            Jl = J[3 * l:3 * l + 3]
            F = -np.linalg.solve(Jl[:, leg_coordinates(l)], Jl[:, :N_BASE])
            assert np.allclose(chi[leg_coordinates(l), :], F, rtol=1e-10, atol=1e-10)


def test_determinants_vanish_with_the_knee_straight(model, functions):
    q = np.zeros(NQ)
    q[2] = 0.5
    dets = np.array(functions["leg_jacobian_determinants"](q)).ravel()
    assert np.all(np.abs(dets) < 1e-14)
    q[[leg_coordinates(l)[2] for l in range(N_LEGS)]] = -1.0
    assert np.all(np.abs(np.array(functions["leg_jacobian_determinants"](q)).ravel()) > 1e-3)
