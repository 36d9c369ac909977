# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 6, joint -, field parameters: 'j1' clashes with a name from <math.h>
name: arm
convention: modified
parameters:
  j1: 0.5
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
