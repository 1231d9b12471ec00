// Fixture: the library reaching up into the renderer.
#include "scene/scene_renderer.h"
