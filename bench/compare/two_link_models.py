"""The two-link arm of robots/two_link_arm*.urdf in Exudyn: the arm's data read from the robot file, a planar
model of ANCF cables and a spatial model of geometrically exact beams (imported by two_link_exudyn.py).

Both models follow the robot file's chain (docs in robots/two_link_arm.urdf):

* a hub whose rotation follows the shoulder's cycloid exactly (a constraint with a Python offset function);
* link 1, n finite elements, its root section clamped to the hub (position and rotation);
* the elbow body, a rigid body clamped to link 1's tip (position and rotation: it turns with the tip's slope);
* joint 2, a driven revolute: a constraint holding link 2's root section at the elbow body's origin, turned
  about the elbow body's z axis by the elbow's cycloid (an offset function of the joint's rotation);
* link 2, n elements (its section rolled about its axis as the robot file's `link2_clamp` rpy says);
* the payload, a rigid body clamped to link 2's tip.

Planar (`planar`): ObjectANCFCable2D, absolute nodal coordinates (position and slope per node), Bernoulli-
Euler bending, fully nonlinear, axially extensible with EA = E A of the bar (x `ea_factor`); no rotary inertia
of the section, as in flexrobot. The hub and the bodies are RigidBody2D; the hub's x, y are held and its angle
follows theta_1(t) through CoordinateConstraints; the clamps and joint 2 are GenericJoints (x, y and the
rotation about z constrained; joint 2 with the offset theta_2(t)).

Spatial (`spatial`): ObjectBeamGeometricallyExact (Simo-Reissner beam on SE(3), shear deformable, linear
interpolation) with Euler-parameter nodes (NodeRigidBodyEP; Exudyn's Lie-group node does not converge in its
implicit integrator); section stiffness diag(EA, kGA, kGA, GJ x `gj_factor`, EI_y, EI_z) with k = 5/6,
G = the robot file's `shear_modulus`, or E/(2(1 + nu)) with its `poisson` (nu = 0.33 when it gives neither),
J = flexrobot's torsion constant of the section (for a rectangle Roark's formula, as flexlink::Section::rectangle
computes it, so that both codes have the same GJ), section inertia rho diag(I_y + I_z, I_y, I_z) (flexrobot's
polar inertia rho I_p with I_p = I_y + I_z). Link 2's nodes carry the roll in their reference rotation, so its
section axes are the robot file's link-2 frame. The hub and the bodies are RigidBody nodes; every clamp and joint is a
GenericJoint with all six axes constrained; the hub's and joint 2's rotations follow the cycloids through the
joints' offset functions (Tait-Bryan angles added to the joint frame: about z here). flexrobot does not model
torsion unless a beam has `modes_t`, so the comparison with torsion-rigid links takes gj_factor = 1000;
gj_factor = 1 is the bar's Saint-Venant stiffness (the comparison with flexrobot's twisting links).

Outputs, sampled every `dt_out` (flexrobot's CSV column names): `tip_w:LINK`, `tip_v:LINK` = the y and z
components, in the link's clamp frame, of the link's tip position relative to its root, where the clamp frame
is the frame of the beam's root section (held by the clamp to the hub, for link 2 to the elbow body turned by
theta_2 and rolled); this is flexrobot's tip deflection w(L), v(L) in the link frame. `ee_x`, `ee_y`, `ee_z` =
the world position of link 2's tip (flexrobot's end-effector origin, the payload frame at link 2's tip).
"""

import math
import re
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np

NS = "{urn:flexrobot:urdf:1}"
POISSON = 0.33
SHEAR_FACTOR = 5.0 / 6.0


@dataclass(frozen=True)
class Beam:
    length: float
    youngs_modulus: float
    density: float
    area: float
    i_y: float
    i_z: float
    torsion: float
    shear_modulus: float

    @property
    def rho_a(self):
        return self.density * self.area


@dataclass(frozen=True)
class Body:
    mass: float
    inertia: tuple  # (ixx, iyy, izz) about the centre of mass, which is the frame origin


@dataclass(frozen=True)
class Arm:
    name: str
    link1: Beam
    link2: Beam
    hub: Body
    elbow: Body
    payload: Body
    roll: float  # link 2's roll about its axis (link2_clamp rpy[0])


