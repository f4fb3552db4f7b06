# Key figures of a 3DOF trajectory.

float64 apogee_m
float64 time_to_apogee_s
float64 downrange_m             # x at apogee (m), + downwind
float64 v_tip_mps               # speed at launcher exit (m/s)
float64 t_tip_s                 # time of launcher exit (s)
float64 alpha_peak_rad          # largest |angle of attack| after launcher exit (rad)
float64 t_alpha_peak_s
float64 vx_burnout_mps
float64 gamma_burnout_rad
string outcome                  # how the simulation ended: "landed", "apogee", "tumble", "truncated"

# Recovery and landing (0 when outcome is not "landed"; deploy_time_s 0 when nothing deployed)
float64 deploy_time_s           # first recovery device out, after ignition (s)
float64 landing_time_s          # ground hit after ignition (s)
float64 landing_speed_mps       # ground-frame speed at the ground hit (m/s)
float64 landing_east_m          # landing point east of the pad (m)
float64 landing_north_m         # landing point north of the pad (m)
float64 landing_distance_m      # from the pad (m)
float64 landing_bearing_deg     # from the pad, deg clockwise from north

# The landing ellipse (the dispersion: flights over the wind window and Table 3's error ranges);
# all 0 when none was computed
uint32 ellipse_flights          # flights flown
uint32 ellipse_landed           # flights that came down whole (the ellipse is theirs)
float64 ellipse_east_m          # centre east of the pad (m)
float64 ellipse_north_m         # centre north of the pad (m)
float64 ellipse_semi_major_m    # (m)
float64 ellipse_semi_minor_m    # (m)
float64 ellipse_major_bearing_deg   # major axis, deg clockwise from north, 0 to 180

# The tilt policy: "altitude" (the preview flies the advised tilt) or "recovery" (it flies the
# recovery policy's choice, below)
string tilt_policy
float64 recovery_tilt_deg       # the recovery policy's tilt, from vertical (deg); 0 under "altitude"
float64 recovery_tilt_azimuth_deg
float64 altitude_tilt_apogee_m  # 3DOF apogee from the altitude policy's tilt (m); 0 under "altitude"
