# One sample of a 3DOF trajectory in the launch plane. +x is downwind (the wind heading),
# +y up. Angles from vertical, positive toward +x.

float64 t_s
float64 x_m
float64 y_m
float64 vx_mps
float64 vy_mps
float64 theta_rad               # body attitude
float64 alpha_rad               # angle of attack, theta - gamma
float64 gamma_rad               # flight-path angle
