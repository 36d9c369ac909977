# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 9, joint 2, field name: must be an ASCII identifier
name: arm
convention: modified
parameters:
  l1: 0.5
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
  - {name: épaule, type: revolute, alpha: 0, a: 0, d: 0}
