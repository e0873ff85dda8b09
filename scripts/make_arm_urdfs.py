#!/usr/bin/env python3
"""Writes config/vehicles/mink_feeder_arm_{single,double}_{prismatic,revolute}.urdf:
the mink feeder of mink_feeder.urdf with its 30 kg fixed 'feeding_arm' block
replaced by a fodder pump and one or two two-joint arms ending at outlet links.

Every dimension is an estimate (the thesis shows the four candidates only as
a figure); config/vehicles/README.md ("Feeding arms") derives each one.
Run from the repository root; the files are committed, so this is needed only
to change a dimension.
"""
import math
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parent.parent
BASE = ROOT / "config" / "vehicles" / "mink_feeder.urdf"

# Frame: base_link at the rear-axle centre at axle height (0.2032 m).
MAST_X = 1.05          # arm base ahead of the rear axle (the old block's CG)
MAST_Y = 0.30          # on the body's side (body half width 0.35 m)
MAST_Z = 0.50          # 0.70 m above ground, over the body top (0.47 m)
DOUBLE_SHIFT = 0.50    # double-sided: arms half a 1.0 m cage length apart
PUMP_KG = {1: 18.0, 2: 6.0}
LINK1_KG, LINK2_KG = 8.0, 4.0   # revolute: upper arm, forearm
LIFT_KG, BEAM_KG = 4.0, 8.0     # prismatic: lift carriage, beam with spout


def box_inertia(m, x, y, z):
    return (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12)


def cyl_inertia(m, r, l):  # axis along z
    i = m * (3 * r * r + l * l) / 12
    return (i, i, m * r * r / 2)


def inertial(m, xyz, i):
    return (f'    <inertial>\n      <origin xyz="{xyz}" rpy="0 0 0"/>\n'
            f'      <mass value="{m:g}"/>\n'
            f'      <inertia ixx="{i[0]:.5f}" ixy="0" ixz="0" iyy="{i[1]:.5f}" iyz="0" izz="{i[2]:.5f}"/>\n'
            f'    </inertial>\n')


def collision(xyz, geometry):
    return (f'    <collision>\n      <origin xyz="{xyz}" rpy="0 0 0"/>\n'
            f'      <geometry>{geometry}</geometry>\n    </collision>\n')


def prismatic_arm(side, x):
    """side +1: left (+y), -1: right (-y). Joint 1 lifts a carriage up the
    mast 0..0.8 m; joint 2 slides the beam out 0..0.6 m; the spout hangs from
    the beam's end. The outlet is at |y| = 0.45 + reach, z = 0.25 + lift
    (body frame): the beam rises with the lift, so it clears the cage fronts
    before it reaches out."""
    s = side
    tag = "left" if s > 0 else "right"
    y = s * MAST_Y
    out = []
    # Lift carriage: a 0.08 x 0.08 x 0.12 m block running up the mast.
    out.append(f'  <link name="arm_{tag}_carriage">\n'
               + inertial(LIFT_KG, "0 0 0", box_inertia(LIFT_KG, 0.08, 0.08, 0.12))
               + collision("0 0 0", '<box size="0.08 0.08 0.12"/>')
               + '  </link>\n')
    out.append(f'  <joint name="arm_{tag}_lift" type="prismatic">\n'
               f'    <parent link="base_link"/><child link="arm_{tag}_carriage"/>\n'
               f'    <origin xyz="{x:g} {y:g} {MAST_Z:g}" rpy="0 0 0"/>\n'
               f'    <axis xyz="0 0 1"/>\n'
               f'    <limit lower="0" upper="0.8" velocity="0.2" effort="300"/>\n'
               f'  </joint>\n')
    # Beam: a 0.30 m beam (0.10 x 0.30 x 0.08 m) sliding out of the
    # carriage, retracted over the body's side (y from 0.15 to 0.45 m), and
    # the spout, a 0.25 m tube (radius 0.03 m) hanging from its outer end.
    i_beam = box_inertia(BEAM_KG, 0.10, 0.30, 0.08)
    out.append(f'  <link name="arm_{tag}_beam">\n'
               + inertial(BEAM_KG, f"0 {s * 0.05:g} -0.04", i_beam)
               + collision("0 0 0", '<box size="0.1 0.3 0.08"/>')
               + collision(f"0 {s * 0.15:g} -0.125", '<cylinder radius="0.03" length="0.25"/>')
               + '  </link>\n')
    out.append(f'  <joint name="arm_{tag}_reach" type="prismatic">\n'
               f'    <parent link="arm_{tag}_carriage"/><child link="arm_{tag}_beam"/>\n'
               f'    <origin xyz="0 0 0" rpy="0 0 0"/>\n'
               f'    <axis xyz="0 {s:g} 0"/>\n'
               f'    <limit lower="0" upper="0.6" velocity="0.2" effort="200"/>\n'
               f'  </joint>\n')
    out.append(outlet(tag, "arm_%s_beam" % tag, f"0 {s * 0.15:g} -0.25"))
    return "".join(out)


