# The chapter's anthropomorphic arm with spherical wrist (Table 19.1, Figure 19.4).
name: anthropomorphic
description: Anthropomorphic arm with spherical wrist, Table 19.1
convention: modified
angle_unit: rad
parameters:
  l3: 0.45        # upper arm, m
  d4: 0.40        # forearm, m
joints:
  - {type: revolute, alpha: 0,     a: 0,  d: 0,  limits: [-pi, pi]}
  - {type: revolute, alpha: pi/2,  a: 0,  d: 0,  limits: [-pi, pi]}
  - {type: revolute, alpha: 0,     a: l3, d: 0,  limits: [-pi, pi]}
  - {type: revolute, alpha: -pi/2, a: 0,  d: d4, limits: [-pi, pi]}
  - {type: revolute, alpha: pi/2,  a: 0,  d: 0,  limits: [-pi, pi]}
  - {type: revolute, alpha: -pi/2, a: 0,  d: 0,  limits: [-pi, pi]}
