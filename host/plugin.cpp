// host/plugin.cpp
#include "host/plugin.hpp"

#include <dlfcn.h>
#include <malloc.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <pthread.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <xmmintrin.h>
#endif

#include "src/families/plugin_calls.hpp"
#include "src/family.hpp"

extern char** environ;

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

namespace {

// ---------------------------------------------------------------- the library

bool valid_name(const char* s) {
  if (!s || !*s) return false;
  for (const char* p = s; *p; ++p)
    if (!((*p >= 'a' && *p <= 'z') || (*p >= '0' && *p <= '9') || *p == '_' || *p == '-')) return false;
  return true;
}


struct RoutineInfo {
  std::string name, family, description;
  graze_scalar type = GRAZE_F64;
  unsigned flags = 0;
};
struct TableInfo {
  std::string name;
  std::vector<RoutineInfo> routines;
};

// A plugin loaded into this process: its table, checked.
struct Library {
  void* dl = nullptr;
  graze_plugin table{};
  TableInfo info;
};

Library open_library(const std::string& path) {
  Library lib;
  // A path with a slash, so that dlopen does not search the library path.
  const std::string p = path.find('/') == std::string::npos ? "./" + path : path;
  lib.dl = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib.dl) throw PluginError(path + ": cannot load: " + dlerror());
  void* sym = dlsym(lib.dl, GRAZE_PLUGIN_ENTRY);
  if (!sym) throw PluginError(path + ": not a graze plugin: no entry point " GRAZE_PLUGIN_ENTRY);
  const auto entry = reinterpret_cast<graze_plugin_entry_fn>(sym);
  graze_plugin& t = lib.table;
  if (const int rc = entry(GRAZE_PLUGIN_ABI, &t); rc != 0)
    throw PluginError(path + ": the plugin refused graze's plugin ABI version " + std::to_string(GRAZE_PLUGIN_ABI) +
                      " (its entry point returned " + std::to_string(rc) + ")");
  if (t.abi != GRAZE_PLUGIN_ABI)
    throw PluginError(path + ": built for plugin ABI version " + std::to_string(t.abi) + "; this graze speaks version " +
                      std::to_string(GRAZE_PLUGIN_ABI));
  if (!valid_name(t.name))
    throw PluginError(path + ": malformed table: the plugin's name " + (t.name ? "'" + std::string(t.name) + "'" : "(null)") +
                      " is not [a-z0-9_-]+");
  if (t.count < 0 || (t.count > 0 && !t.routines))
    throw PluginError(path + ": malformed table: " + std::to_string(t.count) + " routines" +
                      (t.routines ? "" : " and no routine array"));
  lib.info.name = t.name;
  for (int i = 0; i < t.count; ++i) {
    const graze_routine& r = t.routines[i];
    const std::string at = path + ": malformed table: routine " + std::to_string(i) + ": ";
    if (!valid_name(r.name)) throw PluginError(at + "its name is not [a-z0-9_-]+");
    if (!r.family) throw PluginError(at + "no family");
    const Family* f = find_family(r.family);
    if (!f) throw PluginError(at + "unknown family '" + r.family + "' (expected " + family_names() + ")");
    if (f->plugin_shape() < 0)
      throw PluginError(at + "the " + std::string(r.family) + " family has no plugin ABI");
    if (r.type != GRAZE_F32 && r.type != GRAZE_F64 && r.type != GRAZE_F80)
      throw PluginError(at + "type " + std::to_string(static_cast<int>(r.type)) + " is not GRAZE_F32, GRAZE_F64 or GRAZE_F80");
    if (f->plugin_prepares()) {
      if (!r.prepare || !r.intersect || !r.release)
        throw PluginError(at + "a " + std::string(r.family) + " routine needs prepare, intersect and release");
    } else if (!r.function) {
      throw PluginError(at + "no function");
    }
    constexpr unsigned kKnown = GRAZE_THREAD_SAFE | GRAZE_REPORTS_HITS | GRAZE_FIRST_SURFACE | GRAZE_NO_INSIDE | GRAZE_PARITY;
    if (r.flags & ~kKnown) throw PluginError(at + "unknown flags " + std::to_string(r.flags & ~kKnown));
    if ((r.flags & GRAZE_PARITY) && !(r.flags & GRAZE_REPORTS_HITS))
      throw PluginError(at + "GRAZE_PARITY is for mesh routines with GRAZE_REPORTS_HITS");
    if ((r.flags & GRAZE_NO_INSIDE) && !f->has_inside())
      throw PluginError(at + "GRAZE_NO_INSIDE is for sphere, quadric and polyhedron routines");
    if ((r.flags & GRAZE_REPORTS_HITS) && !f->plugin_prepares())
      throw PluginError(at + "GRAZE_REPORTS_HITS is for mesh routines only");
    if ((r.flags & GRAZE_FIRST_SURFACE) && std::string_view(r.family) != "polyhedron")
      throw PluginError(at + "GRAZE_FIRST_SURFACE is for polyhedron routines only");
    RoutineInfo ri{r.name, r.family, r.description ? r.description : "", r.type, r.flags};
    const std::string full =
        ri.family + "/" + lib.info.name + "." + ri.name + "/" + std::string(to_string(plugin_abi::scalar_of(ri.type)));
    for (const auto& other : lib.info.routines)
      if (other.family == ri.family && other.name == ri.name && other.type == ri.type)
        throw PluginError(path + ": routine " + std::to_string(i) + " duplicates " + full);
    lib.info.routines.push_back(ri);
  }
  return lib;
}

