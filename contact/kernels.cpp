// The pair kernels are defined inline in kernels.hpp (so that the narrow phase inlines them);
// this unit only checks that the header compiles on its own.
#include "contact/kernels.hpp"
