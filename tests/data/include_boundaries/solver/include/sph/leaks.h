// Fixture: a public header that drags in an internal one.
#pragma once
#include <vector>
#include "sph/world.h"
#include "core/parallel.h"
