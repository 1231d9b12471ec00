// Fixture: an effect that reaches into the DFSPH passes.
#include "passes/dfsph_passes.h"
