# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 13, joint 2, field limit: unknown field 'limit' (did you mean 'limits'?
name: arm
convention: modified
parameters:
  l1: 0.5
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
  - type: revolute
    alpha: 0
    a: l1
    d: 0
    limit: [0, 1]
