# kinegen must reject this file with exit status 2, writing nothing:
# expect: line 3, joint -, field joints: missing field 'joints'
name: arm
convention: modified
