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
  safety_margin_m: 0.05       # the safety monitor stops the robot this near a wall (places keep this clear)
  track_width_m: 0.3          # between the drive wheels (a differential drive: w = (v_right - v_left) / track)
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
strategies:                   # what the strategies do: read alike by places, planner, strategies, processes
  wall_distance_m: 1.5        # wall following's desired distance (half a narrower corridor's width)
  wall_speed_m_s: 0.3         # wall following's set forward speed
  stop_before_m: 1.0          # wall following stops this far before the wall's end
  approach_deg: 50            # far off the line, wall following heads for it at most this steeply
  convergence_rate_per_m: 1.5 # a: critically damped lateral response y_e ~ (1 + a s) exp(-a s), s travelled
  end_length_m: 0.5           # a visible wall line shorter than this (on the floor): its end is near
  min_run_m: 1.0              # a wall is taken up only with this much run left after joining its line
  min_line_fraction: 0.1875   # an image line shorter than this share of the image width is unusable (120 px of 640)
  odometry_move_m: 2.0        # the place graph's longest move on odometry between landmark fixes
  door_setpoint_margin_deg: 10  # door setpoint: visual angle this much below the largest usable
  min_visual_angle_deg: 10    # door places: the posts seen under at least this angle (the far horopter)
  max_visual_angle_deg: 60    # ... and at most this (capped by what fits the image at the door tilt)
  pass_m: 0.5                 # door servoing's pass ends this far beyond the far face
  centring_gain_per_s: 3.0    # the pan's task-function gain centring a landmark's features (ServoC, eq. 7)
perception:                   # the camera, and what the robot assumes of the landmarks it sees in it
  sensor: geometric           # geometric: the fast oracle (features projected from the map, named by their ids);
                              # rendered: a camera's images (landmarks recognised without ids; vgnav run --sensor)
  fiducial_above_camera_m: 0.25  # geometric: a doorway's posts are fiducials this far above the optical centre
  post_foot_height_m: 0.0     # rendered: a doorway's posts are its frame's inner edges, seen where they meet the floor
errors: none                  # how the real robot differs from this model: the simulator's, never the robot's
                              # (vgnav run/demo/servo --errors overrides it). A preset (none: the ideal robot in
                              # its own map; realistic: calibrated as a lab calibrates it; rough: uncalibrated), or
                              # a mapping: preset: NAME, then any of these, each the standard deviation of a
                              # per-run draw of random sign: wheel_scale_fraction, wheel_drift_deg_m,
                              # turn_scale_fraction, wheel_noise_k_m (variance k|ds|), slip_fraction, sill_kick_deg,
                              # start_xy_m, start_heading_deg, focal_fraction, principal_point_px, tilt_deg,
                              # camera_height_m, pan_offset_deg, walls_m, posts_m; obstacles_per_100m2 (unmapped
                              # boxes and tables) and proximity: exact | sonar (what the safety monitor reads)