def rectangle_torsion(a, b):
    """Saint-Venant torsion constant of a solid a x b rectangle by Roark's formula, as flexrobot's
    flexlink::Section::rectangle: J = a b^3 [1/3 - 0.21 (b/a)(1 - b^4/(12 a^4))], a >= b (within 0.04 % and
    0.14 % of the exact series for the two bars)."""
    a, b = max(a, b), min(a, b)
    return a * b ** 3 * (1 / 3 - 0.21 * (b / a) * (1 - b ** 4 / (12 * a ** 4)))


def _floats(text, n, what):
    v = [float(x) for x in (text or " ".join(["0"] * n)).split()]
    if len(v) != n:
        raise ValueError(f"{what}: expected {n} numbers, found {text!r}")
    return v


def read_arm(path):
    """The arm's data from a robot file with the chain of robots/two_link_arm.urdf (link, joint names)."""
    root = ET.parse(path).getroot()
    links = {e.get("name"): e for e in root.findall("link")}
    joints = {e.get("name"): e for e in root.findall("joint")}
    for name in ("shoulder_hub", "link1", "elbow_housing", "link2", "payload"):
        if name not in links:
            raise ValueError(f"{path}: no link `{name}` (the two-link arm's chain is expected)")
    for name in ("shoulder", "elbow", "elbow_mount", "link2_clamp", "payload_mount", "link1_clamp"):
        if name not in joints:
            raise ValueError(f"{path}: no joint `{name}`")

    def beam(name):
        b = links[name].find(f"{NS}beam")
        mat = b.find(f"{NS}material")
        e, rho = float(mat.get("youngs_modulus")), float(mat.get("density"))
        if mat.get("shear_modulus"):
            g = float(mat.get("shear_modulus"))
        else:
            g = e / (2 * (1 + float(mat.get("poisson") or POISSON)))
        rect, sec = b.find(f"{NS}rectangle"), b.find(f"{NS}section")
        if rect is not None:
            ty, tz = float(rect.get("along_y")), float(rect.get("along_z"))
            area, i_y, i_z, j = ty * tz, ty * tz ** 3 / 12, tz * ty ** 3 / 12, rectangle_torsion(ty, tz)
        else:
            area, i_y, i_z = (float(sec.get(k)) for k in ("area", "i_y", "i_z"))
            j = float(sec.get("torsion")) if sec.get("torsion") else i_y + i_z
        return Beam(float(b.get("length")), e, rho, area, i_y, i_z, j, g)

    def body(name):
        inert = links[name].find("inertial")
        origin = inert.find("origin")
        if origin is not None and any(_floats(origin.get("xyz"), 3, f"link {name} inertial xyz")):
            raise ValueError(f"{path}: link `{name}`: the models need the centre of mass at the frame origin")
        i = inert.find("inertia")
        return Body(float(inert.find("mass").get("value")), tuple(float(i.get(k)) for k in ("ixx", "iyy", "izz")))

    def origin(joint):
        o = joints[joint].find("origin")
        return (_floats(o.get("xyz") if o is not None else None, 3, f"joint {joint} xyz"),
                _floats(o.get("rpy") if o is not None else None, 3, f"joint {joint} rpy"))

    l1, l2 = beam("link1"), beam("link2")
    for joint, station in (("elbow_mount", l1.length), ("payload_mount", l2.length)):
        xyz, rpy = origin(joint)
        if abs(xyz[0] - station) > 1e-12 or any(xyz[1:]) or any(rpy):
            raise ValueError(f"{path}: joint `{joint}` must sit on the tip station x = {station}, unrotated")
    for joint in ("shoulder", "elbow", "link1_clamp"):
        xyz, rpy = origin(joint)
        if any(xyz) or any(rpy):
            raise ValueError(f"{path}: joint `{joint}`: the models need a zero origin")
    for joint in ("shoulder", "elbow"):
        axis = _floats(joints[joint].find("axis").get("xyz"), 3, f"joint {joint} axis")
        if axis != [0.0, 0.0, 1.0]:
            raise ValueError(f"{path}: joint `{joint}`: the models need the z axis")
    xyz, rpy = origin("link2_clamp")
    if any(xyz) or any(rpy[1:]):
        raise ValueError(f"{path}: joint `link2_clamp`: only a roll about x is modelled")
    return Arm(root.get("name"), l1, l2, body("shoulder_hub"), body("elbow_housing"), body("payload"), rpy[0])


