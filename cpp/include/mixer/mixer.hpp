// Umbrella header of the header-only mixer library: includes only.
#pragma once

#include "mixer/allocation.hpp"
#include "mixer/tables.hpp"
