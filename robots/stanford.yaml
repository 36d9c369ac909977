# Stanford arm: two revolute joints, a prismatic boom, spherical wrist (modified DH).
name: stanford
description: Stanford arm (RRP + spherical wrist)
convention: modified
angle_unit: rad
parameters:
  d1: 0.412       # column height, m
  d2: 0.154       # shoulder offset, m
  d6: 0.263       # wrist centre to tool flange, m
joints:
  - {type: revolute,  alpha: 0,     a: 0, d: d1, limits: [-pi, pi]}
  - {type: revolute,  alpha: -pi/2, a: 0, d: d2, limits: [-pi/2, pi/2]}
  - {type: prismatic, alpha: pi/2,  a: 0, theta: 0, limits: [0.3, 1.2]}
  - {type: revolute,  alpha: 0,     a: 0, d: 0,  limits: [-pi, pi]}
  - {type: revolute,  alpha: -pi/2, a: 0, d: 0,  limits: [-pi/2, pi/2]}
  - {type: revolute,  alpha: pi/2,  a: 0, d: 0,  limits: [-pi, pi]}
tool: {xyz: [0, 0, d6]}
