"""URDFs built in code: named test robots and a seeded generator of random third-party-style arms.

Used by the tests (tests/test_urdf_zoo.py, tests/test_robot_loading.py, tests/test_retime.py) and
by bench/urdf_zoo.py. Nothing here imports gen2pac: a generated robot and its independent check
(:func:`check_rows`) must not share code with the loader they test.

A robot is a :class:`Spec`: links (mass, centre of mass, inertia), joints (type, origin, axis,
limits, mimic) and the robot.toml text to put beside it. :func:`urdf` writes the URDF,
:func:`full_urdf` a twin with every limit attribute present (for the independent pinocchio model).

Random arms (:func:`random_spec`) have random link offsets and frame rotations (some aligned, some
arbitrary), random axes, masses, physically valid inertias (a solid box's principal moments, so the
triangle inequality holds, turned by a random rotation), velocity limits, and effort limits above
an upper bound of the static gravity torque (plus friction), so every pose can be held. Some have a
world link, a fixed tool frame (with or without mass), continuous joints (range from robot.toml or
none), a gripper (two prismatic fingers, one a mimic; or a revolute finger pair with mimic
followers; or one revolute ``gripper`` joint), Coulomb friction, or efforts only in robot.toml.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

G = 9.81


@dataclass
class Link:
    name: str
    mass: float = 0.0  # 0: no <inertial>
    com: tuple = (0.0, 0.0, 0.0)
    inertia: tuple = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # ixx ixy ixz iyy iyz izz


@dataclass
class Joint:
    name: str
    type: str
    parent: str
    child: str
    xyz: tuple = (0.0, 0.0, 0.0)
    rpy: tuple = (0.0, 0.0, 0.0)
    axis: tuple = (0.0, 0.0, 1.0)
    lower: float | None = None
    upper: float | None = None
    velocity: float | None = None
    effort: float | None = None
    effort_in_urdf: bool = True  # False: the URDF's <limit> has no effort (robot.toml gives it)
    mimic: tuple | None = None  # (leader, multiplier, offset)
    coulomb: float = 0.0
    toml_range: bool = False  # continuous joint whose range robot.toml gives (lower/upper)


@dataclass
class Spec:
    name: str
    links: list
    joints: list
    arm: list  # the joint names gen2pac should plan, base to tip
    held: dict = field(default_factory=dict)  # joint -> value the loader should hold it at
    tool: str | None = None  # the link gen2pac should take as flange
    tip: str | None = None  # pass as --tip (None: the default must find the arm)
    toml_extra: str = ""  # more robot.toml text ([robot] table etc.)
    write_joint_tables: bool = False
    payload: float = 0.0

    def joint(self, name):
        return next(j for j in self.joints if j.name == name)

    def arm_joints(self):
        return [self.joint(n) for n in self.arm]

    def ranges(self):
        """(lower, upper) of each arm joint as gen2pac should use them (continuous: toml or +-2 turns)."""
        lo, hi = [], []
        for j in self.arm_joints():
            if j.type == "continuous" and not j.toml_range:
                lo.append(-4 * math.pi)
                hi.append(4 * math.pi)
            else:
                lo.append(j.lower)
                hi.append(j.upper)
        return np.array(lo), np.array(hi)

    def limits(self):
        js = self.arm_joints()
        return (np.array([j.velocity for j in js]), np.array([j.effort for j in js]),
                np.array([j.coulomb for j in js]))

    def needs_toml(self):
        return self.write_joint_tables or bool(self.toml_extra) or any(
            (not j.effort_in_urdf) or j.coulomb or j.toml_range for j in self.arm_joints())

    def toml(self) -> str | None:
        if not self.needs_toml():
            return None
        out = [self.toml_extra.rstrip() + "\n"] if self.toml_extra else []
        for j in self.arm_joints():
            out.append(f'[[joint]]\nname = "{j.name}"\n')
            if not j.effort_in_urdf:
                out.append(f"effort = {j.effort!r}\n")
            if j.coulomb:
                out.append(f"coulomb_Nm = {j.coulomb!r}\n")
            if j.toml_range:
                out.append(f"lower = {j.lower!r}\nupper = {j.upper!r}\n")
            out.append("\n")
        return "".join(out)

    def write(self, folder: Path) -> Path:
        folder.mkdir(parents=True, exist_ok=True)
        p = folder / f"{self.name}.urdf"
        p.write_text(urdf(self))
        t = self.toml()
        if t is not None:
            (folder / "robot.toml").write_text(t)
        return p


def _f(x) -> str:
    return repr(float(x))


def _v(xs) -> str:
    return " ".join(_f(x) for x in xs)


def urdf(spec: Spec, full: bool = False) -> str:
    """The URDF text. ``full``: every <limit> attribute present (efforts from the spec, continuous
    joints as they are), for an independent model."""
    lines = [f'<?xml version="1.0" encoding="utf-8"?>\n<robot name="{spec.name}">']
    for l in spec.links:
        if l.mass > 0:
            i = l.inertia
            lines.append(
                f'  <link name="{l.name}"><inertial><origin xyz="{_v(l.com)}" rpy="0 0 0"/>'
                f'<mass value="{_f(l.mass)}"/><inertia ixx="{_f(i[0])}" ixy="{_f(i[1])}" ixz="{_f(i[2])}" '
                f'iyy="{_f(i[3])}" iyz="{_f(i[4])}" izz="{_f(i[5])}"/></inertial></link>')
        else:
            lines.append(f'  <link name="{l.name}"/>')
    for j in spec.joints:
        s = [f'  <joint name="{j.name}" type="{j.type}"><parent link="{j.parent}"/><child link="{j.child}"/>',
             f'<origin xyz="{_v(j.xyz)}" rpy="{_v(j.rpy)}"/>']
        if j.type != "fixed":
            s.append(f'<axis xyz="{_v(j.axis)}"/>')
            attrs = []
            if j.type != "continuous":
                attrs += [f'lower="{_f(j.lower)}"', f'upper="{_f(j.upper)}"']
            if j.velocity is not None:
                attrs.append(f'velocity="{_f(j.velocity)}"')
            if j.effort is not None and (j.effort_in_urdf or full):
                attrs.append(f'effort="{_f(j.effort)}"')
            elif full:
                attrs.append('effort="0"')
            if attrs:
                s.append(f'<limit {" ".join(attrs)}/>')
            if j.mimic:
                s.append(f'<mimic joint="{j.mimic[0]}" multiplier="{_f(j.mimic[1])}" offset="{_f(j.mimic[2])}"/>')
        s.append("</joint>")
        lines.append("".join(s))
    lines.append("</robot>\n")
    return "\n".join(lines)


# ---------------------------------------------------------------------------- geometry helpers
def rot_rpy(r, p, y):
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def random_rotation(rng):
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def box_inertia(rng, mass, size):
    """A solid box's inertia (its principal moments satisfy the triangle inequality), turned."""
    a, b, c = size
    d = mass / 12.0 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])
    r = random_rotation(rng)
    i = r @ np.diag(d) @ r.T
    return (i[0, 0], i[0, 1], i[0, 2], i[1, 1], i[1, 2], i[2, 2])


