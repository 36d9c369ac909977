# Franka Emika Panda, modified DH as published by Franka; the tool is the flange;
# joint speed limits from Franka's robot and interface specifications.
name: panda
description: Franka Emika Panda (7 joints, modified DH), flange as tool
convention: modified
angle_unit: rad
parameters:
  d1: 0.333
  d3: 0.316
  a4: 0.0825
  d5: 0.384
  a7: 0.088
  df: 0.107       # flange
joints:
  - {type: revolute, alpha: 0,     a: 0,   d: d1, limits: [-2.8973, 2.8973], velocity: 2.1750}
  - {type: revolute, alpha: -pi/2, a: 0,   d: 0,  limits: [-1.7628, 1.7628], velocity: 2.1750}
  - {type: revolute, alpha: pi/2,  a: 0,   d: d3, limits: [-2.8973, 2.8973], velocity: 2.1750}
  - {type: revolute, alpha: pi/2,  a: a4,  d: 0,  limits: [-3.0718, -0.0698], velocity: 2.1750}
  - {type: revolute, alpha: -pi/2, a: -a4, d: d5, limits: [-2.8973, 2.8973], velocity: 2.6100}
  - {type: revolute, alpha: pi/2,  a: 0,   d: 0,  limits: [-0.0175, 3.7525], velocity: 2.6100}
  - {type: revolute, alpha: pi/2,  a: a7,  d: 0,  limits: [-2.8973, 2.8973], velocity: 2.6100}
tool: {d: df}
