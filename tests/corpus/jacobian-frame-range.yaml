# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 9, joint -, field jacobian.renaud: '4' is not a link frame index 0..1
name: arm
convention: modified
parameters:
  l1: 0.5
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
jacobian: {renaud: [1, 4]}