// ---------------------------------------------------------------- the wire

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
constexpr std::uint32_t kTableMagic = 0x4752'5a54, kRequestMagic = 0x4752'5a51, kAnswerMagic = 0x4752'5a41,
                        kNoteMagic = 0x4752'5a4e, kEndMagic = 0x4752'5a45;
constexpr int kTimeoutExit = 124;
// The worker's protocol runs on fds of its own: audited code that prints
// (ODE warns on stdout) writes to /dev/null, never into the answers.
constexpr int kRequestFd = 3, kAnswerFd = 4;
// A case record whose real count has this bit holds only the ray (the first
// kRayReals reals); the rest, and the integers, are the previous record's:
// the cases of one mesh file travel as rays, not as 200 KB each. The first
// record of a request is always whole.
constexpr std::uint32_t kSameTail = 0x8000'0000u;
constexpr std::uint32_t kRayReals = 6;
constexpr std::size_t kSameTailAbove = 64;  // reals: smaller cases are sent whole
// Request flags. Careful: one case, checked for everything the fast path
// checks only once a request (a timer left armed); its death is its own.
constexpr std::uint32_t kCareful = 1;
// End-of-request status bits.
constexpr std::uint32_t kTimerLeft = 1;  // a timer with graze's handler fired or was left armed
// Note kinds: what ended the worker on the note's case.
constexpr std::uint32_t kNoteSignal = 1, kNoteTimeout = 2;
// The longest --case-timeout (a day): past it the watchdog's nanoseconds
// would overflow, and a day is "never" for one ray.
constexpr double kMaxCaseTimeout = 86400;

