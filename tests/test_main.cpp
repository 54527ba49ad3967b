// tests/test_main.cpp: Catch2 v2 main.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>
