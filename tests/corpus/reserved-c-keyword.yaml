# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 6, joint -, field parameters: 'int' is a C keyword
name: arm
convention: modified
parameters:
  int: 0.5
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
