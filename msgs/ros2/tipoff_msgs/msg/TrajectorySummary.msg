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
string outcome                  # how the simulation ended, e.g. "apogee"
