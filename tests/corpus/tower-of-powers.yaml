# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 9, joint 2, field a: '**' is not allowed
name: arm
convention: modified
parameters:
  l1: 0.5
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
  - {type: revolute, alpha: 0, a: "2**2**2**2**2", d: 0}
