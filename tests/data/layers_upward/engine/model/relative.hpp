// Test fixture for tests/check_layers.cmake: an upward include through "..".
#pragma once

#include "../step/simulation.hpp"
