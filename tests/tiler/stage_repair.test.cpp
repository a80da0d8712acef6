#include <gtest/gtest.h>
#include "merian/pipeline.h"
TEST(Repair, Placeholder) { SUCCEED(); }
