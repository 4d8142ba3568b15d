// From a scene's spec to the model the stages run: validation of every
// coefficient against its allowed range (InputError naming the key), the
// per-pair constants, the features the kernels are compiled for, and the time
// step with its stability limits (docs/physics.md §3).
#pragma once

#include "model/model.hpp"
#include "model/state.hpp"

namespace soilunit {

/// Validates `spec` against the particles of `state` (throws InputError
/// naming the key and the allowed range) and derives everything the stages
/// need. `compiled_in` adds kernel features the scene does not use
/// (KernelOptions::compiled_in).
CompiledModel compile_model(SimModel spec, const SimState& state, const Features& compiled_in = {});

}  // namespace soilunit
