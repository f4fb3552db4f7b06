# A flight card: the rocket and motor of the next flight from this pad, as the range sends it.
# A node accepts a card only from a source its [flight_card] allowed_sources names; a bad card
# is a status error and changes nothing.

builtin_interfaces/Time stamp   # when sent; zero means "unstamped"
string flyer                    # the flyer's name, e.g. "A. Flyer"; 1 to 64 bytes, no control characters
string rocket_file              # the rocket file's name, e.g. "alpha3.ork"; ".ork" (else the content) tells an OpenRocket file from our TOML
uint8[<=2097152] rocket         # the rocket file's bytes: our TOML, or an .ork (zip, gzip or plain XML); 1 byte to 2 MiB
string motor                    # catalog name with its ejection delay, e.g. "C6-5"; empty: the rocket file's own motor and delay
string[<=1] motor_manufacturer  # optional manufacturer to disambiguate, e.g. "Estes"
string source                   # who sent it, e.g. "range-safety" (checked against the node's allowed_sources)
string card_id                  # chosen by the sender, at most 64 bytes: the node's status names it with its verdict (accepted or refused); empty: none
