# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 9, joint 2, field name: name 'l1' is already used by a parameter
name: arm
convention: modified
parameters:
  l1: 0.5
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
  - {name: l1, type: revolute, alpha: 0, a: 0, d: 0}
