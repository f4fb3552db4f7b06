# Launch advice for one pad: launcher tilt and azimuth, disturbance estimates and GO/NO-GO.
# Angles of the flight are from vertical. The launcher is tilted WITH the wind, toward
# tilt_azimuth_deg = direction_from_deg + 180 (mod 360), degrees clockwise from north.
# Field names of the estimate part are those of `tipoff estimate --json`.

builtin_interfaces/Time stamp   # when this advice was computed
string site
string pad
uint64 seq                      # increments with every recompute
float64 age_s                   # age of this advice when sent (s): 0 when fresh, > 0 when the last good advice is repeated

# Inputs used, with their ages at `stamp`
string rocket                   # rocket name from the rocket file
string motor                    # motor common name
string motor_manufacturer
string motor_delay              # ejection delay as named: seconds ("5" of C6-5), "P" plugged, empty: none named
float64 launcher_m              # launch rail/rod length (m)
float64 wind_speed_mps          # mean over the wind window (m/s)
float64 wind_from_deg           # mean direction over the window, FROM, deg clockwise from north
float64 gust_mps                # max gust over the window (m/s)
uint32 wind_samples             # samples in the window
float64 wind_span_s             # window span (s)
float64 wind_age_s              # age of the newest wind sample (s)
string wind_source              # `source` of the newest wind sample (escaped, at most 64 characters); empty when unnamed
string wind_origin              # where that sample came from: "pad" (the pad's own key) or "site" (the field's anemometer)
float64 motor_age_s             # age of the motor selection (s); -1 for the configured default

# The estimate
float64 v_tip_mps               # tip-off (launcher exit) velocity (m/s)
float64 v_burnout_mps
float64 apogee_m
float64 time_to_apogee_s
float64 natural_freq_rad_s
float64 damping_ratio
float64 alpha_wind_rad          # peak angle of attack from wind (rad)
float64 alpha_peak_rad          # combined peak angle of attack (rad)
float64 gamma_wind_rad          # flight-path angle from wind, from vertical (rad)
float64 gamma_rad               # combined flight-path angle, from vertical (rad)
float64 turn_loss_m
float64 ymax_m                  # apogee after the turn losses, vertical launch (m)
float64 ymax_tilted_m           # apogee with the advised tilt (m)
float64 tilt_deg                # advised launcher tilt, from vertical (deg)
float64 tilt_azimuth_deg        # azimuth the launcher leans toward, deg clockwise from north
float64 critical_wind_mps       # wind at which the peak angle of attack reaches the limit (m/s)
float64 static_margin_cal       # static margin (calibers)

# The predicted landing (3DOF to the ground from the advised tilt in the mean wind, with the
# wind profile); 0 when none was predicted
float64 landing_east_m          # east of the pad (m)
float64 landing_north_m         # north of the pad (m)
float64 landing_distance_m      # from the pad (m)
float64 landing_bearing_deg     # from the pad, deg clockwise from north
bool landing_inside_field       # inside the configured field (false when none is configured)
# The landing ellipse the field check used (the dispersion's, moved with the predicted landing
# since it was computed); all 0 when none is known
float64 landing_ellipse_east_m          # centre east of the pad (m)
float64 landing_ellipse_north_m         # centre north of the pad (m)
float64 landing_ellipse_semi_major_m    # (m)
float64 landing_ellipse_semi_minor_m    # (m)
float64 landing_ellipse_bearing_deg     # major axis, deg clockwise from north, 0 to 180
# The tilt policy: "altitude" (tilt with the wind by gamma) or "recovery" (the tilt that keeps
# the landing ellipse inside the field with the most margin, or closest to the pad)
string tilt_policy
float64 altitude_cost_m         # 3DOF apogee lost against the altitude policy's tilt (m); 0 for "altitude"
bool go
string[] reasons                # why NO-GO (empty when GO); may also carry warnings
