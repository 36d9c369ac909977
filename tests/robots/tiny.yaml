name: tiny
convention: modified
parameters:
  l1: 0.5
joints:
  - {type: revolute, alpha: 0, a: 0,  d: 0}
  - {type: revolute, alpha: 0, a: l1, d: 0}
