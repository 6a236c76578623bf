#include "planners/nlopt/nlopt_planners.h"

#include <gtest/gtest.h>

TEST(Nlopt, Placeholder) {}
