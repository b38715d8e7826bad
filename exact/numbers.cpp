// exact/numbers.cpp — exact conversion of hex-float text to double.
#include <mpfr.h>

#include <cctype>
#include <cmath>
#include <string>

#include "exact/oracle.hpp"

namespace graze::exact {

ParsedHex parse_hex_double(std::string_view text) {
  ParsedHex out;
  std::string s(text);
  std::size_t i = (!s.empty() && (s[0] == '-' || s[0] == '+')) ? 1 : 0;
  {
    std::string w = s.substr(i);
    for (char& ch : w) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (w == "nan" || w == "inf" || w == "infinity") {
      out.error = "not finite (NaN or infinity)";
      return out;
    }
  }
  // Only the characters of a C99 hex float: MPFR would also read '@' as an
  // exponent ("0x1@1" = 16), and a NUL would end the text early.
  if (s.find_first_not_of("0123456789abcdefABCDEFxX.pP+-", i) != std::string::npos || s.size() < i + 3 || s[i] != '0' ||
      (s[i + 1] != 'x' && s[i + 1] != 'X')) {
    out.error = "not a hex float (expected e.g. \"0x1.8p+1\")";
    return out;
  }
  // Parse at a precision that holds any hex significand a user writes
  // (4 bits a digit), then check that the double is the same number.
  const mpfr_prec_t prec = static_cast<mpfr_prec_t>(4 * s.size() + 64);
  mpfr_t v;
  mpfr_init2(v, prec);
  char* end = nullptr;
  const int inexact = mpfr_strtofr(v, s.c_str(), &end, 0, MPFR_RNDN);
  if (end != s.c_str() + s.size()) {
    out.error = "not a hex float (expected e.g. \"0x1.8p+1\")";
  } else if (!mpfr_number_p(v)) {
    out.error = "not a finite number";
  } else if (inexact != 0) {
    out.error = "hex float has more digits than can be read exactly";
  } else {
    const double d = mpfr_get_d(v, MPFR_RNDN);
    if (std::isinf(d)) out.error = "hex float is beyond the range of double";
    else if (mpfr_cmp_d(v, d) != 0) out.error = "hex float is not exactly representable as a double";
    else { out.ok = true; out.value = d; }
  }
  mpfr_clear(v);
  return out;
}

}  // namespace graze::exact
