#pragma once

#include "drogue/low/low.h"
