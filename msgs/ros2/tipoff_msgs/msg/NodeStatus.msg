# Health of a tipoff node: state, the last bad input or failure, counters, the wind sources it hears,
# and the pad's recovery field and site wind limit (what its verdict is judged against).

builtin_interfaces/Time stamp
string site
string pad
string state                    # "waiting" (no advice yet), "ok", "stale" (wind data stale), "error" (last input bad)
string last_error               # last error, naming the topic and field; empty when none
builtin_interfaces/Time last_error_stamp
float64 uptime_s
float64 advice_age_s            # -1 when no advice yet
float64 wind_age_s              # -1 when no wind yet
string motor                    # motor in use
uint64 wind_received
uint64 motor_received
uint64 bad_inputs               # undecodable or invalid samples, unknown motors
uint64 estimate_errors          # inputs the estimator refused
uint64 advice_published
uint64 preview_published
uint64 heap_live_bytes          # heap bytes held (allocated, not freed); 0 when not counted
uint64 rss_bytes                # resident set size; 0 when unknown
WindSourceStatus[<=16] wind_sources  # each wind source heard (pad and site), the longest silent dropped beyond 16
float64[<=1] field_radius_m     # the pad's recovery field as a circle of this radius about the pad (m); empty: not a circle
float64[<=256] field_polygon_east_m   # or as a polygon: its points east of the pad (m), in order around it
float64[<=256] field_polygon_north_m  # the same points north of the pad (m); both empty and no radius: the pad has no field
float64[<=1] site_wind_limit_mps  # the site wind limit the node's verdict applies (m/s); empty: not told
string rocket                   # rocket in force: the config's, or the last accepted card's
string card_id                  # card_id of the last flight card judged (empty: none yet, or a card without one)
string card_verdict             # "accepted" or "refused" (that card); empty: no card yet
string card_error               # why the last card was refused, naming the field and value; kept until a card is accepted
string card_warning             # what the card in force was accepted despite (a delay its data does not list); empty: none
