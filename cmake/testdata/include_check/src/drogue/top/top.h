#pragma once

// Through high, top links low.
#include "drogue/low/low.h"
