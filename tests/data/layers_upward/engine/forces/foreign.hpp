// Test fixture for tests/check_layers.cmake: the engine may not include SQLite.
#pragma once

  #include <sqlite3.h>
