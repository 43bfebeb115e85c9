"""Error cases: every rejected value is an rrss.PlanError (a ValueError)
whose message names the bad argument; wrong Python types are TypeErrors
noting the argument; nothing crashes the interpreter."""

from __future__ import annotations

import math
import re
import subprocess
import sys

import numpy as np
import pytest

import rrss

NAN = math.nan
INF = math.inf
ST = rrss.standard_move()
PICK, PLACE, LIFT = ST
ROBOT = rrss.Robot()
PLAN = rrss.plan_gate(*ST, a_max=25.0, k_mix=0.8)
BACK = rrss.plan_gate(PLACE, PICK, LIFT, a_max=25.0, k_mix=0.8)
PROFILE = rrss.Law("345").plan(0.1, a_max=10.0)


def gate(**kw):
    kw.setdefault("a_max", 25.0)
    return lambda: rrss.plan_gate(*ST, **kw)


# (id, call, the argument the message must name, regex of the message)
CASES = [
    # Robot keywords: the core names the parameter, which is the keyword.
    ("r1<0", lambda: rrss.Robot(r1=-0.1), "r1", "greater than zero"),
    ("r2 nan", lambda: rrss.Robot(r2=NAN), "r2", "finite"),
    ("l1 0", lambda: rrss.Robot(l1=0.0), "l1", "greater than zero"),
    ("l2 inf", lambda: rrss.Robot(l2=INF), "l2", "finite"),
    ("l2<l1", lambda: rrss.Robot(l2=0.1), "l2", "longer than l1"),
    ("r2 too big", lambda: rrss.Robot(r2=1.0), "r2", "smaller than r1 \\+ l1"),
    ("zeta1 acute", lambda: rrss.Robot(zeta1=0.5), "zeta1", "obtuse"),
    ("zeta2", lambda: rrss.Robot(zeta2=2.0), "zeta2", "acute"),
    ("zeta3 nan", lambda: rrss.Robot(zeta3=NAN), "zeta3", "finite"),
    ("alpha_max<min", lambda: rrss.Robot(alpha_min=1.0, alpha_max=0.5), "alpha_max", "greater than alpha_min"),
    ("alpha_min nan", lambda: rrss.Robot(alpha_min=NAN), "alpha_min", "finite"),
    ("min_transmission", lambda: rrss.Robot(min_transmission=1.5), "min_transmission", r"\[0, 1\)"),
    ("min_parallel", lambda: rrss.Robot(min_parallel=-0.1), "min_parallel", r"\[0, 1\)"),
    ("work_plane_z", lambda: rrss.Robot(work_plane_z=0.1), "work_plane_z", "below"),
    ("branch", lambda: rrss.Robot(branch="up"), "branch", "elbow-out"),
    ("qd_max", lambda: rrss.Robot(qd_max=0.0), "qd_max", "greater than zero"),
    ("qdd_max", lambda: rrss.Robot(qdd_max=-1.0), "qdd_max", "greater than zero"),
    # Robot files: the message names the file and the table.key.
    ("toml missing", lambda: rrss.Robot.from_toml("/nonexistent/robot.toml"), "/nonexistent/robot.toml", "cannot read"),
    ("toml key", lambda: rrss.Robot.from_toml_str("[geometry]\nfoo = 1\n"), "geometry.foo", "unknown"),
    ("toml value", lambda: rrss.Robot.from_toml_str("[geometry]\nl1 = -1.0\n"), "geometry.l1", "greater than zero"),
    # Line and column from the TOML parser's spans.
    (
        "toml value located",
        lambda: rrss.Robot.from_toml_str("# robot\n[geometry]\n  l2 = 0.1\n"),
        r"^<string>:3:3: key `geometry\.l2`: ",
        "l2 must be longer than l1",
    ),
    ("toml type located", lambda: rrss.Robot.from_toml_str("[limits]\nbranch = 3\n"), r"^<string>:2:10: key `limits\.branch`", ""),
    ("toml syntax", lambda: rrss.Robot.from_toml_str("[geometry\n"), "geometry", r"^<string>:1:10: "),
    # Kinematics.
    ("ik shape", lambda: ROBOT.ik([0.0, 0.0, -0.45]), "pose", r"shape \(4,\) or \(N, 4\), got shape \(3,\)"),
    ("ik 3d", lambda: ROBOT.ik(np.zeros((2, 2, 4))), "pose", r"got shape \(2, 2, 4\)"),
    ("ik nan", lambda: ROBOT.ik([NAN, 0.0, -0.45, 0.0]), "pose", "finite"),
    ("ik unreachable", lambda: ROBOT.ik([0.0, 0.0, -2.0, 0.0]), "chain 1", "unreachable"),
    ("ik batch row", lambda: ROBOT.ik([[0.0, 0.0, -0.45, 0.0], [0.0, 0.0, -2.0, 0.0]]), r"pose\[1\]", "chain"),
    ("ik joint limit", lambda: rrss.Robot(alpha_max=0.1).ik([0.0, 0.0, -0.6, 0.0]), "chain", "joint limits"),
    ("fk shape", lambda: ROBOT.fk([0.1, 0.2]), "alpha", r"shape \(4,\)"),
    ("fk nan", lambda: ROBOT.fk([NAN, 0.0, 0.0, 0.0]), "alpha", "finite"),
    ("fk seed rows", lambda: ROBOT.fk(np.zeros((2, 4)), seed=np.zeros((3, 4))), "seed", "2 rows"),
    ("fk seed nan", lambda: ROBOT.fk(ROBOT.ik(PICK), seed=[NAN, 0, -0.45, 0]), "seed", "finite"),
    ("fk tolerance", lambda: ROBOT.fk(ROBOT.ik(PICK), tolerance=-1.0), "tolerance", "greater than zero"),
    ("fk max_iterations", lambda: ROBOT.fk(ROBOT.ik(PICK), max_iterations=-1), "max_iterations", r"\[0, "),
    ("fk no solution", lambda: ROBOT.fk([3.0, 3.0, 3.0, 3.0]), "forward kinematics", "converge"),
    ("jacobian inf", lambda: ROBOT.jacobian([0.0, 0.0, INF, 0.0]), "pose", "finite"),
    ("joint_state velocity", lambda: ROBOT.joint_state(PICK, [NAN, 0, 0, 0]), "velocity", "finite"),
    ("joint_state acceleration", lambda: ROBOT.joint_state(PICK, None, [0, INF, 0, 0]), "acceleration", "finite"),
    ("joint_state rows", lambda: ROBOT.joint_state(np.tile(PICK, (2, 1)), np.zeros((3, 4))), "velocity", "rows"),
    ("conditioning", lambda: ROBOT.conditioning([0.0, 0.0, -2.0, 0.0]), "chain 1", "unreachable"),
    # Laws and profiles.
    ("law name", lambda: rrss.Law("fast"), "name", '"345-corrected"'),
    ("lambda1 range", lambda: rrss.Law("345-corrected", lambda1=1.5), "lambda1", r"\[0, 1\]"),
    ("lambda1 nan", lambda: rrss.Law("345-corrected", lambda1=NAN), "lambda1", "finite"),
    ("lambda1 other law", lambda: rrss.Law("cycloidal", lambda1=0.5), "lambda1", "only"),
    ("distance<0", lambda: rrss.Law("345").plan(-1.0, a_max=1.0), "distance", "negative"),
    ("distance nan", lambda: rrss.Law("345").plan(NAN, a_max=1.0), "distance", "finite"),
    ("a_max 0", lambda: rrss.Law("345").plan(1.0, a_max=0.0), "a_max", "greater than zero"),
    ("duration<0", lambda: rrss.Law("345").plan(1.0, duration=-1.0), "duration", "negative"),
    ("duration 0", lambda: rrss.Law("345").plan(1.0, duration=0.0), "duration", "cannot be covered"),
    ("v_max 0", lambda: rrss.Law("345").plan(1.0, a_max=1.0, v_max=0.0), "v_max", "greater than zero"),
    ("a_max and duration", lambda: rrss.Law("345").plan(1.0, a_max=1.0, duration=1.0), "a_max or duration", ""),
    ("neither", lambda: rrss.Law("345").plan(1.0), "a_max or duration", "neither"),
    ("duration too short", lambda: rrss.Law("345-corrected").plan(1.0, duration=1.0, v_max=0.5), "duration", ""),
    ("evaluate nan", lambda: PROFILE.evaluate([0.0, NAN]), "t", "finite.*index 1"),
    # Gate moves.
    ("pick shape", lambda: rrss.plan_gate([0.0, 0.0, -0.45], PLACE, LIFT, a_max=25.0), "pick", r"shape \(4,\)"),
    ("place nan", lambda: rrss.plan_gate(PICK, [NAN, 0, -0.45, 0], LIFT, a_max=25.0), "place", "finite"),
    ("lift<0", lambda: rrss.plan_gate(PICK, PLACE, -0.01, a_max=25.0), "lift", "negative"),
    ("lift too low", lambda: rrss.plan_gate(PICK, PLACE + [0, 0, 0.1, 0], LIFT, a_max=25.0), "lift", "below"),
    ("gate a_max", gate(a_max=0.0), "a_max", "greater than zero"),
    ("gate a_max leg", gate(a_max=(25.0, 25.0, -1.0)), r"a_max\[2\]", "descent leg"),
    # The core names the leg (traverse.a_max), the binding the argument.
    (
        "gate a_max traverse",
        gate(a_max=(25.0, 0.0, 25.0)),
        r"^traverse\.a_max must be greater than zero",
        r"\(a_max\[1\], the traverse leg\)$",
    ),
    ("gate a_max lift nan", gate(a_max=(NAN, 25.0, 25.0)), r"^lift\.a_max must be finite", r"a_max\[0\]"),
    ("gate a_max length", gate(a_max=(25.0, 25.0)), "a_max", "three numbers"),
    ("gate v_max leg", gate(v_max=(None, -2.0, None)), r"v_max\[1\]", "traverse leg"),
    ("gate v_max descent", gate(v_max=(None, None, 0.0)), r"^descent\.v_max must be greater than zero", r"v_max\[2\]"),
    ("gate v_max length", gate(v_max=(1.0,)), "v_max", "three"),
    ("gate law", gate(law="fast"), "law", "name must be one of"),
    ("gate law length", gate(law=("345", "345")), "law", "sequence of three"),
    ("rotation_a_max", gate(rotation_a_max=0.0), "rotation_a_max", "greater than zero"),
    ("rotation_v_max", gate(rotation_v_max=-1.0), "rotation_v_max", "greater than zero"),
    ("k_mix > 1", gate(k_mix=1.5), "k_mix", "exceed 1"),
    ("k_mix < min", gate(a_max=(1.0, 1000.0, 1.0), k_mix=0.0), "k_mix", "lower bound"),
    ("k_mix nan", gate(k_mix=NAN), "k_mix", "finite"),
    ("k_mix mode", gate(k_mix="fast"), "k_mix", '"entropy"'),
    ("gate qd_max", gate(qd_max=0.0), "qd_max", "greater than zero"),
    ("gate qdd_max", gate(qdd_max=-1.0), "qdd_max", "greater than zero"),
    ("z_min nan", gate(z_min=NAN), "z_min", "finite"),
    ("radius<0", gate(z_min=-0.43, radius=-1.0), "radius", "negative"),
    ("radius alone", gate(radius=0.01), "radius", "z_min"),
    ("dk 0", gate(k_mix="entropy", dk=0.0), "dk", "greater than zero"),
    ("dk > 1", gate(k_mix="entropy", dk=2.0), "dk", "exceed 1"),
    ("dk tiny", gate(k_mix="constrained", dk=1e-9), "dk", "too small"),
    ("infeasible qdd", gate(qdd_max=1.0), "acceleration limit", r"\(qdd_max\) violated"),
    ("infeasible qd", gate(qd_max=0.01), "velocity limit", r"\(qd_max\) violated"),
    ("infeasible clearance", gate(z_min=-0.3), "clearance", r"\(z_min\) violated"),
    (
        "path unreachable",
        lambda: rrss.plan_gate([-0.5, 0, -0.45, 0], [0.5, 0, -0.45, 0], LIFT, a_max=25.0, k_mix=1.0),
        "chain",
        "",
    ),
    ("sweep dk", lambda: rrss.sweep_kmix(*ST, a_max=25.0, dk=-0.1), "dk", "greater than zero"),
    ("sweep a_max", lambda: rrss.sweep_kmix(*ST, a_max=NAN), "a_max", "finite"),
    ("fastest qdd_max", lambda: rrss.fastest_feasible(*ST, a_max=25.0, qdd_max=0.0), "qdd_max", "greater than zero"),
    ("fastest k_mix", lambda: rrss.fastest_feasible(*ST, a_max=25.0, k_mix=2.0), "k_mix", "exceed 1"),
    ("fastest a_max", lambda: rrss.fastest_feasible(*ST, a_max=NAN), r"a_max\[0\]", "finite"),
    ("fastest a_max leg", lambda: rrss.fastest_feasible(*ST, a_max=(25.0, 25.0, 0.0)), r"^descent\.a_max", r"a_max\[2\]"),
    ("sample dt 0", lambda: PLAN.sample(0.0), "dt", "greater than zero"),
    ("sample dt<0", lambda: PLAN.sample(-1e-3), "dt", "greater than zero"),
    ("sample dt nan", lambda: PLAN.sample(NAN), "dt", "finite"),
    ("sample dt tiny", lambda: PLAN.sample(1e-12), "dt", "too small"),
    ("gate evaluate", lambda: PLAN.evaluate([INF]), "t", "finite"),
    ("standard_move", lambda: rrss.standard_move(NAN), "work_plane_z", "finite"),
    ("gate law count", gate(law=("345", "345")), "law", r"\(got 2 items\)"),
    # Issue 19, item 16: the pick and place poses go through the robot's
    # reachability test first, so an unreachable end is named with its
    # chain, not blamed on a limit of the k_mix rule.
    ("place unreachable", lambda: rrss.plan_gate(PICK, [0.5, 0, -0.45, 0], LIFT, a_max=25.0), r"^place \(0\.5, 0, -0\.45, 0\)", "unreachable by chain 2"),
    ("pick unreachable", lambda: rrss.plan_gate([0.5, 0, -0.45, 0], PLACE, LIFT, a_max=25.0), r"^pick \(0\.5, 0, -0\.45, 0\)", "unreachable by chain"),
    ("pick joint limit", lambda: rrss.plan_gate(PICK, PLACE, LIFT, a_max=25.0, robot=rrss.Robot(alpha_max=0.5)), r"^pick ", "joint limits"),
    ("place singular", lambda: rrss.plan_gate(PICK, [0.0, 0.0, -0.2, 0.0], 0.0, a_max=25.0, k_mix=1.0), r"^place ", "chain"),
    ("sweep place", lambda: rrss.sweep_kmix(PICK, [0.5, 0, -0.45, 0], LIFT, a_max=25.0), r"^place ", "chain 2"),
    ("fastest pick", lambda: rrss.fastest_feasible([0.5, 0, -0.45, 0], PLACE, LIFT, a_max=25.0), r"^pick ", "chain 2"),
    # A path that leaves the arms' angle range on the way (lift 0.5 m):
    # the message says where, and why, not only the limit of the rule.
    (
        "lift leaves the range",
        lambda: rrss.plan_gate(PICK, PLACE, 0.5, a_max=25.0),
        r"on the unblended gate \(k_mix = 1\) the path first fails at t = 0\.\d+ s, pose \(-0\.15, 0, -0\.2\d+, 0\)",
        r"arm angle of chain \d outside the joint limits$",
    ),
    (
        "lift leaves the range, fixed k_mix",
        lambda: rrss.plan_gate(PICK, PLACE, 0.5, a_max=25.0, k_mix=0.8),
        r"^arm angle of chain \d outside the joint limits; on the unblended gate",
        r"pose \(-0\.15, 0, -0\.2\d+, 0\)$",
    ),
    ("lift leaves the range, sweep", lambda: rrss.sweep_kmix(PICK, PLACE, 0.5, a_max=25.0), "joint limits", r"first fails at t = "),
    ("lift leaves the range, entropy", lambda: rrss.plan_gate(PICK, PLACE, 0.5, a_max=25.0, k_mix="entropy"), "joint limits", "first fails"),
    ("lift leaves the range, fastest", lambda: rrss.fastest_feasible(PICK, PLACE, 0.5, a_max=25.0), "joint limits", "first fails"),
    # Item 20: limits outside the core's working range are refused by the
    # core, naming the argument; plans longer than rrss.MAX_DURATION are
    # refused, naming the limit that makes them so long.
    ("a_max tiny", gate(a_max=1e-300, k_mix=1.0), r"lift\.a_max is outside the working range", r"\(a_max\[0\], the lift leg\)$"),
    ("a_max tiny, constrained", gate(a_max=1e-300), r"working range", r"\(a_max\[0\], the lift leg\)$"),
    ("a_max tiny traverse", gate(a_max=(25.0, 1e-300, 25.0), k_mix=1.0), r"traverse\.a_max is outside the working range", r"\(a_max\[1\], the traverse leg\)$"),
    ("v_max tiny", gate(v_max=1e-9, k_mix=1.0), r"lift\.v_max is too small", r"\(v_max\[0\], the lift leg\)$"),
    ("rotation_a_max tiny", lambda: rrss.plan_gate(PICK, PLACE + [0, 0, 0, 0.2], LIFT, a_max=25.0, rotation_a_max=1e-300, k_mix=1.0), r"^rotation_a_max is outside the working range", "accelerations"),
    ("sweep a_max tiny", lambda: rrss.sweep_kmix(*ST, a_max=1e-300), "working range", r"\(a_max\[0\], the lift leg\)$"),
    ("fastest a_max tiny", lambda: rrss.fastest_feasible(*ST, a_max=1e-300), "working range", r"\(a_max\[0\], the lift leg\)$"),
    ("law a_max tiny", lambda: rrss.Law("345").plan(0.1, a_max=1e-300), r"^a_max is outside the working range", "accelerations"),
    ("law v_max tiny", lambda: rrss.Law("345-corrected").plan(0.1, a_max=1.0, v_max=1e-9), r"^v_max = 1e-9", "MAX_DURATION"),
    ("law duration long", lambda: rrss.Law("345").plan(0.1, duration=1e7), r"^duration must not exceed rrss\.MAX_DURATION", r"got 1e7 s"),
    ("cycle dwell long", lambda: rrss.Cycle(PLAN, BACK, 1e7), r"^dwell = 1e7: the cycle would take", "MAX_DURATION"),
    ("sequence dwell long", lambda: rrss.Sequence([PLAN], 2e6), r"^dwell: the sequence would take", "MAX_DURATION"),
    # Dynamics, jerk and torque limits, the bound, the fastest move and
    # cycle: the new arguments are named like the others.
    ("motor key", lambda: rrss.Robot(motor={"torque": 1.0}), r'motor\["torque"\]', '"rated_torque"'),
    ("bodies key", lambda: rrss.Robot(bodies={"mass": 1.0}), r'bodies\["mass"\]', '"payload_mass"'),
    ("motor rated", lambda: rrss.Robot(motor={"rated_torque": -1.0}), r"^motor: rated_torque", "greater than zero"),
    ("motor peak<rated", lambda: rrss.Robot(motor={"peak_torque": 1.0}), r"^motor: peak_torque", "rated_torque"),
    ("bodies share", lambda: rrss.Robot(bodies={"rod_platform_share": 2.0}), r"^bodies: rod_platform_share", r"\[0, 1\]"),
    ("bodies mass nan", lambda: rrss.Robot(bodies={"payload_mass": NAN}), r"^bodies: payload_mass", "finite"),
    ("Robot torque_max", lambda: rrss.Robot(torque_max=0.0), "torque_max", "greater than zero"),
    ("Robot qddd_max", lambda: rrss.Robot(qddd_max=-1.0), "qddd_max", "greater than zero"),
    ("toml torque_max", lambda: rrss.Robot.from_toml_str("[arm_limits]\ntorque_max = -1\n"), "arm_limits.torque_max", "greater than zero"),
    ("toml motor", lambda: rrss.Robot.from_toml_str("[motor]\nmax_speed = 0\n"), "motor.max_speed", "greater than zero"),
    ("inverse_dynamics unreachable", lambda: ROBOT.inverse_dynamics([[0, 0, -0.45, 0], [0, 0, -2.0, 0]]), r"pose\[1\]", "chain"),
    ("inverse_dynamics velocity rows", lambda: ROBOT.inverse_dynamics(np.zeros((2, 4)) + PICK, np.zeros((3, 4))), "velocity", "2 rows"),
    ("inverse_dynamics nan", lambda: ROBOT.inverse_dynamics(PICK, [0, 0, 0, 0], [0, NAN, 0, 0]), "acceleration", "finite"),
    ("arm_motion jerk shape", lambda: ROBOT.arm_motion(PICK, jerk=[0, 0, 0]), "jerk", r"shape \(4,\)"),
    ("gate qddd_max", gate(qddd_max=0.0), "qddd_max", "greater than zero"),
    ("gate torque_max", gate(torque_max=NAN), "torque_max", "finite"),
    ("gate torque infeasible", gate(torque_max=0.05), r"motor torque limit \(torque_max\)", "violated"),
    ("fastest torque_max", lambda: rrss.fastest_feasible(*ST, a_max=25.0, torque_max=-1.0), "torque_max", "greater than zero"),
    ("fastest qddd_max", lambda: rrss.fastest_feasible(*ST, a_max=25.0, qddd_max=INF), "qddd_max", "finite"),
    ("fastest torque below weight", lambda: rrss.fastest_feasible(*ST, a_max=25.0, torque_max=0.05), "torque_max", "holds the robot"),
    ("fastest_move accelerations", lambda: rrss.fastest_move(*ST, a_max=25.0, accelerations="each"), "accelerations", r'"per-leg" \(got "each"\)'),
    ("fastest_move qd_max", lambda: rrss.fastest_move(*ST, a_max=25.0, qd_max=0.0), "qd_max", "greater than zero"),
    ("fastest_move torque_max", lambda: rrss.fastest_move(*ST, a_max=25.0, torque_max=0.05), "torque_max", ""),
    ("fastest_move radius", lambda: rrss.fastest_move(*ST, a_max=25.0, radius=0.01), "radius", "z_min"),
    ("fastest_move clearance", lambda: rrss.fastest_move(*ST, a_max=25.0, z_min=-0.3), "clearance", r"\(z_min\)"),
    ("fastest_move a_max", lambda: rrss.fastest_move(*ST, a_max=(25.0, 0.0, 25.0)), r"a_max\[1\]", "greater than zero"),
    ("fastest_move place", lambda: rrss.fastest_move(PICK, [0.5, 0, -0.45, 0], LIFT, a_max=25.0), r"^place ", "chain 2"),
    ("fastest_move a_max tiny", lambda: rrss.fastest_move(*ST, a_max=1e-300), "working range", r"\(a_max\[0\], the lift leg\)$"),
    ("sample torques positions_only", lambda: PLAN.sample(1e-3, positions_only=True, torques=True), "torques", "positions_only"),
    ("cycle sample torques positions_only", lambda: rrss.Cycle(PLAN, BACK).sample(1e-3, positions_only=True, torques=True), "torques", ""),
    ("bound nodes", lambda: PLAN.time_optimal(nodes=5), "nodes", r"at least \d+"),
    ("bound nodes negative", lambda: PLAN.time_optimal(nodes=-1), "nodes", "negative"),
    ("bound nodes huge", lambda: PLAN.time_optimal(nodes=10**7), "nodes", "exceed"),
    ("bound torque", lambda: PLAN.time_optimal(torque_max=0.01), r"^torque_max = 0\.01", "weight alone"),
    ("bound qd_max", lambda: PLAN.time_optimal(qd_max=-1.0), "qd_max", "greater than zero"),
    ("bound sample dt", lambda: PLAN.time_optimal().sample(0.0), "dt", "greater than zero"),
    ("bound evaluate", lambda: PLAN.time_optimal().evaluate([NAN]), "t", "finite"),
    ("cycle fastest rms", lambda: rrss.Cycle.fastest(*ST, a_max=25.0, dwell=1.0, torque_rms_max=0.001), "torque_rms_max", "holding"),
    ("cycle fastest rms<0", lambda: rrss.Cycle.fastest(*ST, a_max=25.0, torque_rms_max=-1.0), "torque_rms_max", "greater than zero"),
    ("cycle fastest dwell", lambda: rrss.Cycle.fastest(*ST, a_max=25.0, dwell=-1.0), "dwell", "negative"),
    ("cycle fastest k_mix", lambda: rrss.Cycle.fastest(*ST, a_max=25.0, k_mix=1.5), "k_mix", "exceed 1"),
    ("cycle fastest pick", lambda: rrss.Cycle.fastest([0.5, 0, -0.45, 0], PLACE, LIFT, a_max=25.0), r"^pick ", "chain"),
    ("units", lambda: PLAN.sample(1e-3, units="steps"), "units", r'"counts" \(got "steps"\)'),
    ("to_counts nan", lambda: ROBOT.to_counts([[0, 0, 0, 0], [0, NAN, 0, 0]]), r"alpha", r"finite.*alpha\[1\]"),
    ("from_counts inf", lambda: ROBOT.from_counts([0, INF, 0, 0]), r"counts", "finite"),
]


