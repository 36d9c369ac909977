# Universal Robots UR5, standard (classical) DH as published by the maker;
# joint speed limits 180 deg/s (UR5 technical specifications).
name: ur5
description: Universal Robots UR5 (standard DH)
convention: standard
angle_unit: rad
parameters:
  d1: 0.089159
  a2: -0.425
  a3: -0.39225
  d4: 0.10915
  d5: 0.09465
  d6: 0.0823
joints:
  - {type: revolute, alpha: pi/2,  a: 0,  d: d1, limits: [-2*pi, 2*pi], velocity: pi}
  - {type: revolute, alpha: 0,     a: a2, d: 0,  limits: [-2*pi, 2*pi], velocity: pi}
  - {type: revolute, alpha: 0,     a: a3, d: 0,  limits: [-2*pi, 2*pi], velocity: pi}
  - {type: revolute, alpha: pi/2,  a: 0,  d: d4, limits: [-2*pi, 2*pi], velocity: pi}
  - {type: revolute, alpha: -pi/2, a: 0,  d: d5, limits: [-2*pi, 2*pi], velocity: pi}
  - {type: revolute, alpha: 0,     a: 0,  d: d6, limits: [-2*pi, 2*pi], velocity: pi}
