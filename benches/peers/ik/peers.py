"""poise-ik vs pin-pink, mink and PlaCo on poise's exported biped (see run.sh).

1. Pinocchio loads poise's 14-DOF URDF (free-flyer root) and its FK of every link
   matches poise's FK samples (max error reported; the test asks for 1e-9).
2. The IK scenario: from poise's start posture to the goal frames (pelvis = CoG frame,
   left and right meta) with a posture task on the goal joints, dt = 0.01 s, velocity
   limits 10 rad/s and joint limits from the URDF. Every solver iterates until all frame
   errors are <= tol (m, rad), measured by its own FK; we report iterations and the
   median time per iteration (solve + integrate + the kinematics update the next
   iteration needs), as wall time and as on-CPU time of the thread (the machine is
   shared; CPU time is what the solver costs).
"""
import argparse
import json
import sys
import time
import xml.etree.ElementTree as ET

import numpy as np

REPEATS = 15
MAX_ITERS = 100


def cpu_ns():
    # clock_gettime(CLOCK_THREAD_CPUTIME_ID), as poise's example reads it.
    return time.thread_time_ns()


def rot_err(Ra, Rb):
    c = (np.trace(Rb.T @ Ra) - 1.0) * 0.5
    return float(np.arccos(np.clip(c, -1.0, 1.0)))


def frame_err(get, goals):
    worst = 0.0
    for name, (R, p) in goals.items():
        Ra, pa = get(name)
        worst = max(worst, float(np.max(np.abs(pa - p))), rot_err(Ra, R))
    return worst


def pose(d):
    return np.array(d["R"]), np.array(d["p"])


def quat_xyzw(R):
    import pinocchio as pin
    q = pin.Quaternion(R)
    return np.array([q.x, q.y, q.z, q.w])


def timed_runs(make, step, err, tol):
    """make() -> state; step(state); err(state) -> float. Returns iterations, wall, cpu."""
    st = make()
    n = 0
    while n < MAX_ITERS and err(st) > tol:
        step(st)
        n += 1
    final = err(st)
    walls, cpus = [], []
    for _ in range(REPEATS):
        st = make()
        t0, c0 = time.perf_counter(), cpu_ns()
        for _ in range(max(n, 1)):
            step(st)
        walls.append((time.perf_counter() - t0) * 1e6 / max(n, 1))
        cpus.append((cpu_ns() - c0) / 1e3 / max(n, 1))
    return n, float(np.median(walls)), float(np.median(cpus)), final


# ---------------------------------------------------------------- Pinocchio FK check
def fk_check(urdf14, samples):
    import pinocchio as pin
    model = pin.buildModelFromUrdf(urdf14, pin.JointModelFreeFlyer())
    data = model.createData()
    worst = 0.0
    for s in samples:
        q = pin.neutral(model)
        R, p = pose(s["pelvis"])
        q[:3] = p
        q[3:7] = quat_xyzw(R)
        for name, v in s["joints"].items():
            j = model.getJointId(name)
            q[model.joints[j].idx_q] = v
        pin.framesForwardKinematics(model, data, q)
        for name, f in s["frames"].items():
            M = data.oMf[model.getFrameId(name)]
            Rf, pf = pose(f)
            worst = max(worst, float(np.max(np.abs(M.translation - pf))), float(np.max(np.abs(M.rotation - Rf))))
    return model.nq, model.nv, len(samples), worst


