#include <gtest/gtest.h>
TEST(Placeholder, NotWrittenYet) { FAIL() << "test not written yet"; }
