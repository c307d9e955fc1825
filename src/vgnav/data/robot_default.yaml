# vgnav robot configuration: the documented default.
# Every value can be overridden by a file given with --robot FILE; a file
# that names only some keys keeps the defaults for the others.
# Angles take _deg or _rad suffixes (rates _deg_s / _rad_s, accelerations
# _deg_s2 / _rad_s2); lengths are in metres (_m), times in seconds.
base:
  radius_m: 0.2               # the robot's disc
  max_speed_m_s: 0.4          # |v|
  max_accel_m_s2: 0.5         # |dv/dt|
  max_turn_rate_rad_s: 1.0    # |w|
  max_turn_accel_rad_s2: 2.0  # |dw/dt|
camera:
  width_px: 640
  height_px: 480
  hfov_deg: 60                # or fx_px (and optionally fy_px, cx_px, cy_px)
  frame_rate_hz: 30
  offset_m: [0.0, 0.0, 0.5]   # optical centre in the base frame (x forward, y left, z up)
  max_range_m: 10.0           # farthest landmark the sensor reports
pan:                          # turntable about the vertical through the optical centre
  min_deg: -170
  max_deg: 170
  max_rate_rad_s: 2.0
tilt:                         # camera pitched down, held during each strategy
  wall_following_deg: 20
  door_servoing_deg: 0
