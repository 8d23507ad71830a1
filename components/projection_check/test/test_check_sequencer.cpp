// SPDX-License-Identifier: Apache-2.0
#include <mpar/projection_check/check_sequencer.hpp>
