# The motor the range officer selects for the next flight from this pad.

builtin_interfaces/Time stamp   # when selected; zero means "unstamped"
string motor                    # common name as in the catalog, e.g. "C6" or "C6-5"; not empty
string[<=1] manufacturer        # optional manufacturer to disambiguate, e.g. "Estes"
uint8 count                     # motors in the cluster; only 1 is supported
string source                   # who selected it, e.g. "range-safety" (checked against the node's allowed_sources)
