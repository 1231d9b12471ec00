// Fixture: the DFSPH passes the effect above must not include.
#pragma once
