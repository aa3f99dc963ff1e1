// Numbers as text, the two forms the project writes:
//   ExactNumber    the shortest decimal text that reads back as exactly the same value
//                  (std::to_chars: "0.1", "1e-05", "-0", "inf", "nan"), for the numbers
//                  of text outputs (PLY, ESRI grids, OBJ) and of messages that quote a
//                  value the user must be able to type back;
//   MessageNumber  10 significant digits (printf "%.10g": "0.3333333333", "1e+20"), the
//                  numbers of error messages (as checks.h streams them).
// Thread safety: pure functions. Nothing here throws except std::bad_alloc.
#pragma once

#include <initializer_list>
#include <string>

namespace bathyray {

std::string ExactNumber(double value);
// The shortest text that reads back as this float ("1.1", not "1.10000002").
std::string ExactNumber(float value);

std::string MessageNumber(double value);
// "[1, 2.5, -3]": MessageNumber of each, for messages quoting a list of values.
std::string MessageNumbers(std::initializer_list<double> values);

}  // namespace bathyray
