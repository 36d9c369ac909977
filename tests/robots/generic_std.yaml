# Exercises every path of the derivation: non-quarter alpha and offsets,
# a prismatic joint with a constant non-zero theta, degrees, parameters
# built from parameters, and general base and tool poses.
name: generic_std
convention: standard
angle_unit: deg
parameters:
  l2: 0.3
  l3: l2 + 0.05
  tw: 17.5
joints:
  - {type: revolute,  alpha: 0,    a: 0,   d: 0.1, offset: 90}
  - {type: revolute,  alpha: 25,   a: l2,  d: 0.02, offset: 10}
  - {type: prismatic, alpha: -90,  a: 0.1, theta: tw, offset: 0.2, limits: [-0.1, 0.3]}
  - {type: revolute,  alpha: 0,    a: l3,  d: 0,   offset: -180}
  - {type: revolute,  alpha: 180,  a: 0,   d: 0.05}
base: {xyz: [0.1, -0.2, 0.3], rpy: [10, -20, 30]}
tool: {xyz: [0, 0.02, 0.1], rpy: [90, 0, 45]}
jacobian: {renaud: [1, 3], frames: [0, 2, 5]}
