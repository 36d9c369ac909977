# Universal Robots UR10 (CB3 series): 6R collaborative arm, standard (classical) DH. Dimensions: Universal Robots,
# "DH Parameters for calculations of kinematics and dynamics" (support article, CB3 table),
# https://www.universal-robots.com/articles/ur/application-installation/dh-parameters-for-calculations-of-kinematics-and-dynamics/ ;
# the same dh_parameters as ros-industrial/universal_robot ur_description/config/ur10_default.yaml (commit 2886f1dd30541e222512c0cb1dd2a3ba35f29bda).
# q = 0 is the UR controller zero; joint directions are the controller's (frame 0 = the controller's
# Base frame, frame 6 = tool0 / tool flange). Limits: +-360 deg per joint as UR states them.
# Axes 2, 3, 4 parallel, axes 5 and 6 meeting: the three-parallel-axes closed-form IK (issue 17).
name: ur10
description: Universal Robots UR10 (CB3), 10 kg payload, 1.3 m reach
convention: standard
angle_unit: deg
parameters:
  d1: 0.1273
  a2: -0.612
  a3: -0.5723
  d4: 0.163941
  d5: 0.1157
  d6: 0.0922
joints:
  - {type: revolute, alpha: 90,  a: 0,  d: d1, limits: [-360, 360]}
  - {type: revolute, alpha: 0,   a: a2, d: 0,  limits: [-360, 360]}
  - {type: revolute, alpha: 0,   a: a3, d: 0,  limits: [-360, 360]}
  - {type: revolute, alpha: 90,  a: 0,  d: d4, limits: [-360, 360]}
  - {type: revolute, alpha: -90, a: 0,  d: d5, limits: [-360, 360]}
  - {type: revolute, alpha: 0,   a: 0,  d: d6, limits: [-360, 360]}
