// Helpers shared by the tests of geom/coverage/: exact fractions.
#pragma once

#include <gmpxx.h>

namespace covtest {

// num/den as a reduced rational (mpq_class(num, den) does not reduce).
inline mpq_class frac(long num, long den) {
  mpq_class q(num, den);
  q.canonicalize();
  return q;
}

}  // namespace covtest
