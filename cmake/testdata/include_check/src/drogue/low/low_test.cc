#include "drogue/low/low.h"

// A test may include what its own test target links.
#include "drogue/high/high.h"