# ---------------------------------------------------------------- Pink
def run_pink(urdf12, sc, goals, tol):
    import pinocchio as pin
    import pink
    from pink.tasks import FrameTask, PostureTask
    model = pin.buildModelFromUrdf(urdf12, pin.JointModelFreeFlyer())
    data = model.createData()
    dt = sc["dt"]

    def q_of(pelvis, joints):
        q = pin.neutral(model)
        R, p = pose(pelvis)
        q[:3] = p
        q[3:7] = quat_xyzw(R)
        for name, v in joints.items():
            q[model.joints[model.getJointId(name)].idx_q] = v
        return q

    q0 = q_of(sc["start"]["pelvis"], sc["start"]["joints"])
    qg = q_of(sc["goal"]["pelvis"], sc["goal"]["joints"])
    tasks = [FrameTask(n, position_cost=1.0, orientation_cost=1.0) for n in goals]
    for t, (n, (R, p)) in zip(tasks, goals.items()):
        t.set_target(pin.SE3(R, p))
    posture = PostureTask(cost=1e-3)
    posture.set_target(qg)
    tasks.append(posture)
    solver = "daqp"

    def make():
        return [pink.Configuration(model, data, q0.copy())]

    def step(st):
        v = pink.solve_ik(st[0], tasks, dt, solver=solver, damping=1e-12)
        st[0].integrate_inplace(v, dt)

    def err(st):
        c = st[0]
        return frame_err(lambda n: (c.get_transform_frame_to_world(n).rotation, c.get_transform_frame_to_world(n).translation), goals)

    return timed_runs(make, step, err, tol)


# ---------------------------------------------------------------- mink (MuJoCo)
def mjcf_from_urdf(urdf12):
    import mujoco
    text = open(urdf12).read()
    # Keep the fixed frames (meta, heel) as bodies; add a free joint to the pelvis.
    text = text.replace("<robot name=\"poise_biped\">", "<robot name=\"poise_biped\">\n  <mujoco><compiler fusestatic=\"false\" discardvisual=\"true\" balanceinertia=\"true\"/></mujoco>", 1)
    m = mujoco.MjModel.from_xml_string(text)
    path = "/tmp/poise_ik_mink.xml"
    mujoco.mj_saveLastXML(path, m)
    tree = ET.parse(path)
    world = tree.getroot().find("worldbody")
    pelvis = world.find("body[@name='pelvis']")
    if pelvis is None:
        # The root link was merged into the world: wrap its children in a pelvis body.
        raise RuntimeError("MuJoCo merged the URDF root into the world body")
    pelvis.insert(0, ET.Element("freejoint", {"name": "root"}))
    return mujoco.MjModel.from_xml_string(ET.tostring(tree.getroot(), encoding="unicode"))


def run_mink(urdf12, sc, goals, tol):
    import mujoco
    import mink
    model = mjcf_from_urdf(urdf12)
    dt = sc["dt"]

    def q_of(pelvis, joints):
        q = model.qpos0.copy()
        R, p = pose(pelvis)
        adr = model.joint("root").qposadr[0]
        q[adr:adr + 3] = p
        x, y, z, w = quat_xyzw(R)
        q[adr + 3:adr + 7] = [w, x, y, z]
        for name, v in joints.items():
            q[model.joint(name).qposadr[0]] = v
        return q

    q0 = q_of(sc["start"]["pelvis"], sc["start"]["joints"])
    qg = q_of(sc["goal"]["pelvis"], sc["goal"]["joints"])
    tasks = []
    for n, (R, p) in goals.items():
        t = mink.FrameTask(frame_name=n, frame_type="body", position_cost=1.0, orientation_cost=1.0, lm_damping=0.0)
        t.set_target(mink.SE3.from_rotation_and_translation(mink.SO3.from_matrix(R), p))
        tasks.append(t)
    posture = mink.PostureTask(model, cost=1e-3)
    posture.set_target(qg)
    tasks.append(posture)
    # The same bounds as poise and the URDF: joint limits and 10 rad/s on every joint.
    hinges = [model.joint(i).name for i in range(model.njnt) if model.jnt_type[i] == mujoco.mjtJoint.mjJNT_HINGE]
    limits = [mink.ConfigurationLimit(model), mink.VelocityLimit(model, {n: 10.0 for n in hinges})]

    def make():
        return [mink.Configuration(model, q0.copy())]

    def step(st):
        v = mink.solve_ik(st[0], tasks, dt, solver="daqp", damping=1e-12, limits=limits)
        st[0].integrate_inplace(v, dt)

    def err(st):
        c = st[0]

        def get(n):
            T = c.get_transform_frame_to_world(n, "body")
            return T.rotation().as_matrix(), T.translation()

        return frame_err(get, goals)

    return timed_runs(make, step, err, tol)


