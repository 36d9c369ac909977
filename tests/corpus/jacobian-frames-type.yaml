# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 9, joint -, field jacobian.frames: frames must be a list
name: arm
convention: modified
parameters:
  l1: 0.5
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
jacobian: {frames: 1}
