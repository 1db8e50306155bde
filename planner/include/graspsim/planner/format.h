// Numbers in messages: the shortest text that reads back as the same double ("1e-09", "0.3",
// "12.5"), so that a message quotes the value the user gave, not a rounded one.
#pragma once

#include <string>

namespace gs {

// shortest round-trip decimal form of v ("inf", "-inf", "nan" for the non-finite values)
std::string format_number(double v);

}  // namespace gs
