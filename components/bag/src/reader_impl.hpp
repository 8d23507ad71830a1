#pragma once
// State McapReader keeps behind its pimpl. Internal to mpar_bag.

#include "file_reader.hpp"
#include "mpar/bag/reader.hpp"

namespace mpar::bag {

struct McapReader::Impl {
  detail::FileReader file;
  uint64_t header_end = 0;
};

}  // namespace mpar::bag