bool write_all(int fd, const void* p, std::size_t n) {
  const char* c = static_cast<const char*>(p);
  while (n > 0) {
    const ssize_t k = ::write(fd, c, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return false;
    c += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

struct Out {
  std::vector<char> b;
  template <class T> void put(const T& x) {
    const char* p = reinterpret_cast<const char*>(&x);
    b.insert(b.end(), p, p + sizeof x);
  }
  void str(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size()));
    b.insert(b.end(), s.begin(), s.end());
  }
};

std::int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Waits until fd is ready for `events`, the peer process has ended (pidfd
// readable; −1: not watched) or the deadline passes. 1: ready, 0: deadline,
// −1: error, −2: the peer ended with fd not ready.
int wait_fd(int fd, short events, int pidfd, std::int64_t deadline_ms) {
  for (;;) {
    const std::int64_t left = deadline_ms < 0 ? -1 : std::max<std::int64_t>(0, deadline_ms - now_ms());
    pollfd p[2] = {{fd, events, 0}, {pidfd, POLLIN, 0}};
    const int r = poll(p, pidfd >= 0 ? 2 : 1, static_cast<int>(std::min<std::int64_t>(left, 1 << 30)));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return -1;
    if (p[0].revents) return 1;
    if (r > 0 && p[1].revents) {
      // The worker has ended: whatever it wrote is in the pipe now (a helper
      // process of the audited code may still hold the pipe open).
      pollfd q{fd, events, 0};
      return poll(&q, 1, 0) > 0 ? 1 : -2;
    }
    if (r == 0) return 0;
  }
}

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
bool write_by(int fd, const void* p, std::size_t n, int pidfd, std::int64_t deadline_ms) {
  const char* c = static_cast<const char*>(p);
  while (n > 0) {
    const ssize_t k = ::write(fd, c, n);
    if (k < 0 && errno == EINTR) continue;
    if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (wait_fd(fd, POLLOUT, pidfd, deadline_ms) != 1) return false;
      continue;
    }
    if (k <= 0) return false;
    c += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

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

void encode_answer(Out& o, const Answer& a, std::uint32_t seq, std::uint32_t index) {
  AnswerRecord r;
  r.seq = seq;
  r.index = index;
  r.fpenv = a.fpenv;
  r.hit = a.hit;
  r.inside = a.inside;
  r.applicable = a.applicable;
  r.outside_range = a.outside_range;
  r.root_count = a.root_count;
  r.triangle = a.triangle;
  r.t = a.t, r.t1 = a.t1, r.value = a.value, r.r0 = a.roots[0], r.r1 = a.roots[1];
  r.hits = static_cast<std::uint32_t>(a.hit_triangles.size());
  r.fault_len = static_cast<std::uint32_t>(a.fault.size());
  o.put(r);
  for (int h : a.hit_triangles) o.put(static_cast<std::int32_t>(h));
  o.b.insert(o.b.end(), a.fault.begin(), a.fault.end());
}

// The rest of an answer record whose magic has been read.
bool decode_answer(In& in, Answer& a, AnswerRecord& r) {
  if (!in.raw(reinterpret_cast<char*>(&r) + sizeof r.magic, sizeof r - sizeof r.magic) || r.hits > (1u << 24) ||
      r.fault_len > 4096)
    return false;
  a = Answer{};
  a.fpenv = r.fpenv;
  a.hit = r.hit, a.inside = r.inside, a.applicable = r.applicable, a.outside_range = r.outside_range != 0;
  a.root_count = r.root_count;
  a.triangle = r.triangle;
  a.t = r.t, a.t1 = r.t1, a.value = r.value, a.roots[0] = r.r0, a.roots[1] = r.r1;
  a.hit_triangles.resize(r.hits);
  for (auto& h : a.hit_triangles) {
    std::int32_t x;
    if (!in.get(x)) return false;
    h = x;
  }
  a.fault.resize(r.fault_len);
  return r.fault_len == 0 || in.raw(a.fault.data(), r.fault_len);
}

// ---------------------------------------------------------------- the worker

// What the worker's signal handler and watchdog flush: the answers so far.
char* g_answers = nullptr;
std::atomic<std::size_t> g_answers_len{0};
std::size_t g_answers_cap = 0;
std::mutex g_answers_mu;
// Who the worker is, and where it is: a process forked by the audited code
// is not the worker (its copy of these says so), and a note names the case.
pid_t g_worker_pid = 0;
volatile sig_atomic_t g_forked = 0, g_timer_fired = 0;
std::atomic<std::uint32_t> g_seq{0}, g_index{0};
std::atomic<bool> g_in_call{false};

void flush_answers_raw() {
  const std::size_t n = g_answers_len.load();
  if (n > 0) write_all(kAnswerFd, g_answers, n);
  g_answers_len = 0;
}

void write_note(std::uint32_t kind, int sig) {
  NoteRecord r;
  r.seq = g_seq, r.index = g_index, r.kind = kind, r.sig = sig;
  write_all(kAnswerFd, &r, sizeof r);
}

// A child of the audited code (a helper whose exec failed, a fork that falls
// through into graze's loop) must not hold or speak on the worker's channel.
void on_fork_child() {
  g_forked = 1;
  ::close(kRequestFd);
  ::close(kAnswerFd);
}

void on_fatal_signal(int sig) {
  // The answers before the crashing case and a note naming it, then death by
  // the same signal. Only the worker itself, and only inside a call: a
  // death elsewhere names no case, and the parent finds the culprit alone.
  if (!g_forked && getpid() == g_worker_pid && g_in_call) {
    flush_answers_raw();
    write_note(kNoteSignal, sig);
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

// A timer signal with graze's handler still in place: the audited code armed
// a timer and handles no signal of it, which would end a real process. It is
// remembered, and the request's end says so.
void on_timer_signal(int) { g_timer_fired = 1; }

constexpr int kTimerSignals[] = {SIGALRM, SIGVTALRM, SIGPROF};
constexpr int kTimerWhich[] = {ITIMER_REAL, ITIMER_VIRTUAL, ITIMER_PROF};

// The timer signal whose timer the audited code left armed, or that fired,
// with graze's handler still its disposition (0: none); disarms them.
int timer_left() {
  int found = 0;
  for (int i = 0; i < 3; ++i) {
    struct sigaction sa {};
    sigaction(kTimerSignals[i], nullptr, &sa);
    if (sa.sa_handler != on_timer_signal) continue;  // the code's own handler: its business
    itimerval v{};
    getitimer(kTimerWhich[i], &v);
    const bool armed = v.it_value.tv_sec || v.it_value.tv_usec;
    if (armed) {
      const itimerval zero{};
      setitimer(kTimerWhich[i], &zero, nullptr);
    }
    if ((armed || g_timer_fired) && !found) found = kTimerSignals[i];
  }
  if (g_timer_fired && !found) found = SIGALRM;
  g_timer_fired = 0;
  return found;
}

void append_answer(const Answer& a, std::uint32_t seq, std::uint32_t index) {
  static Out o;
  o.b.clear();
  encode_answer(o, a, seq, index);
  std::lock_guard<std::mutex> lock(g_answers_mu);
  if (g_answers_len + o.b.size() > g_answers_cap) {
    flush_answers_raw();
    if (o.b.size() > g_answers_cap) {
      g_answers_cap = std::max<std::size_t>(o.b.size(), 1 << 16);
      std::free(g_answers);
      g_answers = static_cast<char*>(std::malloc(g_answers_cap));
    }
  }
  copy_bytes(g_answers + g_answers_len, o.b.data(), o.b.size());
  g_answers_len += o.b.size();
}

// Batches are large buffers allocated and freed again and again: kept in
// the heap rather than mapped and unmapped each time (the page faults cost
// more than the copying).
void keep_buffers_mapped() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

// One call of a plugin routine in the environment `expected`: how the call
// left it changed is the answer's fpenv, and it is restored.
Answer call_checked(const Family& f, const graze_routine& r, const PluginCase& c, PluginScratch& s,
                    const FpEnv& expected) {
  Answer a = f.plugin_call(r, c, s);
  a.fpenv = fpenv_changes(expected, fpenv_now());
  if (a.fpenv) fpenv_restore(expected);
  return a;
}

std::string signal_name(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGABRT: return "SIGABRT";
    case SIGTRAP: return "SIGTRAP";
    case SIGSYS: return "SIGSYS";
    case SIGKILL: return "SIGKILL";
    case SIGTERM: return "SIGTERM";
    case SIGALRM: return "SIGALRM";
    case SIGVTALRM: return "SIGVTALRM";
    case SIGPROF: return "SIGPROF";
    case SIGXCPU: return "SIGXCPU";
    case SIGHUP: return "SIGHUP";
    case SIGINT: return "SIGINT";
    case SIGUSR1: return "SIGUSR1";
    case SIGUSR2: return "SIGUSR2";
    case SIGPIPE: return "SIGPIPE";
    default: return "SIG" + std::to_string(sig);
  }
}

}  // namespace

double checked_case_timeout(double seconds) {
  if (!(seconds > 0) || !(seconds <= kMaxCaseTimeout))
    throw PluginError("must be more than 0 and at most " + std::to_string(static_cast<int>(kMaxCaseTimeout)) +
                      " seconds (a day), not " + std::to_string(seconds));
  return seconds;
}

int worker_main(const std::string& path, double case_timeout, long parent) {
  // The worker dies with the thread that started it (graze killed with -9
  // leaves no worker spinning); if that thread is gone already, so is it.
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (parent > 0 && getppid() != parent) return 1;
  g_worker_pid = getpid();
  // The channel is the worker's alone: a program the audited code execs does
  // not inherit it, and a child it forks closes it.
  fcntl(kRequestFd, F_SETFD, FD_CLOEXEC);
  fcntl(kAnswerFd, F_SETFD, FD_CLOEXEC);
  pthread_atfork(nullptr, nullptr, on_fork_child);
  signal(SIGPIPE, SIG_DFL);
  if (!(case_timeout > 0) || case_timeout > kMaxCaseTimeout) case_timeout = kMaxCaseTimeout;
  keep_buffers_mapped();
  Out hello;
  hello.put(kTableMagic);
  Library lib;
  try {
    lib = open_library(path);
  } catch (const PluginError& e) {
    hello.put(std::uint32_t{1});
    hello.str(e.what());
    write_all(kAnswerFd, hello.b.data(), hello.b.size());
    return 0;
  }
  if (g_forked) _exit(0);  // a constructor of the library forked, and this is the child
  hello.put(std::uint32_t{0});
  hello.str(lib.info.name);
  hello.put(static_cast<std::uint32_t>(lib.info.routines.size()));
  for (const auto& r : lib.info.routines) {
    hello.str(r.name);
    hello.str(r.family);
    hello.put(static_cast<std::uint32_t>(r.type));
    hello.str(r.description);
    hello.put(r.flags);
  }
  if (!write_all(kAnswerFd, hello.b.data(), hello.b.size())) return 1;

  g_answers_cap = 1 << 16;
  g_answers = static_cast<char*>(std::malloc(g_answers_cap));
  // Fatal signals on an alternate stack (a stack overflow is a crash too).
  static std::vector<char> alt(1 << 16);
  stack_t ss{};
  ss.ss_sp = alt.data();
  ss.ss_size = alt.size();
  sigaltstack(&ss, nullptr);
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS}) {
    struct sigaction sa {};
    sa.sa_handler = on_fatal_signal;
    sa.sa_flags = SA_ONSTACK;
    sigaction(sig, &sa, nullptr);
  }
  for (int sig : kTimerSignals) {
    struct sigaction sa {};
    sa.sa_handler = on_timer_signal;
    sa.sa_flags = SA_ONSTACK | SA_RESTART;
    sigaction(sig, &sa, nullptr);
  }
  // The watchdog: a case past the timeout ends the worker (exit 124) after
  // the answers before it and a note naming it are written.
  std::atomic<long long> call_start{0};
  const long long limit_ns = static_cast<long long>(case_timeout * 1e9);
  auto now_ns = [] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
  std::thread([&] {
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(std::clamp<long long>(limit_ns / 4'000'000, 1, 50)));
      if (g_in_call && now_ns() - call_start > limit_ns) {
        std::lock_guard<std::mutex> lock(g_answers_mu);
        flush_answers_raw();
        write_note(kNoteTimeout, 0);
        _exit(kTimeoutExit);
      }
    }
  }).detach();

  const FpEnv clean = fpenv_now();
  std::vector<PluginScratch> scratch(lib.info.routines.size());
  In in{kRequestFd};
  // Answers are written at least this often, so that a batch of slow cases
  // never looks like a silent worker to the parent.
  constexpr long long kFlushEveryNs = 250'000'000;
  for (;;) {
    std::uint32_t magic = 0, seq = 0, routine = 0, n = 0, flags = 0;
    if (!in.get(magic)) return 0;  // the parent closed the pipe
    if (magic != kRequestMagic || !in.get(seq) || !in.get(routine) || !in.get(n) || !in.get(flags) ||
        routine >= lib.info.routines.size())
      return 2;
    // The whole batch is read before any answer is written (so that neither
    // side blocks on a full pipe), into one buffer.
    static std::vector<char> batch;
    static std::vector<std::size_t> at;
    batch.clear();
    at.assign(n, 0);
    for (std::uint32_t i = 0; i < n; ++i) {
      std::uint32_t nr = 0, ni = 0;
      if (!in.get(nr) || !in.get(ni)) return 2;
      if ((nr & kSameTail) && (i == 0 || (nr & ~kSameTail) != kRayReals || ni != 0)) return 2;  // a tail from nowhere
      at[i] = batch.size();
      const std::size_t bytes = 8 + (nr & ~kSameTail) * sizeof(double) + ni * sizeof(long long);
      batch.resize(at[i] + bytes);
      copy_bytes(batch.data() + at[i], &nr, 4);
      copy_bytes(batch.data() + at[i] + 4, &ni, 4);
      if (!in.raw(batch.data() + at[i] + 8, bytes - 8)) return 2;
    }
    g_seq = seq;
    const graze_routine& r = lib.table.routines[routine];
    const Family* fam = find_family(r.family);
    PluginCase c;
    long long last_flush = now_ns();
    for (std::uint32_t i = 0; i < n; ++i) {
      std::uint32_t nr = 0, ni = 0;
      const char* p = batch.data() + at[i];
      copy_bytes(&nr, p, 4);
      copy_bytes(&ni, p + 4, 4);
      if (nr & kSameTail) {  // the previous case's mesh, this case's ray
        copy_bytes(c.reals.data(), p + 8, kRayReals * sizeof(double));
      } else {
        c.reals.resize(nr);
        c.ints.resize(ni);
        copy_bytes(c.reals.data(), p + 8, nr * sizeof(double));
        copy_bytes(c.ints.data(), p + 8 + nr * sizeof(double), ni * sizeof(long long));
      }
      g_index = i;
      const long long start = now_ns();
      call_start = start;
      g_in_call = true;
      Answer a = call_checked(*fam, r, c, scratch[routine], clean);
      g_in_call = false;
      if (g_forked) _exit(0);  // the audited code forked, and this is the child
      if (flags & kCareful) {
        if (const int sig = timer_left()) {
          a = Answer{};
          a.fault = "crash:" + signal_name(sig) + " (a timer left armed with no handler)";
        }
      }
      append_answer(a, seq, i);
      if (start - last_flush > kFlushEveryNs) {
        std::lock_guard<std::mutex> lock(g_answers_mu);
        flush_answers_raw();
        last_flush = start;
      }
    }
    if (getpid() != g_worker_pid) _exit(0);  // forked past pthread_atfork (a raw clone)
    EndRecord end;
    end.seq = seq;
    end.count = n;
    end.status = timer_left() ? kTimerLeft : 0;
    std::lock_guard<std::mutex> lock(g_answers_mu);
    flush_answers_raw();
    write_all(kAnswerFd, &end, sizeof end);
  }
}

