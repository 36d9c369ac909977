# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 4, joint -, field convention: 'craig' is not one of
name: arm
convention: craig
parameters:
  l1: 0.5
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