def cycloid(t, angle, duration):
    """flexrobot's `cycloidal:ANGLE,DURATION`: theta = A (tau - sin(2 pi tau)/(2 pi)), tau = t/T, then held."""
    if t <= 0.0:
        return 0.0
    if t >= duration:
        return angle
    tau = t / duration
    return angle * (tau - math.sin(2 * math.pi * tau) / (2 * math.pi))


@dataclass(frozen=True)
class Settings:
    """One Exudyn run: `elements` per link, the fixed step `h`, the stiffness factors, the Newton absolute
    tolerance (None: Exudyn's default 1e-10). `defaults`: Exudyn's SimulationSettings() as constructed
    (adaptive step, dense solver, numberOfSteps 100 unless `h` is given) but for endTime, the output and
    `newton_abs_tol`; see two_link_exudyn.py."""
    elements: int
    h: float = None
    ea_factor: float = 1.0
    gj_factor: float = 1000.0
    newton_abs_tol: float = 1e-5
    defaults: bool = False


def _simulation_settings(exu, s, t_end, dt_out):
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.endTime = t_end
    ti.verboseMode = 0
    ss.solution.sensors.writePeriod = dt_out
    ss.solution.file.write = False
    if s.h is not None:
        ti.numberOfSteps = int(round(t_end / s.h))
    if s.newton_abs_tol is not None:
        ti.newton.absoluteTolerance = s.newton_abs_tol
    if not s.defaults:
        ti.adaptiveStep = False
        ti.generalizedAlpha.spectralRadius = 0.9
        ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    return ss


def _solve(exu, mbs, ss, t_build, c_build):
    """SolveDynamic; returns (solve wall time, CPU time since c_build, wall time since t_build, statistics)."""
    t0 = time.perf_counter()
    mbs.SolveDynamic(ss)
    solve, cpu = time.perf_counter() - t0, time.process_time() - c_build
    stats = {}
    try:
        it = mbs.sys["dynamicSolver"].it
        stats = {"steps": int(it.currentStepIndex), "newton_iterations": int(it.newtonStepsCount),
                 "jacobians": int(it.newtonJacobiCount), "rejected_steps": int(it.rejectedModifiedNewtonSteps)}
    except (KeyError, AttributeError):
        pass
    return solve, cpu, time.perf_counter() - t_build, stats


