# Planar arm with three parallel revolute joints; the tool is a DH row at the tip.
name: planar3r
description: Planar 3R arm
convention: modified
angle_unit: rad
parameters:
  l1: 0.5
  l2: 0.4
  l3: 0.2
joints:
  - {type: revolute, alpha: 0, a: 0,  d: 0}
  - {type: revolute, alpha: 0, a: l1, d: 0}
  - {type: revolute, alpha: 0, a: l2, d: 0}
tool: {a: l3}
