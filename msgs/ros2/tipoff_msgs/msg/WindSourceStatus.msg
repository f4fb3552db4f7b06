# One wind source a node hears, as its NodeStatus lists it: which, from where, how fast, how
# recently, and what it sent that was not a sample.

string source                   # the samples' `source` (escaped, at most 64 characters); empty when unnamed
string origin                   # "pad" (tipoff/<site>/<pad>/wind) or "site" (tipoff/<site>/wind)
bool in_use                     # whether the advice's newest wind sample is from this source
uint64 samples                  # samples received (used or not)
float64 rate_hz                 # samples per second over the last 10 s
float64 last_sample_age_s       # age of its last sample (s); -1 when none yet
uint64 bad_checksum             # bad or missing checksums (counted by this node's own driver of the sensor)
uint64 invalid                  # unusable data: samples failing validation, status V, empty or out-of-range fields, noise
uint64 ignored                  # not wind: other sentences and packets, duplicates, banners (this node's own driver)
