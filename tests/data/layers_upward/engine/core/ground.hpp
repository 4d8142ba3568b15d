// Test fixture for tests/check_layers.cmake: a ground type that includes the stepper.
#pragma once

#include "step/simulation.hpp"
