# Universal Robots UR16e: 6R collaborative arm, standard (classical) DH. Dimensions: Universal Robots,
# "DH Parameters for calculations of kinematics and dynamics" (support article, e-Series table),
# https://www.universal-robots.com/articles/ur/application-installation/dh-parameters-for-calculations-of-kinematics-and-dynamics/ ;
# cross-checked against UniversalRobots/Universal_Robots_ROS2_Description config/ur16e/default_kinematics.yaml
# + urdf/ur_macro.xacro (commit 2221ec0f720fb1af99339eb891639b499b62f1da), base_link_inertia -> tool0.
# The UR16e rows were not legible in the stored copy of that page (it was cut off
# after the UR10e); its numbers here are the ROS default_kinematics values, which
# reproduce the UR DH product to 1e-9 m (see the cross-check).
# q = 0 is the UR controller zero; joint directions are the controller's (frame 0 = the controller's
# Base frame, frame 6 = tool0 / tool flange). Limits: +-360 deg per joint as UR states them.
# Checked in tests/test_ur_family.py: FK against the ROS 2 description's default_kinematics.yaml (vendored in tests/data/ur_ros2/).
name: ur16e
description: Universal Robots UR16e (e-Series), 6-axis collaborative arm
convention: standard
angle_unit: deg
parameters:
  d1: 0.1807
  a2: -0.4784
  a3: -0.36
  d4: 0.17415
  d5: 0.11985
  d6: 0.11655
joints:
  - {type: revolute, alpha: 90,  a: 0,  d: d1, limits: [-360, 360]}
  - {type: revolute, alpha: 0,   a: a2, d: 0,  limits: [-360, 360]}
  - {type: revolute, alpha: 0,   a: a3, d: 0,  limits: [-360, 360]}
  - {type: revolute, alpha: 90,  a: 0,  d: d4, limits: [-360, 360]}
  - {type: revolute, alpha: -90, a: 0,  d: d5, limits: [-360, 360]}
  - {type: revolute, alpha: 0,   a: 0,  d: d6, limits: [-360, 360]}
