#pragma once
// Test helper: sample autocorrelation of a zero-mean series (e.g. a GPS bias); the library's.

#include "libspf/eval/ErrorStatistics.h"

namespace spf::test
{
using spf::eval::autocorrelation;
}  // namespace spf::test
