# Wind at the pad, as an anemometer (or a person with a hand-held meter) reports it.
# Direction is where the wind blows FROM, degrees clockwise from true north.

builtin_interfaces/Time stamp   # when measured; zero means "unstamped" (the node uses its receive time)
float64 speed_mps               # mean wind speed (m/s), finite, 0 <= speed_mps <= 75
float64 direction_from_deg      # wind direction, FROM, deg clockwise from north, 0 <= d <= 360
float64[<=1] gust_mps           # optional gust (peak) speed (m/s), finite, 0 <= gust_mps <= 75
string source                   # who measured it, e.g. "anemometer-1" (may be empty)
