"""MuJoCo's model written from a quadbal model file is the same rigid body system: at random
states its mass matrix, bias forces, foot positions and foot Jacobians, mapped to the
project's coordinates, equal the generated dynamics to 1e-9 on every robot."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest

import quadbal
from conftest import random_states, rel
from quadbal.mujoco import ContactOptions, from_mujoco, to_mujoco, velocity_map, velocity_map_dot, write_mjcf
from quadbal.mujoco.mjcf import LEGS

ROBOTS = quadbal.robots()


def compiled(model):
    xml = write_mjcf(model, ContactOptions(friction=model.friction_coefficient))
    m = mujoco.MjModel.from_xml_string(xml)
    return m, mujoco.MjData(m)


@pytest.mark.parametrize("robot", ROBOTS)
def test_mujoco_dynamics_equal_the_generated(robot):
    model = quadbal.Model.builtin(robot)
    dyn = quadbal.Dynamics(model)
    m, d = compiled(model)
    assert (m.nq, m.nv, m.nu) == (19, 18, 12)
    sites = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{leg}_foot") for leg in LEGS]
    worst = {"M": 0.0, "h": 0.0, "feet": 0.0, "J": 0.0}
    for q, v in random_states(model, 200, seed=1):
        qpos, qvel = to_mujoco(q, v)
        d.qpos[:], d.qvel[:] = qpos, qvel
        mujoco.mj_forward(m, d)
        mm = np.zeros((18, 18))
        mujoco.mj_fullM(m, d, mm)
        t, td = velocity_map(q), velocity_map_dot(q, v)
        # Same kinetic energy and virtual work: M_q = T^T M T, h_q = T^T (h + M dT/dt v).
        worst["M"] = max(worst["M"], rel(t.T @ mm @ t, dyn.mass_matrix(q)))
        worst["h"] = max(worst["h"], rel(t.T @ (d.qfrc_bias + mm @ td @ v), dyn.nonlinear_effects(q, v)))
        feet = np.array([d.site_xpos[s] for s in sites])
        worst["feet"] = max(worst["feet"], rel(feet, dyn.foot_positions(q)))
        jac = np.zeros((12, 18))
        for i, s in enumerate(sites):
            jacp = np.zeros((3, 18))
            mujoco.mj_jacSite(m, d, jacp, None, s)
            jac[3 * i:3 * i + 3] = jacp @ t
        worst["J"] = max(worst["J"], rel(jac, dyn.foot_jacobians(q)))
    print(f"\n{robot}: worst relative error vs generated over 200 states: "
          + ", ".join(f"{k} {e:.1e}" for k, e in worst.items()))
    assert max(worst.values()) <= 1e-9, worst


def test_the_state_conversion_round_trips():
    rng = np.random.default_rng(4)
    for _ in range(200):
        q = rng.uniform(-1, 1, 18)
        q[3] = rng.uniform(-3, 3)
        q[4] = rng.uniform(-1.4, 1.4)
        q[5] = rng.uniform(-3, 3)
        v = rng.uniform(-2, 2, 18)
        qpos, qvel = to_mujoco(q, v)
        assert abs(np.linalg.norm(qpos[3:7]) - 1) < 1e-15
        q2, v2 = from_mujoco(qpos, qvel, yaw_near=q[3])
        np.testing.assert_allclose(q2, q, rtol=0, atol=1e-12)
        np.testing.assert_allclose(v2, v, rtol=0, atol=1e-11)


def test_the_velocity_map_is_the_time_derivative_of_the_quaternion():
    # qvel's angular part is the body-frame angular velocity: integrating the quaternion with
    # MuJoCo's own mj_integratePos over a small step matches the Euler angles moved by v dt.
    m, d = compiled(quadbal.Model.builtin("starleth"))
    rng = np.random.default_rng(9)
    for _ in range(20):
        q = quadbal.Model.builtin("starleth").nominal_q + rng.uniform(-0.3, 0.3, 18)
        v = rng.uniform(-1, 1, 18)
        qpos, qvel = to_mujoco(q, v)
        h = 1e-6
        mujoco.mj_integratePos(m, qpos, qvel, h)
        q_next, _ = from_mujoco(qpos, qvel, yaw_near=q[3])
        np.testing.assert_allclose((q_next - q) / h, v, rtol=0, atol=1e-5)


def test_a_massless_hip_has_no_body_and_its_joint_moves_to_the_thigh():
    model = quadbal.Model.builtin("starleth")
    hips = [link["mass"] for link in (leg["links"][0] for leg in json.loads(model.to_json())["legs"])]
    assert hips == [0.0] * 4
    m, _ = compiled(model)
    assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "LF_hip") == -1
    thigh = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "LF_thigh")
    haa = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "LF_HAA")
    hfe = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "LF_HFE")
    assert m.jnt_bodyid[haa] == m.jnt_bodyid[hfe] == thigh
    # The joints keep the project's order.
    names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(m.njnt)]
    assert names == ["root"] + [f"{leg}_{j}" for leg in LEGS for j in ("HAA", "HFE", "KFE")]


def test_point_feet_get_a_sphere_on_a_lowered_ground():
    model = quadbal.Model.builtin("starleth")
    xml = write_mjcf(model, ContactOptions(friction=0.25), ground_height=0.1)
    m = mujoco.MjModel.from_xml_string(xml)
    foot = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "LF_foot")
    ground = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "ground")
    assert m.geom_size[foot][0] == 0.01
    assert m.geom_pos[ground][2] == pytest.approx(0.09, abs=1e-15)
    assert m.geom_friction[foot][0] == 0.25
    go1 = quadbal.Model.builtin("go1")
    m = mujoco.MjModel.from_xml_string(write_mjcf(go1, ContactOptions(friction=0.5)))
    assert m.geom_size[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "RH_foot")][0] == 0.02
