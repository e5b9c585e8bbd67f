// Catch2 v2 runner for the scenario specs (tests/scenarios): acceptance checks of the thesis's
// claims, each run through the SIL exactly as `antsm run` does.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
