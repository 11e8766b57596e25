#include <gtest/gtest.h>
#include "boomsph/kernel.hpp"
TEST(Kernel, Placeholder) { EXPECT_TRUE(true); }
