# A 3DOF preview of the flight under the inputs of one launch advice.

builtin_interfaces/Time stamp   # when computed
string site
string pad
uint64 advice_seq               # seq of the LaunchAdvice it previews
float64 tilt_deg                # launcher tilt used, from vertical (deg)
float64 tilt_azimuth_deg
TrajectorySummary summary
TrajectorySample[] samples