# ---------------------------------------------------------------- PlaCo
def run_placo(urdf12, sc, goals, tol):
    import placo
    robot = placo.RobotWrapper(urdf12, placo.Flags.ignore_collisions)
    dt = sc["dt"]

    def T_of(R, p):
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = p
        return T

    def set_state(pelvis, joints):
        for name, v in joints.items():
            robot.set_joint(name, v)
        R, p = pose(pelvis)
        robot.set_T_world_frame("pelvis", T_of(R, p))
        robot.update_kinematics()

    def make():
        set_state(sc["start"]["pelvis"], sc["start"]["joints"])
        solver = placo.KinematicsSolver(robot)
        solver.mask_fbase(False)
        solver.dt = dt
        solver.enable_velocity_limits(True)
        for n, (R, p) in goals.items():
            t = solver.add_frame_task(n, T_of(R, p))
            t.configure(n, "soft", 1.0, 1.0)
        js = solver.add_joints_task()
        js.set_joints(dict(sc["goal"]["joints"]))
        js.configure("posture", "soft", 1e-3)
        return [solver]

    def step(st):
        st[0].solve(True)
        robot.update_kinematics()

    def err(st):
        def get(n):
            T = robot.get_T_world_frame(n)
            return T[:3, :3], T[:3, 3]

        return frame_err(get, goals)

    return timed_runs(make, step, err, tol)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--urdf14")
    ap.add_argument("--urdf12", required=True)
    ap.add_argument("--only", default="pink,mink,placo", help="comma-separated peers to run here")
    ap.add_argument("--rows-out", help="write this run's rows as JSON and stop (for a peer in another venv)")
    ap.add_argument("--rows-in", help="JSON rows of peers run in another venv, merged into the table")
    a = ap.parse_args()
    sc = json.load(open(a.scenario))
    tol = sc["tolerance"]
    goals = {n: pose(sc["goal"][n]) for n in ("pelvis", "left_meta", "right_meta")}

    peers = {"pink": ("pin-pink (daqp)", run_pink), "mink": ("mink (daqp)", run_mink), "placo": ("PlaCo", run_placo)}
    rows = []
    for key in a.only.split(","):
        name, fn = peers[key]
        try:
            n, wall, cpu, final = fn(a.urdf12, sc, goals, tol)
            rows.append((name, n, wall, cpu, final))
        except Exception as e:
            print(f"{name}: could not run: {e!r}", file=sys.stderr)
            rows.append((name, None, None, None, None))
    if a.rows_out:
        json.dump(rows, open(a.rows_out, "w"))
        return
    if a.rows_in:
        try:
            rows += [tuple(r) for r in json.load(open(a.rows_in))]
        except OSError as e:
            print(f"no rows from the other venv: {e}", file=sys.stderr)

    try:
        nq, nv, ns, worst = fk_check(a.urdf14, sc["fk_samples"])
        verdict = "PASS" if worst <= 1e-9 else "FAIL"
        print(f"Pinocchio loads poise's URDF (nq={nq}, nv={nv}); FK vs poise over {ns} random postures, every link: max |error| = {worst:.2e} -> {verdict} (<= 1e-9)")
    except Exception as e:  # report, keep going
        print(f"Pinocchio FK check could not run: {e!r}")

    p = sc["poise"]
    rows.insert(0, ("poise-ik (Rust, active-set bounded WLS)", p["iterations"], p["us_per_iteration"], p["cpu_us_per_iteration"], p["final_error"]))

    print(f"\nScenario: 15/18-DOF biped (poise: floating support; peers: free-flyer + 12 joints), tol {tol:g} m/rad, dt {sc['dt']} s, {REPEATS} repeats")
    print(f"| solver | iterations to converge | µs/iter (wall) | µs/iter (on-CPU) | final error | ratio peer/poise (CPU) |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    base = rows[0][3]
    for name, n, wall, cpu, final in rows:
        if n is None:
            print(f"| {name} | — | — | — | — | — |")
            continue
        ratio = "1" if name.startswith("poise") else f"{cpu / base:.0f}×"
        conv = n if final <= tol else f"{n} (not converged)"
        print(f"| {name} | {conv} | {wall:.1f} | {cpu:.1f} | {final:.1e} | {ratio} |")


if __name__ == "__main__":
    main()
