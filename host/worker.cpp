// host/worker.cpp — the worker process: loads the plugin, sends its table,
// answers requests on its own fds, and names the case that ends it (its
// fatal-signal handler and watchdog write a note). docs/protocol.md.
#include "host/plugin.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "host/library.hpp"
#include "host/wire.hpp"
#include "src/families/plugin_calls.hpp"
#include "src/family.hpp"

namespace graze::plugins {

namespace {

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

  // The clock's own cost, taken off each call's time: the mean of many
  // back-to-back readings (what an empty call would measure on average),
  // their slowest tenth left out (a preemption is not the clock's cost).
  // The mean, not the least: a call's time is then unbiased, over many.
  long long clock_cost = 0;
  {
    std::vector<long long> d(4000);
    for (auto& x : d) {
      const long long a = now_ns();
      x = now_ns() - a;
    }
    std::sort(d.begin(), d.end());
    const std::size_t keep = d.size() * 9 / 10;
    for (std::size_t i = 0; i < keep; ++i) clock_cost += d[i];
    clock_cost /= static_cast<long long>(keep);
  }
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
      if ((nr & kRayOnly) && (i == 0 || (nr & ~kRayOnly) != kRayReals || ni != 0)) return 2;  // a tail from nowhere
      at[i] = batch.size();
      const std::size_t bytes = 8 + (nr & ~kRayOnly) * sizeof(double) + ni * sizeof(long long);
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
    long long routine_ns = 0;  // signed: a call faster than the mean clock cost takes off
    for (std::uint32_t i = 0; i < n; ++i) {
      std::uint32_t nr = 0, ni = 0;
      const char* p = batch.data() + at[i];
      copy_bytes(&nr, p, 4);
      copy_bytes(&ni, p + 4, 4);
      c.same_body = (nr & kRayOnly) != 0;
      if (nr & kRayOnly) {  // the previous case's mesh, this case's ray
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
      // The call's own time: the routine and graze's wrapper around it (the
      // answer's conversion, the environment's check), as a built-in's is timed.
      routine_ns += now_ns() - start - clock_cost;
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
    end.status = (timer_left() ? kTimerLeft : 0) | kTimed;
    std::lock_guard<std::mutex> lock(g_answers_mu);
    flush_answers_raw();
    const std::uint64_t ns = static_cast<std::uint64_t>(std::max(0LL, routine_ns));
    char tail[sizeof end + sizeof ns];
    copy_bytes(tail, &end, sizeof end);
    copy_bytes(tail + sizeof end, &ns, sizeof ns);
    write_all(kAnswerFd, tail, sizeof tail);
  }
}

}  // namespace graze::plugins
