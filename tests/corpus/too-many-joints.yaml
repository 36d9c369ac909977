# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 6, joint -, field joints: 17 joints; at most 16 are supported
name: arm
convention: modified
joints:
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
  - {type: revolute, alpha: 0, a: 0.1, d: 0}
