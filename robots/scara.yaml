# SCARA: two parallel revolute joints, a vertical prismatic joint and a roll.
# All axes are vertical (alpha = 0); the tool frame points down.
name: scara
description: SCARA arm (RRPR)
convention: modified
angle_unit: deg
parameters:
  d1: 0.40        # column height, m
  l1: 0.325       # inner arm, m
  l2: 0.225       # outer arm, m
  dt: 0.05        # quill to tool tip, m
joints:
  - {type: revolute,  alpha: 0, a: 0,  d: d1, limits: [-132, 132]}
  - {type: revolute,  alpha: 0, a: l1, d: 0,  limits: [-141, 141]}
  - {type: prismatic, alpha: 0, a: l2, theta: 0, limits: [-0.2, 0]}
  - {type: revolute,  alpha: 0, a: 0,  d: 0,  limits: [-360, 360]}
tool: {xyz: [0, 0, -dt], rpy: [180, 0, 0]}