def _planar_system(exu, arm, n, ea_factor, motion):
    """The planar model, assembled; returns (mbs, sensors per link: root position, root coordinates, tip)."""
    from exudyn.itemInterface import (CoordinateConstraint, GenericJoint, MarkerBodyRigid, MarkerNodeCoordinate,
                                      NodePoint2DSlope1, NodePointGround, NodeRigidBody2D, ObjectANCFCable2D,
                                      ObjectGround, ObjectRigidBody2D, SensorNode)

    (a1, d1), (a2, d2) = motion
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    mbs.AddObject(ObjectGround())
    n_hub = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[0, 0, 0]))
    hub = mbs.AddObject(ObjectRigidBody2D(physicsMass=arm.hub.mass, physicsInertia=arm.hub.inertia[2],
                                          nodeNumber=n_hub))
    m_ground = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=mbs.AddNode(NodePointGround()), coordinate=0))
    for k in range(3):
        m = mbs.AddMarker(MarkerNodeCoordinate(nodeNumber=n_hub, coordinate=k))
        offset = (lambda mbs, t, i, off: cycloid(t, a1, d1)) if k == 2 else 0
        mbs.AddObject(CoordinateConstraint(markerNumbers=[m_ground, m], offsetUserFunction=offset))

    def cable(x0, b):
        le = b.length / n
        nodes = [mbs.AddNode(NodePoint2DSlope1(referenceCoordinates=[x0 + le * i, 0, 1, 0])) for i in range(n + 1)]
        elems = [mbs.AddObject(ObjectANCFCable2D(length=le, massPerLength=b.rho_a,
                                                 bendingStiffness=b.youngs_modulus * b.i_z,
                                                 axialStiffness=b.youngs_modulus * b.area * ea_factor,
                                                 nodeNumbers=[nodes[i], nodes[i + 1]])) for i in range(n)]
        return nodes, elems, le

    def rigid(body, x):
        nd = mbs.AddNode(NodeRigidBody2D(referenceCoordinates=[x, 0, 0]))
        obj = mbs.AddObject(ObjectRigidBody2D(physicsMass=body.mass, physicsInertia=body.inertia[2], nodeNumber=nd))
        return mbs.AddMarker(MarkerBodyRigid(bodyNumber=obj, localPosition=[0, 0, 0]))

    planar_axes = [1, 1, 0, 0, 0, 1]
    nodes1, cab1, le1 = cable(0.0, arm.link1)
    nodes2, cab2, le2 = cable(arm.link1.length, arm.link2)
    at = lambda body, x: mbs.AddMarker(MarkerBodyRigid(bodyNumber=body, localPosition=[x, 0, 0]))
    m_hub = mbs.AddMarker(MarkerBodyRigid(bodyNumber=hub, localPosition=[0, 0, 0]))
    mbs.AddObject(GenericJoint(markerNumbers=[m_hub, at(cab1[0], 0)], constrainedAxes=planar_axes))
    m_elbow = rigid(arm.elbow, arm.link1.length)
    mbs.AddObject(GenericJoint(markerNumbers=[at(cab1[-1], le1), m_elbow], constrainedAxes=planar_axes))
    mbs.AddObject(GenericJoint(markerNumbers=[m_elbow, at(cab2[0], 0)], constrainedAxes=planar_axes,
                               offsetUserFunction=lambda mbs, t, i, p: [0, 0, 0, 0, 0, cycloid(t, a2, d2)]))
    m_payload = rigid(arm.payload, arm.link1.length + arm.link2.length)
    mbs.AddObject(GenericJoint(markerNumbers=[at(cab2[-1], le2), m_payload], constrainedAxes=planar_axes))
    sensor = lambda nd, v: mbs.AddSensor(SensorNode(nodeNumber=nd, storeInternal=True, outputVariableType=v))
    pos, coord = exu.OutputVariableType.Position, exu.OutputVariableType.Coordinates
    sensors = {k: (sensor(nodes[0], pos), sensor(nodes[0], coord), sensor(nodes[-1], pos))
               for k, nodes in (("link1", nodes1), ("link2", nodes2))}
    mbs.Assemble()
    return mbs, sensors


def planar(arm, s, motion, t_end, dt_out):
    """The planar model (module doc); `motion` = ((angle_1, T_1), (angle_2, T_2)). Returns (histories, times)."""
    import exudyn as exu

    t_build, c_build = time.perf_counter(), time.process_time()
    mbs, sensors = _planar_system(exu, arm, s.elements, s.ea_factor, motion)
    times = _solve(exu, mbs, _simulation_settings(exu, s, t_end, dt_out), t_build, c_build)
    out = {}
    for link, (s_root, s_slope, s_tip) in sensors.items():
        root, slope, tip = (mbs.GetSensorStoredData(x) for x in (s_root, s_slope, s_tip))
        out["t"] = tip[:, 0]
        ex = np.c_[1 + slope[:, 3], slope[:, 4]]  # the root slope r'(0) (reference [1, 0] + displacement)
        ex /= np.linalg.norm(ex, axis=1)[:, None]
        d = tip[:, 1:3] - root[:, 1:3]
        out[f"tip_w:{link}"] = -ex[:, 1] * d[:, 0] + ex[:, 0] * d[:, 1]
        if link == "link2":
            out["ee_x"], out["ee_y"] = tip[:, 1].copy(), tip[:, 2].copy()
    return out, times