def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


# ---------------------------------------------------------------------------- random arms
def random_spec(seed: int) -> Spec:
    """A random serial arm (2..7 revolute joints) with the variations listed in the module doc."""
    rng = np.random.default_rng(seed)
    name = f"zoo{seed}"
    n = int(rng.integers(2, 8))
    links = []
    joints = []
    world = rng.random() < 0.4
    base = "base_link"
    if world:
        links.append(Link("world"))
    links.append(Link(base, mass=float(rng.uniform(1, 5)), com=(0, 0, 0.05),
                      inertia=box_inertia(rng, 3.0, (0.2, 0.2, 0.1))))
    if world:
        joints.append(Joint("world_joint", "fixed", "world", base, xyz=(0, 0, float(rng.uniform(0, 0.5)))))
    parent = base
    arm = []
    mass_scale = float(rng.uniform(0.5, 8.0))
    friction = rng.random() < 0.4
    toml_efforts = rng.random() < 0.3
    lengths = []
    masses = []
    coms = []
    for i in range(n):
        L = float(rng.uniform(0.03, 0.5))
        lengths.append(L)
        if i == 0:
            xyz = np.array([0.0, 0.0, float(rng.uniform(0.05, 0.3))])
        else:
            xyz = _unit(rng.normal(size=3)) * L
        if rng.random() < 0.6:
            rpy = tuple(float(x) for x in rng.choice([0.0, math.pi / 2, -math.pi / 2, math.pi], 3))
        else:
            rpy = tuple(float(x) for x in rng.uniform(-math.pi, math.pi, 3))
        if rng.random() < 0.7:
            ax = np.zeros(3)
            ax[int(rng.integers(3))] = rng.choice([-1.0, 1.0])
        else:
            ax = _unit(rng.normal(size=3))
        cont = i > 0 and rng.random() < 0.15
        span = math.radians(float(rng.uniform(60, 180)))
        centre = float(rng.uniform(-0.3, 0.3)) * span
        lo, hi = centre - span, centre + span
        child = f"link_{i + 1}"
        m = mass_scale * float(rng.uniform(0.3, 1.0)) * (0.75 ** i)
        nxt = float(rng.uniform(0.03, 0.5))
        com = _unit(rng.normal(size=3)) * float(rng.uniform(0.0, 0.6)) * nxt
        size = rng.uniform(0.02, max(0.05, nxt), 3)
        links.append(Link(child, mass=m, com=tuple(float(x) for x in com), inertia=box_inertia(rng, m, size)))
        masses.append(m)
        coms.append(float(np.linalg.norm(com)))
        j = Joint(f"joint_{i + 1}", "continuous" if cont else "revolute", parent, child,
                  xyz=tuple(float(x) for x in xyz), rpy=rpy, axis=tuple(float(x) for x in ax),
                  lower=lo, upper=hi, velocity=float(rng.uniform(1.0, 6.0)))
        if cont:
            if rng.random() < 0.5:
                j.toml_range = True
                s = math.radians(float(rng.uniform(200, 500)))
                j.lower, j.upper = -s, s
            else:
                j.lower = j.upper = None
        joints.append(j)
        arm.append(j.name)
        parent = child
    # what rides on the last link: a tool frame, a gripper
    extra_mass = []  # (mass, distance from the last joint origin)
    tool = parent
    if rng.random() < 0.5:
        tool = "tool0"
        d = float(rng.uniform(0.0, 0.15))
        tm = float(rng.uniform(0.1, 1.0)) if rng.random() < 0.5 else 0.0
        links.append(Link("tool0", mass=tm, com=(0, 0, d / 2),
                          inertia=box_inertia(rng, tm, (0.05, 0.05, 0.05)) if tm else (0,) * 6))
        joints.append(Joint("tool0_joint", "fixed", parent, "tool0", xyz=(0, 0, d),
                            rpy=tuple(float(x) for x in rng.uniform(-math.pi, math.pi, 3))))
        if tm:
            extra_mass.append((tm, d))
    held = {}
    kind = rng.choice(["none", "prismatic", "revolute-mimic", "single"], p=[0.55, 0.15, 0.15, 0.15])
    if kind != "none":
        gm = float(rng.uniform(0.2, 1.0))
        links.append(Link("gripper_base", mass=gm, com=(0, 0, 0.03), inertia=box_inertia(rng, gm, (0.08, 0.04, 0.06))))
        joints.append(Joint("gripper_mount", "fixed", parent, "gripper_base", xyz=(0, 0, 0.02)))
        extra_mass.append((gm, 0.05))
        fm = 0.05
        if kind == "prismatic":  # Panda-like: two prismatic fingers, the second a mimic of the first
            for side, sgn in (("left", 1.0), ("right", -1.0)):
                links.append(Link(f"finger_{side}", mass=fm, com=(0, 0, 0.02), inertia=box_inertia(rng, fm, (0.01, 0.02, 0.04))))
            joints.append(Joint("finger_joint1", "prismatic", "gripper_base", "finger_left", xyz=(0, 0, 0.06),
                                axis=(0, 1, 0), lower=0.0, upper=0.04, velocity=0.2, effort=20.0))
            joints.append(Joint("finger_joint2", "prismatic", "gripper_base", "finger_right", xyz=(0, 0, 0.06),
                                axis=(0, -1, 0), lower=0.0, upper=0.04, velocity=0.2, effort=20.0,
                                mimic=("finger_joint1", 1.0, 0.0)))
            held = {"finger_joint1": 0.0, "finger_joint2": 0.0}
        elif kind == "revolute-mimic":  # TALOS/Robotiq-like: a leader and mimic followers
            for nm in ("knuckle_left", "knuckle_right", "tip_left"):
                links.append(Link(nm, mass=fm, com=(0, 0, 0.02), inertia=box_inertia(rng, fm, (0.01, 0.02, 0.04))))
            joints.append(Joint("gripper_joint", "revolute", "gripper_base", "knuckle_left", xyz=(0.02, 0, 0.06),
                                axis=(0, 1, 0), lower=-0.2, upper=0.8, velocity=2.0, effort=5.0))
            joints.append(Joint("gripper_right_joint", "revolute", "gripper_base", "knuckle_right", xyz=(-0.02, 0, 0.06),
                                axis=(0, 1, 0), lower=-0.8, upper=0.2, velocity=2.0, effort=5.0,
                                mimic=("gripper_joint", -1.0, 0.0)))
            joints.append(Joint("gripper_tip_joint", "revolute", "knuckle_left", "tip_left", xyz=(0, 0, 0.04),
                                axis=(0, 1, 0), lower=-1.0, upper=1.0, velocity=2.0, effort=5.0,
                                mimic=("gripper_joint", 0.5, 0.1)))
            held = {"gripper_joint": 0.0, "gripper_right_joint": 0.0, "gripper_tip_joint": 0.1}
        else:  # Z1-like: one revolute gripper joint on the flange
            links.append(Link("gripper_mover", mass=fm, com=(0.02, 0, 0), inertia=box_inertia(rng, fm, (0.04, 0.02, 0.02))))
            joints.append(Joint("jointGripper", "revolute", "gripper_base", "gripper_mover", xyz=(0.03, 0, 0.05),
                                axis=(0, 1, 0), lower=-1.5, upper=0.0, velocity=2.0, effort=5.0))
            held = {"jointGripper": 0.0}
        extra_mass.append((fm * 3, 0.1))
    # effort limits: above an upper bound of gravity (and friction) in every pose, and enough to
    # accelerate what the joint carries at 5..30 rad/s^2 (a bound of the inertia about its axis)
    for i in range(n):
        carried, inert = 0.0, 0.0
        for k in range(i, n):
            r_k = sum(lengths[i + 1:k + 1]) + coms[k] + 0.3
            carried += masses[k] * r_k
            inert += masses[k] * r_k ** 2
        tail = sum(lengths[i + 1:]) + 0.3
        for m, d in extra_mass:
            carried += m * (tail + d)
            inert += m * (tail + d) ** 2
        g_bound = G * carried
        acc = float(rng.uniform(5.0, 30.0))
        eff = max(g_bound * float(rng.uniform(1.3, 3.0)), inert * acc, 0.5)
        j = joints[[jj.name for jj in joints].index(arm[i])]
        j.coulomb = round(float(rng.uniform(0.02, 0.1)) * eff, 4) if friction else 0.0
        j.effort = round(eff + j.coulomb, 3)
        j.effort_in_urdf = not toml_efforts
    return Spec(name=name, links=links, joints=joints, arm=arm, held=held, tool=tool)


