# Rig calibration T_camera_projector (the paper's T_p^c, inverse of T_c^p): maps projector optical
# frame coordinates into the camera optical frame (both x right, y down, z forward).
# Values = params/sim_rig.yaml given_calibration.T_camera_projector (as of 2026-12-13):
# translation [0.013, 0.102, 0.01] m (projector ~10 cm below the camera), rotation
# rpy [-1.8, 0.8, 0.3] deg with R = Rz(yaw) Ry(pitch) Rx(roll), written here as a quaternion.
rig_extrinsics:
  parent_frame: camera_optical_frame
  child_frame: projector_optical_frame
  translation_m: [0.013, 0.102, 0.01]
  rotation_xyzw: [-0.0157251553, 0.0069392545, 0.0027272606, 0.9998485527]
