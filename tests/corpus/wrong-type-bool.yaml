# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 9, joint 2, field alpha: must be a number or an expression, got 'no'
name: arm
convention: modified
parameters:
  l1: 0.5
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
  - {type: revolute, alpha: no, a: 0, d: 0}
