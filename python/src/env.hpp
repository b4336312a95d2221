#pragma once
/// octosim.env's compiled part: _EnvCore, n vehicles of the environment (learning::VehicleBatch)
/// with their observations, rewards and flags as NumPy views on the batch's own arrays, stepped in
/// one call with the GIL released. python/octosim/env.py builds OctorotorEnv and VectorEnv on it.

#include "common.hpp"

namespace octosim::python {

void register_env(py::module_& m);

}  // namespace octosim::python