namespace {

// ---------------------------------------------------------------- the parent

std::vector<std::string>& worker_prefix() {
  static std::vector<std::string> p = {"/proc/self/exe", "__worker"};
  return p;
}

// Cases encoded for the wire, one after the other, and where each starts.
struct Encoded {
  std::vector<char> bytes;
  std::vector<std::size_t> offsets;
  std::vector<std::size_t> whole;  // per record: the whole record its tail is from (itself when whole)
  // Record i as a whole record (for a request that starts at it).
  std::vector<char> whole_record(std::size_t i) const {
    const std::size_t end = i + 1 < offsets.size() ? offsets[i + 1] : bytes.size();
    if (whole[i] == i) return {bytes.begin() + offsets[i], bytes.begin() + end};
    const std::size_t w = whole[i], wend = w + 1 < offsets.size() ? offsets[w + 1] : bytes.size();
    std::vector<char> r(bytes.begin() + offsets[w], bytes.begin() + wend);
    copy_bytes(r.data() + 8, bytes.data() + offsets[i] + 8, kRayReals * sizeof(double));
    return r;
  }
};

// Text from a plugin shown to a person (a description on a terminal, in a
// report): control characters, which could move a terminal's cursor or
// forge a line (C0, DEL, C1 as UTF-8), and bytes that are not UTF-8 are
// written as \xNN.
std::string printable(const std::string& s) {
  static const char hex[] = "0123456789abcdef";
  std::string out;
  auto escape = [&](unsigned char v) {
    out += "\\x";
    out += hex[v >> 4];
    out += hex[v & 15];
  };
  const auto* u = reinterpret_cast<const unsigned char*>(s.data());
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char ch = u[i];
    if (ch < 0x80) {
      if (ch < 0x20 || ch == 0x7F) escape(ch);
      else out += static_cast<char>(ch);
      ++i;
      continue;
    }
    // A well-formed UTF-8 sequence (no overlong form, no surrogate, at most U+10FFFF).
    const std::size_t len = ch >= 0xC2 && ch <= 0xDF ? 2 : ch >= 0xE0 && ch <= 0xEF ? 3 : ch >= 0xF0 && ch <= 0xF4 ? 4 : 0;
    bool ok = len > 0 && i + len <= s.size();
    for (std::size_t k = 1; ok && k < len; ++k) ok = (u[i + k] & 0xC0) == 0x80;
    if (ok && len == 3) ok = !(ch == 0xE0 && u[i + 1] < 0xA0) && !(ch == 0xED && u[i + 1] >= 0xA0);
    if (ok && len == 4) ok = !(ch == 0xF0 && u[i + 1] < 0x90) && !(ch == 0xF4 && u[i + 1] >= 0x90);
    if (ok && len == 2 && ch == 0xC2 && u[i + 1] <= 0x9F) {  // a C1 control
      escape(u[i + 1]);
      i += 2;
      continue;
    }
    if (!ok) {
      escape(ch);
      ++i;
      continue;
    }
    out.append(s, i, len);
    i += len;
  }
  return out;
}

