# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 9, joint 2, field name: name 'j' is already used by a joint
name: arm
convention: modified
parameters:
  l1: 0.5
joints:
  - {name: j, type: revolute, alpha: 0, a: 0, d: 0}
  - {name: j, type: revolute, alpha: 0, a: 0, d: 0}
