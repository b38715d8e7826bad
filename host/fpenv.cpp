// host/fpenv.cpp — the floating-point environment a routine may leave
// changed (host/plugin.hpp: FpEnv): read, compared, restored.
#include "host/plugin.hpp"

#if defined(__x86_64__) || defined(__i386__)
#include <xmmintrin.h>
#endif

namespace graze::plugins {

// ---------------------------------------------------------------- fpenv

FpEnv fpenv_now() {
  FpEnv e;
#if defined(__x86_64__) || defined(__i386__)
  e.mxcsr = _mm_getcsr();
  unsigned short cw = 0;
  __asm__ volatile("fnstcw %0" : "=m"(cw));
  e.x87 = cw;
#endif
  return e;
}

unsigned fpenv_changes(const FpEnv& a, const FpEnv& b) {
  unsigned bits = 0;
  // MXCSR: RC 13–14, FTZ 15, DAZ 6, masks 7–12 (flags 0–5 ignored).
  // x87 control word: RC 10–11, PC 8–9, masks 0–5.
  if (((a.mxcsr ^ b.mxcsr) & 0x6000u) || ((a.x87 ^ b.x87) & 0x0C00u)) bits |= kFpenvRounding;
  if ((a.mxcsr ^ b.mxcsr) & 0x8000u) bits |= kFpenvFtz;
  if ((a.mxcsr ^ b.mxcsr) & 0x0040u) bits |= kFpenvDaz;
  if (((a.mxcsr ^ b.mxcsr) & 0x1F80u) || ((a.x87 ^ b.x87) & 0x033Fu)) bits |= kFpenvOther;
  return bits;
}

void fpenv_restore(const FpEnv& e) {
#if defined(__x86_64__) || defined(__i386__)
  _mm_setcsr(e.mxcsr);
  unsigned short cw = e.x87;
  __asm__ volatile("fldcw %0" : : "m"(cw));
#else
  (void)e;
#endif
}

}  // namespace graze::plugins
