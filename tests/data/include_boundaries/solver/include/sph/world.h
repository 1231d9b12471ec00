// Fixture: the public header above may include.
#pragma once
