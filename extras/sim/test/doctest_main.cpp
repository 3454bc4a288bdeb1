// main() for the simulator's tests when extras/sim is built on its own (the parent build
// provides el_doctest_main instead).
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
