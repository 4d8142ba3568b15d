// Test fixture for tests/check_layers.cmake.
#pragma once