def revolute_arm(side, x):
    """A planar shoulder-elbow arm in the y-z plane: upper arm 0.45 m,
    forearm 0.40 m, both turning about the body's x axis. At zero (folded,
    for transport) the upper arm stands up from the shoulder and the forearm
    hangs down beside it, the outlet 0.05 m above the shoulder."""
    s = side
    tag = "left" if s > 0 else "right"
    y = s * MAST_Y
    # About +x, a positive angle turns +z towards -y: the right arm (s = -1)
    # leans out with a positive shoulder angle, the left arm is its mirror
    # image. The elbow turns almost a full circle either way.
    lo1, hi1 = (-0.5, 2.6) if s < 0 else (-2.6, 0.5)
    lo2, hi2 = (-3.0, 3.0)
    out = []
    out.append(f'  <link name="arm_{tag}_upper">\n'
               + inertial(LINK1_KG, "0 0 0.225", box_inertia(LINK1_KG, 0.06, 0.06, 0.45))
               + collision("0 0 0.225", '<box size="0.06 0.06 0.45"/>')
               + '  </link>\n')
    out.append(f'  <joint name="arm_{tag}_shoulder" type="revolute">\n'
               f'    <parent link="base_link"/><child link="arm_{tag}_upper"/>\n'
               f'    <origin xyz="{x:g} {y:g} {MAST_Z:g}" rpy="0 0 0"/>\n'
               f'    <axis xyz="1 0 0"/>\n'
               f'    <limit lower="{lo1:g}" upper="{hi1:g}" velocity="0.5" effort="120"/>\n'
               f'  </joint>\n')
    out.append(f'  <link name="arm_{tag}_forearm">\n'
               + inertial(LINK2_KG, "0 0 -0.2", box_inertia(LINK2_KG, 0.05, 0.05, 0.40))
               + collision("0 0 -0.2", '<box size="0.05 0.05 0.4"/>')
               + '  </link>\n')
    out.append(f'  <joint name="arm_{tag}_elbow" type="revolute">\n'
               f'    <parent link="arm_{tag}_upper"/><child link="arm_{tag}_forearm"/>\n'
               f'    <origin xyz="0 0 0.45" rpy="0 0 0"/>\n'
               f'    <axis xyz="1 0 0"/>\n'
               f'    <limit lower="{lo2:g}" upper="{hi2:g}" velocity="0.5" effort="60"/>\n'
               f'  </joint>\n')
    out.append(outlet(tag, "arm_%s_forearm" % tag, "0 0 -0.4"))
    return "".join(out)


def outlet(tag, parent, xyz):
    return (f'  <link name="outlet_{tag}">\n'
            + collision("0 0 0", '<box size="0.04 0.04 0.04"/>')
            + '  </link>\n'
            f'  <joint name="outlet_{tag}_joint" type="fixed">\n'
            f'    <parent link="{parent}"/><child link="outlet_{tag}"/>\n'
            f'    <origin xyz="{xyz}" rpy="0 0 0"/>\n'
            f'  </joint>\n')


def make(sides, kind):
    base = BASE.read_text()
    block = re.compile(r"  <!-- Fodder pump and single-sided prismatic feeding arm.*?"
                       r"<joint name=\"feeding_arm_joint\".*?</joint>\n", re.S)
    assert block.search(base), "mink_feeder.urdf has no feeding_arm block"
    pump_kg = PUMP_KG[sides]
    arms_kg = 30.0 - pump_kg
    desc = {1: "single-sided (right)", 2: "double-sided"}[sides]
    joint = {"prismatic": "two prismatic joints (lift, reach out)",
             "revolute": "two revolute joints (shoulder, elbow) about the body's x"}[kind]
    text = (f"  <!-- Fodder pump {pump_kg:g} kg, and a {desc} feeding arm with {joint}:\n"
            f"       {arms_kg:g} kg of arm links. The pump and arms replace the 30 kg\n"
            f"       'feeding_arm' block of mink_feeder.urdf; dimensions in\n"
            f"       config/vehicles/README.md, \"Feeding arms\". Generated by\n"
            f"       scripts/make_arm_urdfs.py. -->\n"
            f'  <link name="fodder_pump">\n'
            + inertial(pump_kg, "1.05 0 0.647", box_inertia(pump_kg, 0.4, 0.6, 0.4))
            + '  </link>\n'
            '  <joint name="fodder_pump_joint" type="fixed">\n'
            '    <parent link="base_link"/><child link="fodder_pump"/>\n'
            '    <origin xyz="0 0 0" rpy="0 0 0"/>\n'
            '  </joint>\n')
    arm = prismatic_arm if kind == "prismatic" else revolute_arm
    if sides == 1:
        text += arm(-1, MAST_X)
    else:
        text += arm(-1, MAST_X - DOUBLE_SHIFT / 2) + arm(+1, MAST_X + DOUBLE_SHIFT / 2)
    out = block.sub(lambda _: text, base)
    name = f"mink_feeder_arm_{'single' if sides == 1 else 'double'}_{kind}"
    out = out.replace('<robot name="mink_feeder">', f'<robot name="{name}">')
    path = ROOT / "config" / "vehicles" / f"{name}.urdf"
    path.write_text(out)
    print(path.relative_to(ROOT))


for sides in (1, 2):
    for kind in ("prismatic", "revolute"):
        make(sides, kind)
