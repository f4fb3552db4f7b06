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
