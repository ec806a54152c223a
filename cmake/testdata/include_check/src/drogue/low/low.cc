#include "drogue/low/low.h"

// Upward: low does not link high.
#include "drogue/high/high.h"
