// Decimal numbers in text mesh files (ASCII PLY, OBJ, ASCII STL), correctly rounded.
//
// Contract: parseFloat / parseDouble read one number at the start of [first, last) with
// std::from_chars (general format: an optional '-' or one '+', digits with an optional '.',
// an optional exponent; also "inf", "infinity" and "nan", which the mesh checks refuse later)
// and return the end of what they read, or nullptr when no number starts there. The value is
// the correctly rounded one, as strtof / strtod give: a magnitude above the largest finite
// value is infinity, one below half the smallest subnormal is zero, both with the sign.
// parseInteger reads an optional sign and decimal digits into a 64-bit integer (nullptr on
// overflow).
#ifndef FFRASTER_IO_DECIMAL_NUMBER_H
#define FFRASTER_IO_DECIMAL_NUMBER_H

#include <cstdint>

namespace ffraster {

const char* parseFloat(const char* first, const char* last, float& value);
const char* parseDouble(const char* first, const char* last, double& value);
const char* parseInteger(const char* first, const char* last, std::int64_t& value);

}  // namespace ffraster

#endif  // FFRASTER_IO_DECIMAL_NUMBER_H
