"""Inverse dynamics, the dynamic model's parameters, the torque columns of
``sample`` and the motors' duty, against independent truths: virtual work
with a Jacobian from finite differences of the numpy inverse kinematics
(reference.py), the arms' potential energy, differences of the arm
accelerations, and quadrature of finely sampled torques in numpy."""

from __future__ import annotations

import pickle

import numpy as np
import pytest
from reference import numpy_ik, random_poses

import rrss

ST = rrss.standard_move()
PICK, PLACE, LIFT = ST
G = 9.80665
# Every mass and inertia zero: a robot with the given ones alone.
WEIGHTLESS = {
    "platform_mass": 0.0,
    "platform_inertia": 0.0,
    "payload_mass": 0.0,
    "arm_mass": 0.0,
    "arm_inertia": 0.0,
    "fork_inertia": 0.0,
    "rod_mass": 0.0,
}
NO_ROTOR = {"rotor_inertia": 0.0}


def reachable(robot, rng, n):
    poses = random_poses(rng, n)
    _, ok, _ = numpy_ik(poses, robot.geometry, robot.limits)
    poses = poses[ok.all(axis=1)]
    _, _, par = robot.conditioning(poses)
    return poses[par >= 2 * robot.limits["min_parallel"]]


def numpy_jacobian(robot, pose, h=1e-6):
    """d alpha / d x at one pose by central differences of the numpy
    inverse kinematics (independent of rrss)."""
    g, lim = robot.geometry, robot.limits
    J = np.empty((4, 4))
    for k in range(4):
        e = np.zeros(4)
        e[k] = h
        a1, _, _ = numpy_ik(pose + e, g, lim)
        a0, _, _ = numpy_ik(pose - e, g, lim)
        J[:, k] = (a1[0] - a0[0]) / (2 * h)
    return J


def test_batch_equals_one_pose_at_a_time(rng):
    robot = rrss.Robot()
    poses = reachable(robot, rng, 400)[:50]
    vel = rng.uniform(-1, 1, poses.shape)
    acc = rng.uniform(-20, 20, poses.shape)
    arm, motor, speed = robot.inverse_dynamics(poses, vel, acc)
    assert arm.shape == motor.shape == speed.shape == poses.shape
    for i in range(len(poses)):
        one = robot.inverse_dynamics(poses[i], vel[i], acc[i])
        assert all(x.shape == (4,) for x in one)
        for batch, single in zip((arm, motor, speed), one):
            np.testing.assert_array_equal(batch[i], single)
    # A (4,) velocity is used for every row; defaults are zero (at rest).
    a1, _, _ = robot.inverse_dynamics(poses, vel[0])
    a2, _, _ = robot.inverse_dynamics(poses, np.tile(vel[0], (len(poses), 1)), np.zeros(poses.shape))
    np.testing.assert_array_equal(a1, a2)
    _, _, at_rest = robot.inverse_dynamics(poses)
    assert not at_rest.any()


def test_statics_payload_balances_gravity_by_virtual_work(rng):
    # Only a payload: at rest the arm torques hold its weight, J^T tau =
    # (0, 0, m g, 0) by virtual work (tau . alpha' = F . x', alpha' = J x').
    m = 0.7
    robot = rrss.Robot(bodies={**WEIGHTLESS, "payload_mass": m})
    gear = robot.drive["gear_ratio"]
    for pose in reachable(robot, rng, 300)[:20]:
        arm, motor, speed = robot.inverse_dynamics(pose)
        J = numpy_jacobian(robot, pose)
        np.testing.assert_allclose(J.T @ arm, [0.0, 0.0, m * G, 0.0], rtol=0, atol=1e-6 * m * G)
        # The motors see the arm torques through the gear.
        np.testing.assert_allclose(motor, arm / gear, rtol=1e-12)
        assert not speed.any()


def test_statics_arm_weight_is_the_slope_of_its_potential_energy(rng):
    # Only the arms: each holds its own weight, tau = dV/dalpha with
    # V = m g z_com = -m g c sin(alpha) (alpha positive down).
    m, c = 0.4, 0.08
    robot = rrss.Robot(bodies={**WEIGHTLESS, "arm_mass": m, "arm_com": c})
    poses = reachable(robot, rng, 300)[:50]
    q = robot.ik(poses)
    arm, _, _ = robot.inverse_dynamics(poses)
    np.testing.assert_allclose(arm, -m * G * c * np.cos(q), rtol=1e-12, atol=1e-15)