def planar_frequencies(arm, elements, count):
    """The lowest `count` natural frequencies (Hz) of the planar model at rest with both joints held: the
    undamped K phi = omega^2 M phi on the null space of the constraint Jacobian (numpy only)."""
    import exudyn as exu

    mbs, _ = _planar_system(exu, arm, elements, 1.0, ((0.0, 1.0), (0.0, 1.0)))
    ss = exu.SimulationSettings()
    ss.staticSolver.verboseMode = 0
    ss.solution.file.write = False   # no solution/ directory in the working directory
    solver = exu.MainSolverStatic()
    solver.InitializeSolver(mbs, ss)
    n2 = solver.GetODE2size()
    solver.ComputeMassMatrix(mbs)
    m = np.array(solver.GetSystemMassMatrix())
    solver.ComputeJacobianODE2RHS(mbs, scalarFactor_ODE2=-1, scalarFactor_ODE2_t=0, scalarFactor_ODE1=0)
    solver.ComputeJacobianAE(mbs, scalarFactor_ODE2=1.0, scalarFactor_ODE2_t=0.0, scalarFactor_ODE1=0.0,
                             velocityLevel=False)
    jac = np.array(solver.GetSystemJacobian())
    solver.FinalizeSolver(mbs, ss)
    k, c = jac[:n2, :n2], jac[n2:, :n2]
    _, sv, vt = np.linalg.svd(c)
    rank = int((sv > 1e-10 * sv[0]).sum())
    null = vt[rank:].T
    mp, kp = null.T @ m @ null, null.T @ k @ null
    chol = np.linalg.cholesky(0.5 * (mp + mp.T))
    a = np.linalg.solve(chol, np.linalg.solve(chol, 0.5 * (kp + kp.T)).T)
    w2 = np.sort(np.linalg.eigvalsh(0.5 * (a + a.T)))
    return [float(math.sqrt(abs(x)) / (2 * math.pi)) for x in w2[:count]]


def _rotation_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def spatial(arm, s, motion, t_end, dt_out, roll=None):
    """The spatial model (module doc); `roll` overrides the robot file's link-2 roll. Returns (histories, times)."""
    import exudyn as exu
    from exudyn.itemInterface import (GenericJoint, MarkerBodyRigid, MarkerNodeRigid, NodeRigidBodyEP,
                                      ObjectBeamGeometricallyExact, ObjectGround, ObjectRigidBody, SensorNode)
    from exudyn.rigidBodyUtilities import RotationMatrix2EulerParameters

    t_build, c_build = time.perf_counter(), time.process_time()
    (a1, d1), (a2, d2) = motion
    roll = arm.roll if roll is None else roll
    n = s.elements
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    ground = mbs.AddObject(ObjectGround())
    ep = lambda r: list(RotationMatrix2EulerParameters(_rotation_x(r)))

    def beam(x0, b, r):
        e, g = b.youngs_modulus, b.shear_modulus
        sec = exu.BeamSection()
        sec.massPerLength = b.rho_a
        sec.stiffnessMatrix = np.diag([e * b.area, SHEAR_FACTOR * g * b.area, SHEAR_FACTOR * g * b.area,
                                       g * b.torsion * s.gj_factor, e * b.i_y, e * b.i_z])
        sec.inertia = b.density * np.diag([b.i_y + b.i_z, b.i_y, b.i_z])
        le = b.length / n
        nodes = [mbs.AddNode(NodeRigidBodyEP(referenceCoordinates=[x0 + le * i, 0, 0] + ep(r))) for i in range(n + 1)]
        for i in range(n):
            mbs.AddObject(ObjectBeamGeometricallyExact(nodeNumbers=[nodes[i], nodes[i + 1]], length=le,
                                                       sectionData=sec))
        return nodes

    def rigid(body, x, r=0.0):
        nd = mbs.AddNode(NodeRigidBodyEP(referenceCoordinates=[x, 0, 0] + ep(r)))
        mbs.AddObject(ObjectRigidBody(physicsMass=body.mass, physicsInertia=list(body.inertia) + [0, 0, 0],
                                      nodeNumber=nd))
        return mbs.AddMarker(MarkerNodeRigid(nodeNumber=nd))

    clamp = lambda m0, m1, offset=0: mbs.AddObject(GenericJoint(markerNumbers=[m0, m1], constrainedAxes=[1] * 6,
                                                               offsetUserFunction=offset))
    node = lambda nd: mbs.AddMarker(MarkerNodeRigid(nodeNumber=nd))
    nodes1 = beam(0.0, arm.link1, 0.0)
    nodes2 = beam(arm.link1.length, arm.link2, roll)
    m_hub = rigid(arm.hub, 0.0)
    clamp(mbs.AddMarker(MarkerBodyRigid(bodyNumber=ground, localPosition=[0, 0, 0])), m_hub,
          lambda mbs, t, i, p: [0, 0, 0, 0, 0, cycloid(t, a1, d1)])
    clamp(m_hub, node(nodes1[0]))
    m_elbow = rigid(arm.elbow, arm.link1.length)
    clamp(node(nodes1[-1]), m_elbow)
    # joint 2: link 2's root frame un-rolled (marker rotation) is the elbow frame turned by theta_2 about z
    m_root2 = mbs.AddMarker(MarkerNodeRigid(nodeNumber=nodes2[0],
                                            localHT=exu.HT(rotation=_rotation_x(-roll), translation=[0, 0, 0])))
    clamp(m_elbow, m_root2, lambda mbs, t, i, p: [0, 0, 0, 0, 0, cycloid(t, a2, d2)])
    clamp(node(nodes2[-1]), rigid(arm.payload, arm.link1.length + arm.link2.length, roll))  # in link 2's frame
    sensor = lambda nd, v: mbs.AddSensor(SensorNode(nodeNumber=nd, storeInternal=True, outputVariableType=v))
    pos, rot = exu.OutputVariableType.Position, exu.OutputVariableType.RotationMatrix
    sensors = {k: (sensor(nodes[0], pos), sensor(nodes[0], rot), sensor(nodes[-1], pos))
               for k, nodes in (("link1", nodes1), ("link2", nodes2))}
    mbs.Assemble()
    times = _solve(exu, mbs, _simulation_settings(exu, s, t_end, dt_out), t_build, c_build)
    out = {}
    for link, (s_root, s_rot, s_tip) in sensors.items():
        root, r, tip = (mbs.GetSensorStoredData(x) for x in (s_root, s_rot, s_tip))
        out["t"] = tip[:, 0]
        local = np.einsum("nji,nj->ni", r[:, 1:10].reshape(-1, 3, 3), tip[:, 1:4] - root[:, 1:4])  # R^T d
        out[f"tip_w:{link}"], out[f"tip_v:{link}"] = local[:, 1], local[:, 2]
        if link == "link2":
            out["ee_x"], out["ee_y"], out["ee_z"] = tip[:, 1].copy(), tip[:, 2].copy(), tip[:, 3].copy()
    return out, times