def random_move(spec: Spec, rng, fraction=0.8):
    """Random start and goal (URDF rad) within ``fraction`` of each arm joint's range."""
    lo, hi = spec.ranges()
    mid, half = (lo + hi) / 2, (hi - lo) / 2 * fraction
    a = rng.uniform(mid - half, mid + half)
    b = rng.uniform(mid - half, mid + half)
    return a, b


# ---------------------------------------------------------------------------- named robots
def _rod(name, m, length, axis="x"):
    """A uniform rod along +``axis`` from the origin."""
    k = "xyz".index(axis)
    com = [0.0, 0.0, 0.0]
    com[k] = length / 2
    t = m * length ** 2 / 12
    d = [t, t, t]
    d[k] = 1e-6
    return Link(name, mass=m, com=tuple(com), inertia=(d[0], 0, 0, d[1], 0, d[2]))


def two_link(vertical=True, lim_deg=175.0, effort=(60.0, 25.0), velocity=(3.0, 3.0)) -> Spec:
    """Two 1 m / 1 kg rods; vertical plane (gravity acts) or horizontal."""
    ax = (0, 1, 0) if vertical else (0, 0, 1)
    lo, hi = -math.radians(lim_deg), math.radians(lim_deg)
    links = [Link("base_link"), _rod("l1", 1.0, 1.0), _rod("l2", 1.0, 1.0), Link("tool")]
    joints = [Joint("j1", "revolute", "base_link", "l1", axis=ax, lower=lo, upper=hi, velocity=velocity[0], effort=effort[0]),
              Joint("j2", "revolute", "l1", "l2", xyz=(1, 0, 0), axis=ax, lower=lo, upper=hi, velocity=velocity[1], effort=effort[1]),
              Joint("tool_joint", "fixed", "l2", "tool", xyz=(1, 0, 0))]
    return Spec("two_link", links, joints, arm=["j1", "j2"], tool="tool")


