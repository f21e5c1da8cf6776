// Decimal numbers in text mesh files: see decimal_number.h for the contract.
#include <io/decimal_number.h>

#include <charconv>
#include <limits>

namespace ffraster {

namespace {

bool isDigit(char c) { return c >= '0' && c <= '9'; }

// from_chars does not take a leading '+', which files may write.
const char* skipPlus(const char* first, const char* last) {
  if (last - first >= 2 && first[0] == '+' && (isDigit(first[1]) || first[1] == '.')) return first + 1;
  return first;
}

// Whether a decimal that from_chars found out of range is above the largest value (true) or
// below the smallest (false): the power of ten of its first non-zero digit decides.
bool overflows(const char* first, const char* last) {
  if (first < last && *first == '-') ++first;
  long long leading = 0;  // digits before the point, from the first non-zero one on
  long long zeros_after_point = 0;
  bool nonzero = false, point = false;
  const char* p = first;
  for (; p < last && (isDigit(*p) || *p == '.'); ++p) {
    if (*p == '.') { point = true; continue; }
    if (*p != '0') nonzero = true;
    if (!point && nonzero) ++leading;
    if (point && !nonzero) ++zeros_after_point;
  }
  long long exponent = 0;
  if (p < last && (*p == 'e' || *p == 'E')) {
    std::int64_t e = 0;
    const std::from_chars_result r = std::from_chars(p + 1 + (p + 1 < last && p[1] == '+'), last, e);
    // An exponent too long for 64 bits is as large as its sign says.
    exponent = r.ec == std::errc() ? e : (p + 1 < last && p[1] == '-' ? -(1ll << 62) : (1ll << 62));
  }
  const long long magnitude = leading > 0 ? leading - 1 : -zeros_after_point - 1;
  return magnitude + exponent > 0;
}

template <typename Real>
const char* parseReal(const char* first, const char* last, Real& value) {
  first = skipPlus(first, last);
  const std::from_chars_result r = std::from_chars(first, last, value, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) {
    const bool negative = *first == '-';
    const Real magnitude = overflows(first, r.ptr) ? std::numeric_limits<Real>::infinity() : Real(0);
    value = negative ? -magnitude : magnitude;
    return r.ptr;
  }
  return r.ec == std::errc() ? r.ptr : nullptr;
}

}  // namespace

const char* parseFloat(const char* first, const char* last, float& value) { return parseReal(first, last, value); }

const char* parseDouble(const char* first, const char* last, double& value) { return parseReal(first, last, value); }

const char* parseInteger(const char* first, const char* last, std::int64_t& value) {
  first = skipPlus(first, last);
  const std::from_chars_result r = std::from_chars(first, last, value);
  return r.ec == std::errc() ? r.ptr : nullptr;
}

}  // namespace ffraster