def test_a_moving_payload_needs_mass_times_acceleration(rng):
    # A point mass at the platform's centre: J^T tau = (m (r'' + g z), 0)
    # whatever the velocity (no rotational inertia, no other body).
    m = 0.5
    robot = rrss.Robot(bodies={**WEIGHTLESS, "payload_mass": m}, motor=NO_ROTOR)
    poses = reachable(robot, rng, 300)[:15]
    vel = rng.uniform(-1.5, 1.5, poses.shape)
    acc = rng.uniform(-30, 30, poses.shape)
    arm, motor, _ = robot.inverse_dynamics(poses, vel, acc)
    for i, pose in enumerate(poses):
        J = numpy_jacobian(robot, pose)
        want = m * np.array([acc[i, 0], acc[i, 1], acc[i, 2] + G, 0.0])
        np.testing.assert_allclose(J.T @ arm[i], want, rtol=0, atol=1e-6 * np.abs(want).max())
    np.testing.assert_allclose(motor, arm / robot.drive["gear_ratio"], rtol=1e-12)


def test_motor_torque_adds_rotor_inertia_and_friction(rng):
    # The documented model at the shaft: tau_m = tau / G + I_r G qdd +
    # b omega + tau_c sign(omega), omega = G qd.
    rotor, b, tc = 4e-5, 2e-3, 0.03
    robot = rrss.Robot(motor={"rotor_inertia": rotor, "viscous": b, "coulomb": tc})
    gear = robot.drive["gear_ratio"]
    poses = reachable(robot, rng, 300)[:40]
    vel = rng.uniform(-1, 1, poses.shape)
    acc = rng.uniform(-20, 20, poses.shape)
    arm, motor, speed = robot.inverse_dynamics(poses, vel, acc)
    _, qd, qdd = robot.joint_state(poses, vel, acc)
    np.testing.assert_allclose(speed, gear * qd, rtol=1e-12)
    want = arm / gear + rotor * gear * qdd + b * speed + tc * np.sign(speed)
    np.testing.assert_allclose(motor, want, rtol=1e-12, atol=1e-15)
    # The arm torque does not depend on the motor.
    arm0, _, _ = rrss.Robot().inverse_dynamics(poses, vel, acc)
    np.testing.assert_array_equal(arm, arm0)


def test_arm_motion_jerk_is_the_rate_of_the_arm_acceleration():
    # An analytic Cartesian path x(t) = x0 + A sin(w t): its jerk is exact,
    # the arms' jerk is the rate of change of joint_state's qdd.
    robot = rrss.Robot()
    x0 = np.array([0.02, -0.03, -0.44, 0.05])
    amp = np.array([0.03, 0.02, 0.015, 0.2])
    w = np.array([9.0, 11.0, 13.0, 7.0])
    t = np.linspace(0.0, 0.6, 41)[:, None]

    def state(t):
        return (
            x0 + amp * np.sin(w * t),
            amp * w * np.cos(w * t),
            -amp * w**2 * np.sin(w * t),
            -amp * w**3 * np.cos(w * t),
        )

    x, v, a, j = state(t)
    m = robot.arm_motion(x, v, a, j)
    assert set(m) == {"q", "qd", "qdd", "qddd", "arm_torque", "motor_torque", "motor_speed"}
    q, qd, qdd = robot.joint_state(x, v, a)
    arm, motor, speed = robot.inverse_dynamics(x, v, a)
    for key, want in (("q", q), ("qd", qd), ("qdd", qdd), ("arm_torque", arm), ("motor_torque", motor),
                      ("motor_speed", speed)):
        np.testing.assert_allclose(m[key], want, rtol=1e-12, atol=1e-12, err_msg=key)
    h = 1e-5
    _, _, up = robot.joint_state(*state(t + h)[:3])
    _, _, down = robot.joint_state(*state(t - h)[:3])
    np.testing.assert_allclose(m["qddd"], (up - down) / (2 * h), rtol=1e-5, atol=1e-4 * np.abs(m["qddd"]).max())
    one = robot.arm_motion(x[3], v[3], a[3], j[3])
    for key in m:
        np.testing.assert_array_equal(one[key], m[key][3])


