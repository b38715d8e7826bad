// host/wire.hpp — the worker protocol's bytes (docs/protocol.md, version
// 1.1): the records both ends write and read, and the I/O with deadlines the
// parent needs against a worker that hangs or dies. Internal to host/.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <poll.h>

#include "src/routines.hpp"

namespace graze::plugins {

// memcpy that allows n = 0 with null pointers (an empty vector's data()):
// memcpy itself does not (UBSan found it).
inline void copy_bytes(void* to, const void* from, std::size_t n) {
  if (n) std::memcpy(to, from, n);
}

// The protocol. Requests go parent -> worker; answers come back as records,
// each opening with its magic. Every record names its request (a sequence
// number) and its case (an index within the batch), so that a lost, extra or
// forged record is seen for what it is and can never shift the blame to
// another case.
inline constexpr std::uint32_t kTableMagic = 0x4752'5a54, kRequestMagic = 0x4752'5a51, kAnswerMagic = 0x4752'5a41,
                               kNoteMagic = 0x4752'5a4e, kEndMagic = 0x4752'5a45;
inline constexpr int kTimeoutExit = 124;
// The worker's protocol runs on fds of its own: audited code that prints
// (ODE warns on stdout) writes to /dev/null, never into the answers.
inline constexpr int kRequestFd = 3, kAnswerFd = 4;
// A case record whose real count has this bit holds only the ray (the first
// kRayReals reals); the rest, and the integers, are the previous record's:
// the cases of one mesh file travel as rays, not as 200 KB each. The first
// record of a request is always whole.
inline constexpr std::uint32_t kRayOnly = 0x8000'0000u;
inline constexpr std::uint32_t kRayReals = 6;
inline constexpr std::size_t kRayOnlyAbove = 64;  // reals: smaller cases are sent whole
// Request flags. Careful: one case, checked for everything the fast path
// checks only once a request (a timer left armed); its death is its own.
inline constexpr std::uint32_t kCareful = 1;
// End-of-request status bits.
inline constexpr std::uint32_t kTimerLeft = 1;  // a timer with graze's handler fired or was left armed
// Version 1.1: a u64 follows the end record, the nanoseconds the worker spent
// inside the routine's calls over the request's cases (the clock's own cost
// taken off). A 1.0 worker never sets the bit.
inline constexpr std::uint32_t kTimed = 2;
// More than this over one request is not a time (a garbled record): an hour.
inline constexpr std::uint64_t kMaxRoutineNs = 3'600'000'000'000ull;
// Note kinds: what ended the worker on the note's case.
inline constexpr std::uint32_t kNoteSignal = 1, kNoteTimeout = 2;
// The longest --case-timeout (a day): past it the watchdog's nanoseconds
// would overflow, and a day is "never" for one ray.
inline constexpr double kMaxCaseTimeout = 86400;

// Writes all of p to fd (blocking), through EINTR.
bool write_all(int fd, const void* p, std::size_t n);

struct Out {
  std::vector<char> b;
  // Grown, then copied into: GCC 12 at -O3 warns falsely (stringop-overflow)
  // on vector::insert of a few bytes into an empty vector.
  template <class T> void put(const T& x) {
    const std::size_t at = b.size();
    b.resize(at + sizeof x);
    std::memcpy(b.data() + at, &x, sizeof x);
  }
  void str(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
};

// A monotonic clock in milliseconds, for deadlines.
std::int64_t now_ms();

// Waits until fd is ready for `events`, the peer process has ended (pidfd
// readable; −1: not watched) or the deadline passes. 1: ready, 0: deadline,
// −1: error, −2: the peer ended with fd not ready.
int wait_fd(int fd, short events, int pidfd, std::int64_t deadline_ms);

// Reads from a file descriptor through a buffer, with an optional deadline
// for each refill (a silent peer is a timeout, not a hang) and an optional
// pidfd (a peer that ended is an end of file, whoever holds the pipe).
struct In {
  int fd;
  int timeout_ms = -1;  // −1: wait for ever
  int pidfd = -1;
  bool timed_out = false;
  std::vector<char> buf = std::vector<char>(1 << 16);
  std::size_t pos = 0, len = 0;
  bool refill() {
    if (timeout_ms >= 0 || pidfd >= 0) {
      const int r = wait_fd(fd, POLLIN, pidfd, timeout_ms < 0 ? -1 : now_ms() + timeout_ms);
      if (r == 0) timed_out = true;
      if (r <= 0) return false;
    }
    ssize_t k;
    do k = ::read(fd, buf.data(), buf.size());
    while (k < 0 && errno == EINTR);
    if (k <= 0) return false;
    pos = 0;
    len = static_cast<std::size_t>(k);
    return true;
  }
  bool raw(void* p, std::size_t n) {
    char* out = static_cast<char*>(p);
    while (n > 0) {
      if (pos == len && !refill()) return false;
      const std::size_t k = std::min(n, len - pos);
      copy_bytes(out, buf.data() + pos, k);
      pos += k;
      out += k;
      n -= k;
    }
    return true;
  }
  template <class T> bool get(T& x) { return raw(&x, sizeof x); }
  bool str(std::string& s) {
    std::uint32_t n = 0;
    if (!get(n) || n > (1u << 20)) return false;
    s.resize(n);
    return n == 0 || raw(s.data(), n);
  }
};

// Writes all of p to a non-blocking fd by the deadline, unless the peer ends.
bool write_by(int fd, const void* p, std::size_t n, int pidfd, std::int64_t deadline_ms);

struct AnswerRecord {
  std::uint32_t magic = kAnswerMagic;
  std::uint32_t seq = 0, index = 0;
  std::uint32_t fpenv = 0;
  std::uint8_t hit = 0, inside = 0, applicable = 1, outside_range = 0;
  std::int32_t root_count = 0, triangle = -1;
  long double t = 0, t1 = 0, value = 0, r0 = 0, r1 = 0;
  std::uint32_t hits = 0, fault_len = 0;
};
// What ended the worker on a case: written by its own signal handler or
// watchdog, after the answers before the case.
struct NoteRecord {
  std::uint32_t magic = kNoteMagic;
  std::uint32_t seq = 0, index = 0, kind = 0;
  std::int32_t sig = 0;
};
// The end of a request: every case answered, and what the worker saw after.
struct EndRecord {
  std::uint32_t magic = kEndMagic;
  std::uint32_t seq = 0, count = 0, status = 0;
};

// An answer as its record (and its triangles and fault), appended to o.
void encode_answer(Out& o, const Answer& a, std::uint32_t seq, std::uint32_t index);
// The rest of an answer record whose magic has been read.
bool decode_answer(In& in, Answer& a, AnswerRecord& r);

// A signal's name, as findings spell it ("crash:SIGSEGV").
std::string signal_name(int sig);

}  // namespace graze::plugins
