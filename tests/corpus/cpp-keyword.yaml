# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 6, joint -, field parameters: is a C++ keyword
name: arm
convention: modified
parameters:
  template: 0.5
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
