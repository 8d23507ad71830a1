// SPDX-License-Identifier: Apache-2.0
// Placeholder: being written.
#include "mpar/projection_check/surface_mapping.hpp"
