# Unimation PUMA 560, modified DH as in Craig, Introduction to Robotics, Table 3.4.
name: puma560
description: Unimation PUMA 560 (Craig's modified DH parameters)
convention: modified
angle_unit: deg
parameters:
  a2: 0.4318      # m
  a3: 0.0203      # m
  d3: 0.15005     # shoulder offset, m
  d4: 0.4318      # m
joints:
  - {name: waist,    type: revolute, alpha: 0,   a: 0,  d: 0,  limits: [-160, 160]}
  - {name: shoulder, type: revolute, alpha: -90, a: 0,  d: 0,  limits: [-225, 45]}
  - {name: elbow,    type: revolute, alpha: 0,   a: a2, d: d3, limits: [-45, 225]}
  - {name: wrist1,   type: revolute, alpha: -90, a: a3, d: d4, limits: [-110, 170]}
  - {name: wrist2,   type: revolute, alpha: 90,  a: 0,  d: 0,  limits: [-100, 100]}
  - {name: wrist3,   type: revolute, alpha: -90, a: 0,  d: 0,  limits: [-266, 266]}
