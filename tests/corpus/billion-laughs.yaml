# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 5, joint -, field -: anchors and aliases are not supported
name: arm
convention: modified
lol: &a [x, x, x, x, x, x, x, x, x]
lol2: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]
lol3: [*b, *b, *b, *b, *b, *b, *b, *b, *b]
joints:
  - {type: revolute, alpha: 0, a: 0, d: 0}
