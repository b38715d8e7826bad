// host/wire.cpp — the worker protocol's bytes (host/wire.hpp).
#include "host/wire.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>

namespace graze::plugins {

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

std::int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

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

void encode_answer(Out& o, const Answer& a, std::uint32_t seq, std::uint32_t index) {
  AnswerRecord r;
  r.seq = seq;
  r.index = index;
  r.fpenv = a.fpenv;
  r.hit = a.hit;
  r.inside = static_cast<std::uint8_t>((a.inside ? 1 : 0) | (a.on_boundary ? 2 : 0));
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

bool decode_answer(In& in, Answer& a, AnswerRecord& r) {
  if (!in.raw(reinterpret_cast<char*>(&r) + sizeof r.magic, sizeof r - sizeof r.magic) || r.hits > (1u << 24) ||
      r.fault_len > 4096)
    return false;
  a = Answer{};
  a.fpenv = r.fpenv;
  a.hit = r.hit, a.inside = (r.inside & 1) != 0, a.applicable = r.applicable, a.outside_range = r.outside_range != 0;
  a.on_boundary = (r.inside & 2) != 0;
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

}  // namespace graze::plugins
