// Fixture: a collider that reads files.
#include "io/stl_loader.h"
