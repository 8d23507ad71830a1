// SPDX-License-Identifier: Apache-2.0
// Placeholder: being written.
#include <mpar/projection_check/projected_tag.hpp>
