#include <gtest/gtest.h>
TEST(Estimators, Stub) {}