def test_dynamic_model_keywords_and_robot_file():
    robot = rrss.Robot(bodies={"payload_mass": 0.5}, motor={"rated_torque": 2.0, "peak_torque": 6.0},
                       torque_max=5.0, qddd_max=30000.0)
    default = rrss.Robot()
    assert robot.bodies == {**default.bodies, "payload_mass": 0.5}
    assert robot.motor == {**default.motor, "rated_torque": 2.0, "peak_torque": 6.0}
    assert robot.arm_limits == {"qd_max": 15.0, "qdd_max": 150.0, "qddd_max": 30000.0, "torque_max": 5.0}
    assert default.arm_limits == {"qd_max": 15.0, "qdd_max": 150.0}
    # The robot file says the same, and reads back to an equal robot.
    text = robot.to_toml()
    assert "payload_mass = 0.5" in text and "rated_torque = 2.0" in text and "torque_max = 5.0" in text
    back = rrss.Robot.from_toml_str(text)
    assert back == robot and back.bodies == robot.bodies and back.motor == robot.motor
    assert pickle.loads(pickle.dumps(robot)) == robot
    assert robot != default
    assert "bodies={'payload_mass': 0.5}" in repr(robot) and "torque_max=5.0" in repr(robot)
    assert "bodies=" not in repr(default) and "motor=" not in repr(default)
    # The payload changes the torques, not the kinematics.
    arm, _, _ = robot.inverse_dynamics(PICK)
    arm0, _, _ = default.inverse_dynamics(PICK)
    assert not np.allclose(arm, arm0)
    np.testing.assert_array_equal(robot.ik(PICK), default.ik(PICK))
    file = rrss.Robot.from_toml_str("[motor]\nrated_torque = 1.5\n[bodies]\ngravity = 9.81\n")
    assert file.motor["rated_torque"] == 1.5 and file.bodies["gravity"] == 9.81


@pytest.fixture(scope="module")
def plan():
    return rrss.plan_gate(*ST, a_max=25.0, k_mix=0.73)


def test_sample_torque_columns_are_the_inverse_dynamics_of_the_samples(plan):
    robot = plan.robot
    s = plan.sample(1e-4, torques=True)
    assert set(s) == {"t", "pose", "velocity", "acceleration", "q", "qd", "qdd", "motor_torque", "arm_torque"}
    n = len(s["t"])
    assert s["motor_torque"].shape == s["arm_torque"].shape == (n, 4)
    arm, motor, _ = robot.inverse_dynamics(s["pose"], s["velocity"], s["acceleration"])
    np.testing.assert_array_equal(s["arm_torque"], arm)
    np.testing.assert_array_equal(s["motor_torque"], motor)
    # The other columns are those of a sample without torques.
    plain = plan.sample(1e-4)
    assert set(plain) == set(s) - {"motor_torque", "arm_torque"}
    for key, col in plain.items():
        np.testing.assert_array_equal(col, s[key], err_msg=key)
    # At the end the robot rests at the place pose: the holding torques.
    np.testing.assert_array_equal(s["motor_torque"][-1], robot.inverse_dynamics(PLACE)[1])


def test_sample_torques_in_drive_units_are_per_mille_of_the_rated_torque():
    robot = rrss.Robot.from_toml_str("[drive]\nsign = [1, -1, 1, -1]\ngear_ratio = 7.5\n[motor]\nrated_torque = 0.9\n")
    plan = rrss.plan_gate(*ST, a_max=25.0, k_mix=0.8, robot=robot)
    si = plan.sample(1e-3, torques=True)
    counts = plan.sample(1e-3, torques=True, units="counts")
    sign = np.array([1.0, -1.0, 1.0, -1.0])
    np.testing.assert_allclose(counts["motor_torque"], sign * 1000.0 * si["motor_torque"] / 0.9, rtol=1e-14, atol=1e-12)
    # The arm torque stays in N m; degrees change no torque.
    np.testing.assert_array_equal(counts["arm_torque"], si["arm_torque"])
    np.testing.assert_array_equal(plan.sample(1e-3, torques=True, units="deg")["motor_torque"], si["motor_torque"])
    np.testing.assert_array_equal(counts["q"], robot.to_counts(si["q"]))


def test_cycle_and_sequence_sample_torques(plan):
    back = rrss.plan_gate(PLACE, PICK, LIFT, a_max=25.0, k_mix=0.73)
    robot = plan.robot
    for path in (rrss.Cycle(plan, back, 0.05), rrss.Sequence([plan, back], [0.02, 0.0])):
        s = path.sample(5e-4, torques=True)
        arm, motor, _ = robot.inverse_dynamics(s["pose"], s["velocity"], s["acceleration"])
        np.testing.assert_array_equal(s["arm_torque"], arm)
        np.testing.assert_array_equal(s["motor_torque"], motor)


