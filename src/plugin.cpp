// src/plugin.cpp
#include "src/plugin.hpp"

#include <dlfcn.h>
#include <malloc.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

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
    if (r.flags & ~(GRAZE_THREAD_SAFE | GRAZE_REPORTS_HITS | GRAZE_FIRST_SURFACE))
      throw PluginError(at + "unknown flags " + std::to_string(r.flags & ~(GRAZE_THREAD_SAFE | GRAZE_REPORTS_HITS | GRAZE_FIRST_SURFACE)));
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

constexpr std::uint32_t kTableMagic = 0x4752'5a54, kRequestMagic = 0x4752'5a51, kAnswerMagic = 0x4752'5a41;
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

// Reads from a file descriptor through a buffer, with an optional deadline
// for each refill (a silent peer is a timeout, not a hang).
struct In {
  int fd;
  int timeout_ms = -1;  // −1: wait for ever
  bool timed_out = false;
  std::vector<char> buf = std::vector<char>(1 << 16);
  std::size_t pos = 0, len = 0;
  bool refill() {
    if (timeout_ms >= 0) {
      pollfd pfd{fd, POLLIN, 0};
      int r;
      do r = poll(&pfd, 1, timeout_ms);
      while (r < 0 && errno == EINTR);
      if (r == 0) {
        timed_out = true;
        return false;
      }
      if (r < 0) return false;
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

struct AnswerRecord {
  std::uint32_t magic = kAnswerMagic;
  std::uint32_t fpenv = 0;
  std::uint8_t hit = 0, inside = 0, applicable = 1, pad = 0;
  std::int32_t root_count = 0, triangle = -1;
  long double t = 0, t1 = 0, value = 0, r0 = 0, r1 = 0;
  std::uint32_t hits = 0, fault_len = 0;
};

void encode_answer(Out& o, const Answer& a) {
  AnswerRecord r;
  r.fpenv = a.fpenv;
  r.hit = a.hit;
  r.inside = a.inside;
  r.applicable = a.applicable;
  r.root_count = a.root_count;
  r.triangle = a.triangle;
  r.t = a.t, r.t1 = a.t1, r.value = a.value, r.r0 = a.roots[0], r.r1 = a.roots[1];
  r.hits = static_cast<std::uint32_t>(a.hit_triangles.size());
  r.fault_len = static_cast<std::uint32_t>(a.fault.size());
  o.put(r);
  for (int h : a.hit_triangles) o.put(static_cast<std::int32_t>(h));
  o.b.insert(o.b.end(), a.fault.begin(), a.fault.end());
}

bool decode_answer(In& in, Answer& a) {
  AnswerRecord r;
  if (!in.get(r) || r.magic != kAnswerMagic || r.hits > (1u << 24) || r.fault_len > 4096) return false;
  a = Answer{};
  a.fpenv = r.fpenv;
  a.hit = r.hit, a.inside = r.inside, a.applicable = r.applicable;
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

void flush_answers_raw() {
  const std::size_t n = g_answers_len.load();
  if (n > 0) write_all(kAnswerFd, g_answers, n);
  g_answers_len = 0;
}

void on_fatal_signal(int sig) {
  // The answers before the crashing case, then death by the same signal:
  // the parent reads them and names the signal.
  flush_answers_raw();
  signal(sig, SIG_DFL);
  raise(sig);
}

void append_answer(const Answer& a) {
  static Out o;
  o.b.clear();
  encode_answer(o, a);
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

}  // namespace

int worker_main(const std::string& path, double case_timeout) {
  signal(SIGPIPE, SIG_DFL);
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
  // The watchdog: a case past the timeout ends the worker (exit 124) after
  // the answers before it are written.
  std::atomic<bool> in_call{false};
  std::atomic<long long> call_start{0};
  const long long limit_ns = static_cast<long long>(case_timeout * 1e9);
  auto now_ns = [] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
  std::thread([&] {
    for (;;) {
      std::this_thread::sleep_for(std::chrono::milliseconds(std::clamp<long long>(limit_ns / 4'000'000, 1, 50)));
      if (in_call && now_ns() - call_start > limit_ns) {
        std::lock_guard<std::mutex> lock(g_answers_mu);
        flush_answers_raw();
        _exit(kTimeoutExit);
      }
    }
  }).detach();

  const FpEnv clean = fpenv_now();
  std::vector<PluginScratch> scratch(lib.info.routines.size());
  In in{kRequestFd};
  for (;;) {
    std::uint32_t magic = 0, routine = 0, n = 0;
    if (!in.get(magic)) return 0;  // the parent closed the pipe
    if (magic != kRequestMagic || !in.get(routine) || !in.get(n) || routine >= lib.info.routines.size()) return 2;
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
    const graze_routine& r = lib.table.routines[routine];
    const Family* fam = find_family(r.family);
    PluginCase c;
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
      call_start = now_ns();
      in_call = true;
      const Answer a = call_checked(*fam, r, c, scratch[routine], clean);
      in_call = false;
      append_answer(a);
    }
    std::lock_guard<std::mutex> lock(g_answers_mu);
    flush_answers_raw();
  }
}

namespace {

// ---------------------------------------------------------------- the parent

std::vector<std::string>& worker_prefix() {
  static std::vector<std::string> p = {"/proc/self/exe", "__worker"};
  return p;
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
    default: return "SIG" + std::to_string(sig);
  }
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

// Whether process pid ends within ms milliseconds (its status in st): a
// worker that failed on a case is flushing its answers and re-raising.
bool exited_within(pid_t pid, int& st, int ms) {
  for (int waited = 0;; waited += 5) {
    const pid_t r = waitpid(pid, &st, WNOHANG);
    if (r == pid || r < 0) return true;
    if (waited >= ms) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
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
    if (pipe2(to, O_CLOEXEC) != 0 || pipe2(from, O_CLOEXEC) != 0) throw PluginError("cannot create a pipe");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, to[0], kRequestFd);
    posix_spawn_file_actions_adddup2(&fa, from[1], kAnswerFd);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    std::vector<std::string> args = worker_prefix();
    args.push_back(path_);
    args.push_back(std::to_string(static_cast<long long>(timeout_ * 1000)));
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int rc = posix_spawn(&pid_, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(to[0]);
    ::close(from[1]);
    to_ = to[1];
    from_ = from[0];
    if (rc != 0) {
      stop();
      throw PluginError(std::string("cannot start a worker (") + args[0] + "): " + std::strerror(rc));
    }
    In in{from_, 30000};
    std::uint32_t magic = 0, status = 0, count = 0;
    if (!in.get(magic) || magic != kTableMagic || !in.get(status)) {
      stop();
      throw PluginError(path_ + ": the worker did not start (it crashed or timed out loading the plugin)");
    }
    if (status != 0) {
      std::string msg;
      in.str(msg);
      stop();
      throw PluginError(msg);
    }
    TableInfo t;
    if (!in.str(t.name) || !in.get(count)) throw PluginError(path_ + ": the worker sent a malformed table");
    for (std::uint32_t i = 0; i < count; ++i) {
      RoutineInfo r;
      std::uint32_t type = 0;
      if (!in.str(r.name) || !in.str(r.family) || !in.get(type) || !in.str(r.description) || !in.get(r.flags))
        throw PluginError(path_ + ": the worker sent a malformed table");
      r.type = static_cast<graze_scalar>(type);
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
    // A worker that dies by a signal or its watchdog has written the answers
    // before the case that killed it, so `next` is the culprit. One that
    // exits (audited code calling exit(), _exit()) or garbles its answers
    // may have lost answers it held: the rest of the batch then goes one
    // case a request, so that the case that ends a worker is the one blamed.
    bool one_at_a_time = false;
    while (next < n) {
      if (pid_ <= 0) start();
      const std::size_t end = one_at_a_time ? next + 1 : n;
      // The request: a header and the cases [next, end), as encoded.
      Out head;
      head.put(kRequestMagic);
      head.put(routine);
      head.put(static_cast<std::uint32_t>(end - next));
      // The first record whole (a restarted worker has no previous mesh).
      const std::vector<char> first = cases.whole_record(next);
      const std::size_t from = next + 1 < n ? cases.offsets[next + 1] : cases.bytes.size();
      const std::size_t to = end < n ? cases.offsets[end] : cases.bytes.size();
      bool ok = write_all(to_, head.b.data(), head.b.size()) && write_all(to_, first.data(), first.size()) &&
                (to <= from || write_all(to_, cases.bytes.data() + from, to - from));
      // The worker's own watchdog ends a case at the timeout; this deadline
      // only catches a worker that stopped answering altogether.
      In in{from_, static_cast<int>(timeout_ * 2000) + 5000};
      while (ok && next < end) {
        if (!decode_answer(in, out[next])) break;
        ++next;
      }
      if (next == end) continue;
      // The worker died or hung on case `next`, or garbled its answers (it
      // wrote to the protocol's fd): it is never waited for alive.
      int st = 0;
      ::close(to_);
      to_ = -1;
      bool garbled = false;
      if (in.timed_out) {
        ::kill(pid_, SIGKILL);
        waitpid(pid_, &st, 0);
      } else if (!exited_within(pid_, st, 1000)) {
        garbled = true;
        ::kill(pid_, SIGKILL);
        waitpid(pid_, &st, 0);
      }
      pid_ = -1;
      ::close(from_);
      from_ = -1;
      std::string fault;
      if (in.timed_out) fault = "timeout";
      else if (garbled) fault = "crash:garbled answer";
      else if (WIFSIGNALED(st)) fault = "crash:" + signal_name(WTERMSIG(st));
      else if (WIFEXITED(st) && WEXITSTATUS(st) == kTimeoutExit) fault = "timeout";
      else if (WIFEXITED(st)) fault = "crash:exit " + std::to_string(WEXITSTATUS(st));
      else fault = "crash";
      const bool knows_its_case = in.timed_out || (WIFSIGNALED(st) && !garbled) ||
                                  (WIFEXITED(st) && WEXITSTATUS(st) == kTimeoutExit);
      if (!knows_its_case && !one_at_a_time && end - next > 1) {
        one_at_a_time = true;  // nothing blamed yet: case `next` runs alone next
        continue;
      }
      out[next] = Answer{};
      out[next].fault = fault;
      ++next;
    }
    return out;
  }

 private:
  void stop() {
    if (to_ >= 0) ::close(to_);
    if (from_ >= 0) ::close(from_);
    to_ = from_ = -1;
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    pid_ = -1;
  }
  std::string path_;
  double timeout_;
  pid_t pid_ = -1;
  int to_ = -1, from_ = -1;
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
  r.summary = ri.description.empty() ? "(plugin " + path + ")" : ri.description + " (plugin " + path + ")";
  r.name = std::string(f->name()) + "/" + r.variant + "/" + std::string(to_string(r.type));
  r.reports_hits = (ri.flags & GRAZE_REPORTS_HITS) != 0;
  r.first_surface = (ri.flags & GRAZE_FIRST_SURFACE) != 0;
  r.plugin = path;
  return r;
}

}  // namespace

void set_worker_command(std::vector<std::string> prefix) { worker_prefix() = std::move(prefix); }

std::vector<std::string> load(const std::string& path, const Options& opt) {
  signal(SIGPIPE, SIG_IGN);  // a worker that dies makes writes fail, not graze
  if (!opt.in_process) keep_buffers_mapped();
  std::vector<Routine> rs;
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
