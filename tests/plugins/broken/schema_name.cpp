// Refused: an empty plugin name.
#include "handmade.hpp"

HANDMADE_ENTRY(handmade::fixture(""))