@pytest.mark.parametrize("call,name,pattern", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_plan_error_names_the_argument(call, name, pattern):
    with pytest.raises(rrss.PlanError) as err:
        call()
    assert isinstance(err.value, ValueError)
    message = str(err.value)
    assert re.search(name, message), f"{name!r} not named in {message!r}"
    if pattern:
        assert re.search(pattern, message), f"{pattern!r} not in {message!r}"


def test_plan_error_is_a_value_error():
    assert issubclass(rrss.PlanError, ValueError)
    assert rrss.PlanError.__module__ == "rrss"
    with pytest.raises(ValueError):
        rrss.Robot(l1=-1.0)


# Item 20: a wrong Python type is a TypeError naming the argument (in the
# message, or for a number in a keyword in the note pyo3 adds: "while
# processing 'a_max'"), never a value taken by conversion (True as 1.0,
# the text "0.1" as 0.1) or a PlanError.
TYPE_CASES = [
    ("Robot l1 text", lambda: rrss.Robot(l1="long"), "l1"),
    ("Robot l1 True", lambda: rrss.Robot(l1=True), "l1"),
    ("Robot qdd_max numpy bool", lambda: rrss.Robot(qdd_max=np.True_), "qdd_max"),
    ("Law name", lambda: rrss.Law(3), "name"),
    ("Law lambda1 True", lambda: rrss.Law("345-corrected", lambda1=True), "lambda1"),
    ("plan distance", lambda: rrss.Law("345").plan("far", a_max=1.0), "distance"),
    ("plan a_max True", lambda: rrss.Law("345").plan(0.1, a_max=True), "a_max"),
    ("plan duration text", lambda: rrss.Law("345").plan(0.1, duration="1"), "duration"),
    ("evaluate text", lambda: PROFILE.evaluate("0.1"), "t"),
    ("evaluate text list", lambda: PROFILE.evaluate(["0.1", "0.2"]), "t"),
    ("evaluate None", lambda: PROFILE.evaluate(None), "t"),
    ("evaluate bools", lambda: PROFILE.evaluate(np.array([True, False])), "t"),
    ("evaluate objects", lambda: PROFILE.evaluate([0.1, None]), "t"),
    ("evaluate complex", lambda: PROFILE.evaluate(np.array([0.1j])), "t"),
    ("ik text", lambda: ROBOT.ik("abc"), "pose"),
    ("ik complex", lambda: ROBOT.ik(np.array([0, 0, -0.45, 0], dtype=complex)), "pose"),
    ("ik bool", lambda: ROBOT.ik([True, False, True, False]), "pose"),
    ("fk tolerance True", lambda: ROBOT.fk(ROBOT.ik(PICK), tolerance=True), "tolerance"),
    ("fk max_iterations True", lambda: ROBOT.fk(ROBOT.ik(PICK), max_iterations=True), "max_iterations"),
    ("to_counts text", lambda: ROBOT.to_counts("0"), "alpha"),
    ("gate pick None", lambda: rrss.plan_gate(None, PLACE, LIFT, a_max=25.0), "pick"),
    ("gate place text", lambda: rrss.plan_gate(PICK, "here", LIFT, a_max=25.0), "place"),
    ("gate lift", lambda: rrss.plan_gate(PICK, PLACE, "high", a_max=25.0), "lift"),
    ("gate lift True", lambda: rrss.plan_gate(PICK, PLACE, True, a_max=25.0), "lift"),
    ("gate a_max True", gate(a_max=True), "a_max"),
    ("gate a_max text", gate(a_max="25"), "a_max"),
    ("gate a_max None", gate(a_max=None), "a_max"),
    ("gate a_max leg True", gate(a_max=(25.0, True, 25.0)), r"a_max\[1\]"),
    ("gate v_max leg text", gate(v_max=(None, "1", None)), r"v_max\[1\]"),
    ("gate law type", gate(law=3), "law"),
    ("gate law leg type", gate(law=("345", 3, "345")), "law"),
    ("gate k_mix list", gate(k_mix=[1.0]), "k_mix"),
    ("gate k_mix True", gate(k_mix=True), "k_mix"),
    ("gate qdd_max True", gate(qdd_max=True), "qdd_max"),
    ("gate dk True", gate(k_mix="entropy", dk=True), "dk"),
    ("gate robot", gate(robot="robot"), "robot"),
    ("sweep lift None", lambda: rrss.sweep_kmix(PICK, PLACE, None, a_max=25.0), "lift"),
    ("fastest k_mix True", lambda: rrss.fastest_feasible(*ST, a_max=25.0, k_mix=True), "k_mix"),
    ("sample dt text", lambda: PLAN.sample("fast"), "dt"),
    ("sample dt True", lambda: PLAN.sample(True), "dt"),
    ("sample units", lambda: PLAN.sample(1e-3, units=1), "units"),
    ("cycle dwell True", lambda: rrss.Cycle(PLAN, BACK, True), "dwell"),
    ("sequence dwell text", lambda: rrss.Sequence([PLAN], "x"), "dwell"),
    ("sequence dwell True", lambda: rrss.Sequence([PLAN], [True]), "dwell"),
    ("standard_move True", lambda: rrss.standard_move(True), "work_plane_z"),
    ("Robot motor type", lambda: rrss.Robot(motor=3.0), "motor"),
    ("Robot motor value", lambda: rrss.Robot(motor={"rated_torque": "2"}), "rated_torque"),
    ("Robot bodies value True", lambda: rrss.Robot(bodies={"payload_mass": True}), "payload_mass"),
    ("Robot bodies key type", lambda: rrss.Robot(bodies={1: 2.0}), "bodies"),
    ("Robot torque_max text", lambda: rrss.Robot(torque_max="3"), "torque_max"),
    ("inverse_dynamics text", lambda: ROBOT.inverse_dynamics("abc"), "pose"),
    ("arm_motion jerk None list", lambda: ROBOT.arm_motion(PICK, jerk=[None] * 4), "jerk"),
    ("gate torque_max True", gate(torque_max=True), "torque_max"),
    ("fastest qddd_max text", lambda: rrss.fastest_feasible(*ST, a_max=25.0, qddd_max="1"), "qddd_max"),
    ("fastest_move accelerations type", lambda: rrss.fastest_move(*ST, a_max=25.0, accelerations=2), "accelerations"),
    ("fastest_move z_min True", lambda: rrss.fastest_move(*ST, a_max=25.0, z_min=True), "z_min"),
    ("sample torques text", lambda: PLAN.sample(1e-3, torques="yes"), "torques"),
    ("bound nodes float", lambda: PLAN.time_optimal(nodes=100.5), "nodes"),
    ("bound nodes True", lambda: PLAN.time_optimal(nodes=True), "nodes"),
    ("bound torque_max text", lambda: PLAN.time_optimal(torque_max="1"), "torque_max"),
    ("cycle fastest dwell True", lambda: rrss.Cycle.fastest(*ST, a_max=25.0, dwell=True), "dwell"),
]


@pytest.mark.parametrize("call,name", [c[1:] for c in TYPE_CASES], ids=[c[0] for c in TYPE_CASES])
def test_wrong_types_are_type_errors_naming_the_argument(call, name):
    with pytest.raises(TypeError) as err:
        call()
    assert not isinstance(err.value, ValueError)
    if sys.version_info >= (3, 11):  # exception notes (PEP 678), added by pyo3
        notes = " ".join(getattr(err.value, "__notes__", []))
        assert re.search(name, str(err.value) + notes), f"{name!r} not named in {err.value!r} {notes!r}"


def test_numbers_of_any_real_type_are_taken():
    # ints, numpy floats and ints, and 0-d arrays are numbers; only
    # booleans and text are refused.
    for a in (25, np.float64(25.0), np.float32(25.0), np.int64(25), np.array(25.0)):
        assert rrss.plan_gate(*ST, a_max=a, k_mix=0.8) == PLAN
    assert PROFILE.evaluate(np.int32(0)) == PROFILE.evaluate(0.0)
    np.testing.assert_array_equal(ROBOT.ik(np.array(PICK, dtype=np.float32)), ROBOT.ik(PICK.astype(np.float32)))


BAD = [NAN, INF, -INF, -1.0, 0.0, 1e308, -1e308, 1e-300, "x", None, [], [1.0], [[NAN] * 4], np.zeros((0, 4)), np.zeros(4), object()]


def calls(value):
    v = value
    yield lambda: rrss.Robot(l1=v)
    yield lambda: rrss.Robot(work_plane_z=v)
    yield lambda: ROBOT.ik(v)
    yield lambda: ROBOT.fk(v)
    yield lambda: ROBOT.fk(ROBOT.ik(PICK), seed=v)
    yield lambda: ROBOT.fk(ROBOT.ik(PICK), tolerance=v)
    yield lambda: ROBOT.jacobian(v)
    yield lambda: ROBOT.joint_state(PICK, v, v)
    yield lambda: ROBOT.conditioning(v)
    yield lambda: rrss.Law("345-corrected", lambda1=v)
    yield lambda: rrss.Law("345").plan(v, a_max=1.0)
    yield lambda: rrss.Law("345").plan(0.1, a_max=v)
    yield lambda: rrss.Law("345-corrected").plan(0.1, duration=v, v_max=v)
    yield lambda: PROFILE.evaluate(v)
    yield lambda: rrss.plan_gate(v, PLACE, LIFT, a_max=25.0)
    yield lambda: rrss.plan_gate(*ST, a_max=v, k_mix=1.0)
    yield lambda: rrss.plan_gate(*ST, a_max=25.0, k_mix=v)
    yield lambda: rrss.plan_gate(*ST, a_max=25.0, v_max=v, k_mix=1.0)
    yield lambda: rrss.plan_gate(*ST, a_max=25.0, law=v, k_mix=1.0)
    yield lambda: rrss.plan_gate(*ST, a_max=25.0, qdd_max=v)
    yield lambda: rrss.plan_gate(*ST, a_max=25.0, z_min=v, radius=v)
    yield lambda: rrss.sweep_kmix(*ST, a_max=25.0, dk=v)
    yield lambda: rrss.fastest_feasible(*ST, a_max=v)
    yield lambda: rrss.fastest_feasible(*ST, a_max=25.0, k_mix=v, qd_max=v)
    yield lambda: PLAN.sample(v)
    yield lambda: PLAN.evaluate(v)
    yield lambda: rrss.standard_move(v)
    yield lambda: rrss.Robot(torque_max=v, qddd_max=v)
    yield lambda: rrss.Robot(motor={"rated_torque": v}, bodies={"gravity": v})
    yield lambda: rrss.Robot(motor=v)
    yield lambda: ROBOT.inverse_dynamics(v)
    yield lambda: ROBOT.inverse_dynamics(PICK, v, v)
    yield lambda: ROBOT.arm_motion(PICK, v, v, v)
    yield lambda: rrss.plan_gate(*ST, a_max=25.0, qddd_max=v, torque_max=v)
    yield lambda: rrss.fastest_feasible(*ST, a_max=25.0, torque_max=v)
    yield lambda: rrss.fastest_move(*ST, a_max=v)
    yield lambda: rrss.fastest_move(*ST, a_max=25.0, torque_max=v, qddd_max=v)
    yield lambda: PLAN.sample(v, torques=True)
    yield lambda: PLAN.time_optimal(qd_max=v, torque_max=v)
    yield lambda: PLAN.time_optimal(nodes=v)
    yield lambda: rrss.Cycle.fastest(*ST, a_max=v, dwell=v)
    yield lambda: rrss.Cycle.fastest(*ST, a_max=25.0, torque_rms_max=v)


def test_no_input_escapes_as_anything_but_value_or_type_error():
    # A Rust panic would surface as pyo3's PanicException (a BaseException,
    # not an Exception); an abort would kill the test process.
    for value in BAD:
        for call in calls(value):
            try:
                call()
            except (ValueError, TypeError, OverflowError):
                pass


def test_bad_input_does_not_kill_the_interpreter():
    # The same sweep in a child process: it must exit normally.
    code = (
        "import sys; sys.path.insert(0, %r)\n"
        "import test_errors as t\n"
        "t.test_no_input_escapes_as_anything_but_value_or_type_error()\n"
        "print('alive')\n"
    ) % str(__import__("pathlib").Path(__file__).parent)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0 and out.stdout.strip().endswith("alive"), out.stderr[-2000:]
