#pragma once
// `strata compare A [B] --sequence --range F-L`: flicker of a frame sequence
// (stats/temporal_error.h), against a reference sequence or alone. A and B name the frames as the
// shot's Output does
// (`head.exr` for head.0001.exr..., or `head.####.exr`).
#include <string>

namespace strata::app {

// Prints the table; returns the exit status (0, or 2 when a frame is missing or unreadable).
int compareSequence(const std::string& a, const std::string& b, const std::string& range);

}  // namespace strata::app