// The command that runs a worker written in another language, by its file's
// extension (empty: a shared library, run by graze's own worker).
std::vector<std::string> external_command(const std::string& path) {
  auto ends = [&](const char* e) {
    const std::size_t n = std::strlen(e);
    return path.size() > n && path.compare(path.size() - n, n, e) == 0;
  };
  if (ends(".py")) return {"python3"};
  if (ends(".mjs") || ends(".js")) return {"node"};
  return {};
}

// A worker process and its two pipes.
class Worker {
 public:
  Worker(std::string path, double timeout) : path_(std::move(path)), timeout_(timeout) {}
  ~Worker() { stop(); }
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  // Starts the worker and reads its table. Throws PluginError.
  const TableInfo& start() {
    stop();
    int to[2], from[2];
    if (pipe2(to, O_CLOEXEC) != 0) throw PluginError("cannot create a pipe");
    if (pipe2(from, O_CLOEXEC) != 0) {
      ::close(to[0]);
      ::close(to[1]);
      throw PluginError("cannot create a pipe");
    }
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, to[0], kRequestFd);
    posix_spawn_file_actions_adddup2(&fa, from[1], kAnswerFd);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    // A process group of its own: helpers the audited code starts end with
    // the worker (kill of the group), not as orphans holding its pipes.
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attr, 0);
    // A worker in another language (docs/protocol.md) by its file's
    // extension: Python 3 or Node; graze's own worker for a shared library.
    std::vector<std::string> args = external_command(path_);
    external_ = !args.empty();
    if (!external_) args = worker_prefix();
    args.push_back(path_);
    args.push_back(std::to_string(static_cast<long long>(timeout_ * 1000)));
    args.push_back(std::to_string(static_cast<long>(getpid())));
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    // The reference workers' modules on the path of an external worker.
    std::vector<std::string> env_strings;
    for (char** e = environ; *e; ++e)
      if (std::strncmp(*e, "PYTHONPATH=", 11) != 0 && std::strncmp(*e, "NODE_PATH=", 10) != 0 &&
          std::strncmp(*e, "GRAZE_WORKER_JS=", 16) != 0)
        env_strings.push_back(*e);
    auto with_path = [](const char* var, const std::string& dir) {
      const char* old = std::getenv(var);
      return std::string(var) + "=" + dir + (old && *old ? ":" + std::string(old) : "");
    };
    env_strings.push_back(with_path("PYTHONPATH", std::string(GRAZE_WORKERS_DIR) + "/python"));
    env_strings.push_back(with_path("NODE_PATH", std::string(GRAZE_WORKERS_DIR) + "/js"));
    // ES modules do not read NODE_PATH: a JavaScript worker imports the
    // reference module by this path (await import(process.env.GRAZE_WORKER_JS)).
    env_strings.push_back(std::string("GRAZE_WORKER_JS=") + GRAZE_WORKERS_DIR + "/js/graze-worker.mjs");
    std::vector<char*> envp;
    for (auto& e : env_strings) envp.push_back(e.data());
    envp.push_back(nullptr);
    const int rc = external_ ? posix_spawnp(&pid_, argv[0], &fa, &attr, argv.data(), envp.data())
                             : posix_spawn(&pid_, argv[0], &fa, &attr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&attr);
    ::close(to[0]);
    ::close(from[1]);
    to_ = to[1];
    from_ = from[0];
    if (rc != 0) {
      pid_ = -1;
      stop();
      throw PluginError(std::string("cannot start a worker (") + args[0] + "): " + std::strerror(rc));
    }
    fcntl(to_, F_SETFL, fcntl(to_, F_GETFL) | O_NONBLOCK);