# UR10-like (Universal Robots): joint origins, link masses and joint limits as in ros-industrial
# universal_robot ur10.urdf.xacro; inertias are rough figures of our own (a test robot, not a model).
UR10 = dict(d1=0.1273, a2=-0.612, a3=-0.5723, d4=0.163941, d5=0.1157, d6=0.0922,
            m=(7.1, 12.7, 4.27, 2.0, 2.0, 0.365), effort=(330, 330, 150, 54, 54, 54),
            velocity=(2.16, 2.16, 3.15, 3.2, 3.2, 3.2))


def ur10() -> Spec:
    u = UR10
    links = [Link("base_link", 4.0, (0, 0, 0), (0.0061, 0, 0, 0.0061, 0, 0.0112))]
    m = u["m"]
    links += [
        Link("shoulder_link", m[0], (0, 0, 0), (0.0314, 0, 0, 0.0314, 0, 0.0219)),
        Link("upper_arm_link", m[1], (0, 0, 0.306), (0.4217, 0, 0, 0.4217, 0, 0.0364)),
        Link("forearm_link", m[2], (0, 0, 0.28615), (0.1111, 0, 0, 0.1111, 0, 0.0109)),
        Link("wrist_1_link", m[3], (0, 0, 0), (0.0051, 0, 0, 0.0051, 0, 0.0055)),
        Link("wrist_2_link", m[4], (0, 0, 0), (0.0051, 0, 0, 0.0051, 0, 0.0055)),
        Link("wrist_3_link", m[5], (0, 0, 0), (0.0005, 0, 0, 0.0005, 0, 0.0006)),
        Link("tool0"),
    ]
    tp = 2 * math.pi
    e, v = u["effort"], u["velocity"]
    J = lambda i, name, par, ch, xyz, rpy, ax: Joint(name, "revolute", par, ch, xyz=xyz, rpy=rpy, axis=ax,  # noqa: E731
                                                     lower=-tp, upper=tp, velocity=v[i], effort=e[i])
    joints = [
        J(0, "shoulder_pan_joint", "base_link", "shoulder_link", (0, 0, u["d1"]), (0, 0, 0), (0, 0, 1)),
        J(1, "shoulder_lift_joint", "shoulder_link", "upper_arm_link", (0, 0.220941, 0), (0, math.pi / 2, 0), (0, 1, 0)),
        J(2, "elbow_joint", "upper_arm_link", "forearm_link", (0, -0.1719, 0.612), (0, 0, 0), (0, 1, 0)),
        J(3, "wrist_1_joint", "forearm_link", "wrist_1_link", (0, 0, 0.5723), (0, math.pi / 2, 0), (0, 1, 0)),
        J(4, "wrist_2_joint", "wrist_1_link", "wrist_2_link", (0, 0.1149, 0), (0, 0, 0), (0, 0, 1)),
        J(5, "wrist_3_joint", "wrist_2_link", "wrist_3_link", (0, 0, 0.1157), (0, 0, 0), (0, 1, 0)),
        Joint("ee_fixed_joint", "fixed", "wrist_3_link", "tool0", xyz=(0, 0.0922, 0), rpy=(0, 0, math.pi / 2)),
    ]
    return Spec("ur10", links, joints, arm=[j.name for j in joints[:6]], tool="tool0")