def test_every_plan_has_its_jerk_and_torque_peaks():
    # The constrained rule measures them only under their limits; the
    # binding measures them for every plan.
    for plan in (rrss.plan_gate(*ST, a_max=25.0), rrss.plan_gate(*ST, a_max=25.0, k_mix="entropy"),
                 rrss.plan_gate(*ST, a_max=25.0, k_mix=0.9), rrss.fastest_feasible(*ST, a_max=25.0).plan):
        p = plan.peaks
        assert p.qddd is not None and p.torque is not None
        dt = 2e-5
        s = plan.sample(dt, torques=True)
        sampled = np.abs(s["motor_torque"]).max(axis=0)
        # The peak is the supremum: the samples reach it, never beat it.
        assert sampled.max() <= p.torque * (1 + 1e-6)
        assert sampled[p.torque_chain - 1] == pytest.approx(p.torque, rel=1e-4)
        assert 0 <= p.torque_time <= plan.duration
        # The arm jerk by differences of the sampled accelerations.
        jerk = np.abs(np.diff(s["qdd"], axis=0) / dt).max()
        assert jerk <= p.qddd * (1 + 1e-6)
        # (Within 1 %: near a kink of the acceleration the difference
        # quotients average the jerk over a sample interval.)
        assert jerk >= 0.99 * p.qddd
        assert 0 <= p.qddd_time <= plan.duration and p.qddd_chain in (1, 2, 3, 4)


def trapezoid(y, t):
    return np.sum((y[1:] + y[:-1]) * np.diff(t, axis=0)[:, None] / 2, axis=0)


def test_motor_duty_of_a_plan_against_fine_sampling(plan):
    robot = plan.robot
    duty = plan.motor_duty()
    assert duty.duration == plan.duration
    s = plan.sample(1e-5, torques=True)
    tau, t = s["motor_torque"], s["t"]
    inside = t <= plan.duration
    np.testing.assert_allclose(duty.peak_torque, np.abs(tau).max(axis=0), rtol=1e-5)
    rms = np.sqrt(trapezoid(tau[inside] ** 2, t[inside]) / plan.duration)
    np.testing.assert_allclose(duty.rms_torque, rms, rtol=1e-4)
    np.testing.assert_allclose(duty.torque_squared, rms**2 * plan.duration, rtol=2e-4)
    gear = robot.drive["gear_ratio"]
    np.testing.assert_allclose(duty.peak_speed, gear * np.abs(s["qd"]).max(axis=0), rtol=1e-6)
    motor = robot.motor
    assert duty.motor == motor
    use = duty.use
    np.testing.assert_allclose(use["peak_torque"], duty.peak_torque / motor["peak_torque"], rtol=1e-15)
    np.testing.assert_allclose(use["rms_torque"], duty.rms_torque / motor["rated_torque"], rtol=1e-15)
    np.testing.assert_allclose(use["speed"], duty.peak_speed / motor["max_speed"], rtol=1e-15)
    for i in range(4):
        k = int(round(duty.peak_torque_time[i] / 1e-5))
        assert abs(tau[k, i]) == pytest.approx(duty.peak_torque[i], rel=1e-3)


def test_motor_duty_of_a_cycle_includes_holding_through_the_dwells(plan):
    back = rrss.plan_gate(PLACE, PICK, LIFT, a_max=25.0, k_mix=0.73)
    cycle = rrss.Cycle(plan, back, 0.3)
    duty = cycle.motor_duty()
    assert duty.duration == pytest.approx(cycle.duration, rel=1e-15)
    s = cycle.sample(1e-5, torques=True)
    inside = s["t"] <= cycle.duration
    rms = np.sqrt(trapezoid(s["motor_torque"][inside] ** 2, s["t"][inside]) / cycle.duration)
    np.testing.assert_allclose(duty.rms_torque, rms, rtol=1e-4)
    # The cycle's energy is the moves' plus holding at both ends through
    # the dwells (the torques at rest there).
    robot = cycle.robot
    hold = robot.inverse_dynamics(PICK)[1] ** 2 + robot.inverse_dynamics(PLACE)[1] ** 2
    for dwell in (0.3, 1000.0):
        d = rrss.Cycle(plan, back, dwell).motor_duty()
        want = plan.motor_duty().torque_squared + back.motor_duty().torque_squared + hold * dwell
        np.testing.assert_allclose(d.torque_squared, want, rtol=1e-12)
        np.testing.assert_allclose(d.rms_torque, np.sqrt(want / d.duration), rtol=1e-12)
        np.testing.assert_array_equal(d.peak_torque, np.maximum(plan.motor_duty().peak_torque, back.motor_duty().peak_torque))