#ifdef SYS_pidfd_open
    pidfd_ = static_cast<int>(syscall(SYS_pidfd_open, pid_, 0));
#endif
    In in{from_, 30000, pidfd_};
    std::uint32_t magic = 0, status = 0, count = 0;
    if (!in.get(magic) || magic != kTableMagic || !in.get(status)) {
      stop();
      throw PluginError(path_ + ": the worker did not start (it crashed or timed out loading the plugin)");
    }
    if (status != 0) {
      std::string msg;
      in.str(msg);
      stop();
      throw PluginError(printable(msg));
    }
    TableInfo t;
    if (!in.str(t.name) || !in.get(count) || !valid_name(t.name.c_str()) || count > (1u << 16)) {
      stop();
      throw PluginError(path_ + ": the worker sent a malformed table");
    }
    for (std::uint32_t i = 0; i < count; ++i) {
      RoutineInfo r;
      std::uint32_t type = 0;
      if (!in.str(r.name) || !in.str(r.family) || !in.get(type) || !in.str(r.description) || !in.get(r.flags) ||
          !valid_name(r.name.c_str()) || !find_family(r.family) || (type != GRAZE_F32 && type != GRAZE_F64 && type != GRAZE_F80)) {
        stop();
        throw PluginError(path_ + ": the worker sent a malformed table");
      }
      r.type = static_cast<graze_scalar>(type);
      constexpr unsigned kKnown = GRAZE_THREAD_SAFE | GRAZE_REPORTS_HITS | GRAZE_FIRST_SURFACE | GRAZE_NO_INSIDE | GRAZE_PARITY;
      if (r.flags & ~kKnown) {
        stop();
        throw PluginError(path_ + ": the worker sent routine " + printable(r.name) + " with unknown flags");
      }
      t.routines.push_back(r);
    }
    table_ = t;
    return table_;
  }

  // Every case's answer; a case the worker died or hung on gets the fault,
  // and the worker is restarted for the cases after it.
  std::vector<Answer> run(std::uint32_t routine, const Encoded& cases) {
    const std::size_t n = cases.offsets.size();
    std::vector<Answer> out(n);
    std::size_t next = 0;
    // A worker that dies in a call of the audited code by a signal graze's
    // handler caught, or by its watchdog, writes a note naming the case, so
    // that case is blamed at once. A death without a note (audited code
    // that installs its own handler, resets it, calls exit(), garbles the
    // answers, is killed from outside) names no case: the batch then goes
    // one case a request from the first unanswered case, checked for
    // everything, so that the case that ends a worker is the one blamed.
    bool careful = false;
    while (next < n) {
      if (pid_ <= 0) start();
      const std::size_t begin = next, end = careful ? next + 1 : n;
      const std::uint32_t seq = ++seq_;
      // The request: a header and the cases [begin, end), as encoded.
      Out head;
      head.put(kRequestMagic);
      head.put(seq);
      head.put(routine);
      head.put(static_cast<std::uint32_t>(end - begin));
      head.put(careful ? kCareful : 0u);
      // The first record whole (a restarted worker has no previous mesh).
      const std::vector<char> first = cases.whole_record(begin);
      const std::size_t from = begin + 1 < n ? cases.offsets[begin + 1] : cases.bytes.size();
      const std::size_t to = end < n ? cases.offsets[end] : cases.bytes.size();
      // The worker's own watchdog ends a case at the timeout, and it writes
      // its answers at least every quarter second; these deadlines only
      // catch a worker that stopped reading or answering altogether.
      // An external worker writes each answer as it has it, so a silent one
      // past the case timeout is hung on its next case.
      const int patience_ms = external_ ? static_cast<int>(std::min(timeout_, kMaxCaseTimeout) * 1000) + 500
                                        : static_cast<int>(std::min(timeout_, kMaxCaseTimeout) * 2000) + 5000;
      const std::int64_t write_deadline = now_ms() + patience_ms;
      bool ok = write_by(to_, head.b.data(), head.b.size(), pidfd_, write_deadline) &&
                write_by(to_, first.data(), first.size(), pidfd_, write_deadline) &&
                (to <= from || write_by(to_, cases.bytes.data() + from, to - from, pidfd_, write_deadline));
      bool write_timed_out = !ok && now_ms() >= write_deadline;
      In in{from_, patience_ms, pidfd_};
      bool garbled = false, noted = false;
      NoteRecord note;
      std::uint32_t status = 0;
      bool ended = false;
      while (ok) {
        std::uint32_t magic = 0;
        if (!in.get(magic)) break;
        if (magic == kAnswerMagic && next < end) {
          AnswerRecord r;
          if (!decode_answer(in, out[next], r) || r.seq != seq || r.index != next - begin) {
            garbled = true;
            break;
          }
          ++next;
        } else if (magic == kEndMagic && next == end) {
          EndRecord e;
          if (!in.raw(reinterpret_cast<char*>(&e) + sizeof e.magic, sizeof e - sizeof e.magic) || e.seq != seq ||
              e.count != end - begin) {
            garbled = true;
            break;
          }
          status = e.status;
          ended = true;
          break;
        } else if (magic == kNoteMagic && next < end) {
          if (!in.raw(reinterpret_cast<char*>(&note) + sizeof note.magic, sizeof note - sizeof note.magic) ||
              note.seq != seq || note.index != next - begin) {
            garbled = true;
            break;
          }
          noted = true;
          break;
        } else {
          garbled = true;
          break;
        }
      }
      if (ended) {
        if ((status & kTimerLeft) && !careful) {
          // A timer armed somewhere in this request, its signal unhandled:
          // the request again, a case at a time, finds the case that armed it.
          careful = true;
          next = begin;
        }
        continue;
      }
      // The worker died or hung on case `next`, or garbled its answers: it
      // is never waited for alive.
      const bool timed_out = in.timed_out || write_timed_out;
      int st = 0;
      const bool dead = !timed_out && !garbled && exited_within(pid_, st, 1000);
      if (!dead) garbled = garbled || !timed_out;
      if (dead) {
        ::kill(-pid_, SIGKILL);  // its helpers; the worker itself is reaped
      } else {
        kill_group();
        waitpid(pid_, &st, 0);
      }
      pid_ = -1;
      stop();
      std::string fault;
      if (noted && note.kind == kNoteTimeout) fault = "timeout";
      else if (noted && note.kind == kNoteSignal) fault = "crash:" + signal_name(note.sig);
      else if (timed_out) fault = "timeout";
      else if (garbled) fault = "crash:garbled answer";
      else if (WIFSIGNALED(st)) fault = "crash:" + signal_name(WTERMSIG(st));
      else if (WIFEXITED(st)) fault = "crash:exit " + std::to_string(WEXITSTATUS(st));
      else fault = "crash";
      if (next == end) continue;  // every case answered; the worker died after (its end record lost)
      if (!noted && !careful) {
        careful = true;  // nothing blamed yet: case `next` runs alone next
        continue;
      }
      out[next] = Answer{};
      out[next].fault = fault;
      ++next;
      careful = false;  // the culprit found; the rest as fast as before
    }
    return out;
  }

 private:
  // Whether process pid ends within ms milliseconds (its status in st): a
  // worker that failed on a case is flushing its answers and re-raising.
  static bool exited_within(pid_t pid, int& st, int ms) {
    for (int waited = 0;; waited += 5) {
      const pid_t r = waitpid(pid, &st, WNOHANG);
      if (r == pid || r < 0) return true;
      if (waited >= ms) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  // The worker and every process of its group (helpers of the audited code).
  void kill_group() {
    if (pid_ <= 0) return;
    ::kill(-pid_, SIGKILL);
    ::kill(pid_, SIGKILL);
  }
  void stop() {
    if (to_ >= 0) ::close(to_);
    if (from_ >= 0) ::close(from_);
    if (pidfd_ >= 0) ::close(pidfd_);
    to_ = from_ = pidfd_ = -1;
    if (pid_ > 0) {
      kill_group();
      waitpid(pid_, nullptr, 0);
    }
    pid_ = -1;
  }
  std::string path_;
  double timeout_;
  pid_t pid_ = -1;
  int to_ = -1, from_ = -1, pidfd_ = -1;
  bool external_ = false;
  std::uint32_t seq_ = 0;
  TableInfo table_;
};

// This thread's worker for a plugin (one worker process per thread).
Worker& thread_worker(const std::string& path, double timeout) {
  thread_local std::map<std::string, std::unique_ptr<Worker>> workers;
  auto& w = workers[path];
  if (!w) w = std::make_unique<Worker>(path, timeout);
  return *w;
}

Encoded encode_all(const Family& f, const std::vector<const Case*>& cs) {
  Encoded e;
  thread_local PluginCase pc;
  e.offsets.reserve(cs.size());
  thread_local PluginCase last;
  e.whole.reserve(cs.size());
  for (const Case* c : cs) {
    const std::size_t index = e.offsets.size();
    e.offsets.push_back(e.bytes.size());
    f.plugin_encode(*c, pc);
    if (index > 0 && pc.reals.size() > kSameTailAbove && pc.reals.size() == last.reals.size() && pc.ints == last.ints &&
        std::equal(pc.reals.begin() + kRayReals, pc.reals.end(), last.reals.begin() + kRayReals)) {
      e.whole.push_back(e.whole.back());
      const std::uint32_t nr = kRayReals | kSameTail, ni = 0;
      const std::size_t at = e.bytes.size();
      e.bytes.resize(at + 8 + kRayReals * sizeof(double));
      copy_bytes(e.bytes.data() + at, &nr, 4);
      copy_bytes(e.bytes.data() + at + 4, &ni, 4);
      copy_bytes(e.bytes.data() + at + 8, pc.reals.data(), kRayReals * sizeof(double));
      continue;
    }
    e.whole.push_back(index);
    std::swap(last, pc);
    const PluginCase& cur = last;
    const std::uint32_t nr = static_cast<std::uint32_t>(cur.reals.size()), ni = static_cast<std::uint32_t>(cur.ints.size());
    const std::size_t at = e.bytes.size();
    e.bytes.resize(at + 8 + nr * sizeof(double) + ni * sizeof(long long));
    char* p = e.bytes.data() + at;
    copy_bytes(p, &nr, 4);
    copy_bytes(p + 4, &ni, 4);
    copy_bytes(p + 8, cur.reals.data(), nr * sizeof(double));
    copy_bytes(p + 8 + nr * sizeof(double), cur.ints.data(), ni * sizeof(long long));
  }
  return e;
}

Routine routine_of(const TableInfo& t, std::size_t i, const std::string& path, const std::string& prefix) {
  const RoutineInfo& ri = t.routines[i];
  const Family* f = find_family(ri.family);
  Routine r;
  r.family = f;
  r.variant = (prefix.empty() ? t.name : prefix) + "." + ri.name;
  r.type = plugin_abi::scalar_of(ri.type);
  r.shape = static_cast<Shape>(f->plugin_shape());
  r.summary = ri.description.empty() ? "(plugin " + path + ")" : printable(ri.description) + " (plugin " + path + ")";
  r.name = std::string(f->name()) + "/" + r.variant + "/" + std::string(to_string(r.type));
  r.reports_hits = (ri.flags & GRAZE_REPORTS_HITS) != 0;
  r.first_surface = (ri.flags & GRAZE_FIRST_SURFACE) != 0;
  r.no_inside = (ri.flags & GRAZE_NO_INSIDE) != 0;
  r.parity = (ri.flags & GRAZE_PARITY) != 0;
  r.plugin = path;
  return r;
}

}  // namespace

