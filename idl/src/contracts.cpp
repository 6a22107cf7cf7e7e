// talus_contracts is header-only. This unit compiles every contract header on its own, without
// a DDS header on the way: the library must stay usable by the pure libraries.
#include "talus/contracts.hpp"
