# An industrial 6R arm in standard DH with a shoulder offset a1, like a KUKA KR 6
# R900 (lengths from its datasheet, rounded); frames and signs are this file's.
name: kr6
description: KUKA KR 6 R900-like industrial arm (standard DH, a1 offset, spherical wrist)
convention: standard
angle_unit: deg
parameters:
  d1: 0.400     # m
  a1: 0.025     # shoulder offset, m
  a2: 0.455     # m
  a3: 0.035     # m
  d4: 0.420     # m
  d6: 0.080     # flange, m
joints:
  - {type: revolute, alpha: -90, a: a1, d: d1, limits: [-170, 170]}
  - {type: revolute, alpha: 0,   a: a2, d: 0,  limits: [-190, 45]}
  - {type: revolute, alpha: -90, a: a3, d: 0,  limits: [-120, 156]}
  - {type: revolute, alpha: 90,  a: 0,  d: d4, limits: [-185, 185]}
  - {type: revolute, alpha: -90, a: 0,  d: 0,  limits: [-120, 120]}
  - {type: revolute, alpha: 0,   a: 0,  d: d6, limits: [-350, 350]}