void set_worker_command(std::vector<std::string> prefix) { worker_prefix() = std::move(prefix); }

std::vector<std::string> load(const std::string& path, const Options& opt) {
  signal(SIGPIPE, SIG_IGN);  // a worker that dies makes writes fail, not graze
  if (!opt.in_process) keep_buffers_mapped();
  std::vector<Routine> rs;
  if (opt.in_process && !external_command(path).empty())
    throw PluginError(path + ": a worker in another language runs out of process only (no --in-process)");
  if (opt.in_process) {
    static std::deque<Library> loaded;  // never unloaded: routines point into them
    loaded.push_back(open_library(path));
    const Library* lib = &loaded.back();
    for (std::size_t i = 0; i < lib->info.routines.size(); ++i) {
      Routine r = routine_of(lib->info, i, path, opt.prefix);
      const graze_routine* gr = &lib->table.routines[i];
      const Family* f = r.family;
      auto mu = std::make_shared<std::mutex>();
      const bool thread_safe = (gr->flags & GRAZE_THREAD_SAFE) != 0;
      r.run = [f, gr, mu, thread_safe](const Case& c) {
        thread_local PluginCase pc;
        f->plugin_encode(c, pc);
        thread_local std::map<const graze_routine*, PluginScratch> scratch;
        std::unique_lock<std::mutex> lock(*mu, std::defer_lock);
        if (!thread_safe) lock.lock();
        return call_checked(*f, *gr, pc, scratch[gr], fpenv_now());
      };
      rs.push_back(std::move(r));
    }
  } else {
    checked_case_timeout(opt.case_timeout);
    const TableInfo& t = thread_worker(path, opt.case_timeout).start();
    for (std::size_t i = 0; i < t.routines.size(); ++i) {
      Routine r = routine_of(t, i, path, opt.prefix);
      const Family* f = r.family;
      const auto index = static_cast<std::uint32_t>(i);
      const double timeout = opt.case_timeout;
      r.run = [f, path, index, timeout](const Case& c) {
        return thread_worker(path, timeout).run(index, encode_all(*f, {&c}))[0];
      };
      r.run_batch = [f, path, index, timeout](const std::vector<const Case*>& cs) {
        return thread_worker(path, timeout).run(index, encode_all(*f, cs));
      };
      rs.push_back(std::move(r));
    }
  }
  std::vector<std::string> names;
  for (const auto& r : rs) names.push_back(r.name);
  try {
    add_routines(std::move(rs));
  } catch (const std::invalid_argument& e) {
    throw PluginError(path + ": " + e.what());
  }
  return names;
}

}  // namespace graze::plugins