def with_gripper(spec: Spec, kind: str) -> Spec:
    """``spec`` with a gripper on its tool link: "panda" (prismatic fingers, one a mimic), "talos"
    (a revolute leader with mimic followers), "z1" (one revolute gripper joint)."""
    import copy

    s = copy.deepcopy(spec)
    rng = np.random.default_rng(0)
    tip = s.tool
    s.links.append(Link("hand", 0.7, (0, 0, 0.03), box_inertia(rng, 0.7, (0.2, 0.06, 0.06))))
    s.joints.append(Joint("hand_joint", "fixed", tip, "hand", xyz=(0, 0, 0.0)))
    fm = 0.015
    if kind == "panda":
        s.links += [Link("leftfinger", fm, (0, 0, 0.02), box_inertia(rng, fm, (0.01, 0.02, 0.04))),
                    Link("rightfinger", fm, (0, 0, 0.02), box_inertia(rng, fm, (0.01, 0.02, 0.04)))]
        s.joints += [Joint("finger_joint1", "prismatic", "hand", "leftfinger", xyz=(0, 0, 0.0584), axis=(0, 1, 0),
                           lower=0.0, upper=0.04, velocity=0.2, effort=20.0),
                     Joint("finger_joint2", "prismatic", "hand", "rightfinger", xyz=(0, 0, 0.0584), axis=(0, -1, 0),
                           lower=0.0, upper=0.04, velocity=0.2, effort=20.0, mimic=("finger_joint1", 1.0, 0.0))]
        s.held = {"finger_joint1": 0.0, "finger_joint2": 0.0}
    elif kind == "talos":
        for nm in ("gripper_motor_double_link", "gripper_inner_double_link", "gripper_fingertip_1_link"):
            s.links.append(Link(nm, fm, (0, 0, 0.02), box_inertia(rng, fm, (0.01, 0.02, 0.04))))
        s.joints += [
            Joint("gripper_joint", "revolute", "hand", "gripper_motor_double_link", xyz=(0, 0.02, 0.05), axis=(1, 0, 0),
                  lower=-0.959931, upper=0.0, velocity=1.0, effort=1.0),
            Joint("gripper_inner_double_joint", "revolute", "hand", "gripper_inner_double_link", xyz=(0, -0.02, 0.05),
                  axis=(1, 0, 0), lower=-0.8, upper=0.2, velocity=1.0, effort=1.0, mimic=("gripper_joint", 1.0, 0.0)),
            Joint("gripper_fingertip_1_joint", "revolute", "gripper_motor_double_link", "gripper_fingertip_1_link",
                  xyz=(0, 0, 0.04), axis=(1, 0, 0), lower=0.0, upper=1.0, velocity=1.0, effort=1.0,
                  mimic=("gripper_joint", -1.0, 0.0)),
        ]
        # neutral: 0 is inside every range, and the followers follow it
        s.held = {"gripper_joint": 0.0, "gripper_inner_double_joint": 0.0, "gripper_fingertip_1_joint": 0.0}
    elif kind == "z1":
        s.links.append(Link("gripperMover", 0.1, (0.02, 0, 0), box_inertia(rng, 0.1, (0.04, 0.02, 0.02))))
        s.joints.append(Joint("jointGripper", "revolute", "hand", "gripperMover", xyz=(0.05, 0, 0.05), axis=(0, 1, 0),
                              lower=-1.5, upper=0.0, velocity=3.0, effort=20.0))
        s.held = {"jointGripper": 0.0}
    else:
        raise ValueError(kind)
    s.name = f"{spec.name}_{kind}"
    return s


