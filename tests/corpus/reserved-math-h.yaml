# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 6, joint -, field parameters: clashes with a name from <math.h>
name: arm
convention: modified
parameters:
  y0: 0.5
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
