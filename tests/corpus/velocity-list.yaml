# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 9, joint 2, field velocity: must be a number or an expression
name: arm
convention: modified
parameters:
  l1: 0.5
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
  - {type: revolute, alpha: 0, a: l1, d: 0, velocity: [1, 2]}