# ---------------------------------------------------------------------------- independent check
def full_model(spec: Spec):
    """pinocchio model of the whole URDF (every joint free, continuous joints as pinocchio makes
    them), built from the complete twin: independent of gen2pac's loader."""
    import pinocchio as pin

    model = pin.buildModelFromXML(urdf(spec, full=True))
    model.gravity.linear = np.array([0.0, 0.0, -G])
    return model


def full_q(spec: Spec, model, q_arm):
    """The full model's configuration: arm angles, held joints at their values, mimics following."""
    import pinocchio as pin

    q = pin.neutral(model)
    values = dict(spec.held)
    for name, x in zip(spec.arm, q_arm):
        values[name] = float(x)
    for j in spec.joints:
        if j.mimic and j.mimic[0] in values:
            values[j.name] = j.mimic[1] * values[j.mimic[0]] + j.mimic[2]
    for name, x in values.items():
        jid = model.getJointId(name)
        jm = model.joints[jid]
        if jm.nq == 2:  # continuous: (cos, sin)
            q[jm.idx_q:jm.idx_q + 2] = (math.cos(x), math.sin(x))
        else:
            q[jm.idx_q] = x
    return q


def arm_v_index(spec: Spec, model):
    return [model.joints[model.getJointId(n)].idx_v for n in spec.arm]