def label(s, model):
    step = f" h={s.h:g}" if s.h is not None else ""
    if s.defaults:
        tol = "" if s.newton_abs_tol == 1e-5 else " newton_abs_tol=default"
        return f"exudyn {model} elements={s.elements} defaults{step}{tol}"
    extra = "".join(f" {k}={v:g}" for k, v, d in (("EAx", s.ea_factor, 1.0), ("GJx", s.gj_factor, 1000.0))
                    if v != d and not (k == "GJx" and model == "planar"))
    return f"exudyn {model} elements={s.elements}{step}{extra}"


def set_beam_attributes(text, attrs):
    """The robot file's text with attributes set on its <flex:beam> elements: `attrs` is a list of
    (link or None, name, value); an existing attribute is replaced, a missing one added. A name
    `material.NAME` sets NAME on the beam's <flex:material> instead."""
    def edit(m, link, element="beam"):
        tag = m.group(0)
        for lk, name, value in attrs:
            if lk is not None and lk != link:
                continue
            if element == "material":
                if not name.startswith("material."):
                    continue
                name = name[len("material."):]
            elif name.startswith("material."):
                continue
            if re.search(rf'\s{re.escape(name)}="[^"]*"', tag):
                tag = re.sub(rf'(\s{re.escape(name)})="[^"]*"', rf'\1="{value}"', tag)
            else:
                tag = tag[:-1].rstrip() + f' {name}="{value}">'
        return tag

    def edit_material(m, link):
        tag, close = (m.group(0)[:-2], "/>") if m.group(0).endswith("/>") else (m.group(0)[:-1], ">")
        return edit(re.match(r".*", tag + ">", re.S), link, "material")[:-1] + close

    out, pos = [], 0
    for lm in re.finditer(r'<link\s+name="([^"]+)"[^>]*>(.*?)</link>', text, re.S):
        start = lm.start(2)
        body = re.sub(r"<flex:beam\b[^>]*>", lambda m: edit(m, lm.group(1)), lm.group(2))
        body = re.sub(r"<flex:material\b[^>]*?/?>", lambda m: edit_material(m, lm.group(1)), body)
        out.append(text[pos:start] + body)
        pos = lm.end(2)
    out.append(text[pos:])
    return "".join(out)
