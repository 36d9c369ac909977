# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 3, joint -, field name: must be a string
name: 5
convention: modified
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