def read_csv(path: Path):
    """Header and data of a trajectory.csv, without its ``move`` column (which leg a row is in)."""
    rows = path.read_text().splitlines()
    head = rows[0].split(",")
    data = np.array([[float(x) for x in r.split(",")] for r in rows[1:]])
    if "move" in head:
        k = head.index("move")
        head = head[:k] + head[k + 1:]
        data = np.delete(data, k, axis=1)
    return head, data


def friction_direction(q, qd):
    """(the direction Coulomb friction acts in per row and joint, whether it is known): sign(qd)
    where a joint moves (|qd| above the 8th decimal); at the first and last row, at rest, the
    direction of the motion that follows / precedes when the next / previous row shows it
    (breakaway, stopping); elsewhere at rest unknown (0, not strict: friction anywhere in
    [-f_c, f_c])."""
    moving = np.abs(qd) > 1.5e-8
    direction = np.where(moving, np.sign(qd), 0.0)
    strict = moving.copy()
    if len(q) > 1:
        for row, other in ((0, 1), (-1, -2)):
            step = (q[other] - q[row]) * (1 if row == 0 else -1)
            shows = ~moving[row] & (np.abs(step) > 1e-7)
            direction[row] = np.where(shows, np.sign(step), direction[row])
            strict[row] |= shows
    return direction, strict


def check_rows(spec: Spec, csv_path: Path) -> dict:
    """Re-check every row of a trajectory.csv against the spec's limits.

    Torques are recomputed from the written q, qd, qdd with pinocchio rnea on the full model (held
    joints at rest) plus Coulomb friction: ``f_c sign(qd)`` where a joint moves (|qd| above the
    8th decimal); at the first and last row, where every joint is at rest, in the direction of the
    motion that follows or precedes (breakaway, stopping) when the next/previous row shows it;
    elsewhere at rest friction takes any value in [-f_c, f_c], so the written torque must lie
    within f_c of rnea. Returns peak uses (fractions of the limits), the worst disagreement of a
    written torque with the recomputed one (fraction of its limit), and the recomputed torques."""
    import pinocchio as pin

    head, d = read_csv(csv_path)
    n = len(spec.arm)
    assert len(head) == 1 + 4 * n, head
    t, q, qd, qdd, tau_w = d[:, 0], d[:, 1:1 + n], d[:, 1 + n:1 + 2 * n], d[:, 1 + 2 * n:1 + 3 * n], d[:, 1 + 3 * n:]
    model = full_model(spec)
    data = model.createData()
    iv = arm_v_index(spec, model)
    vmax, tmax, fc = spec.limits()
    lo, hi = spec.ranges()
    rnea = np.zeros_like(q)
    for k in range(len(t)):
        qq = full_q(spec, model, q[k])
        v = np.zeros(model.nv)
        a = np.zeros(model.nv)
        v[iv] = qd[k]
        a[iv] = qdd[k]
        rnea[k] = pin.rnea(model, data, qq, v, a)[iv]
    direction, strict = friction_direction(q, qd)
    tau = rnea + fc * direction
    # at rest without a shown direction: the written torque is rnea plus some friction in [-f_c, f_c]
    free = ~strict
    excess_free = np.maximum(np.abs(tau_w - rnea) - fc, 0.0)
    mismatch = np.where(free, excess_free, np.abs(tau - tau_w)) / tmax
    use_t = np.where(free, np.abs(tau_w), np.abs(tau)) / tmax
    return {
        "rows": len(t),
        "duration": float(t[-1]),
        "torque": float(use_t.max()),
        "velocity": float(np.max(np.abs(qd) / vmax)),
        "position_excess_rad": float(max(np.max(lo - q), np.max(q - hi), 0.0)),
        "torque_mismatch": float(mismatch.max()),
        "end_speed": float(max(np.abs(qd[0]).max(), np.abs(qd[-1]).max())),
        "tau": tau,
        "t": t,
    }
