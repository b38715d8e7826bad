// host/plugin.cpp — the parent side of the plugin host: loading a plugin's
// routines, the workers that run them (one per runner thread), batches,
// deadlines, and the careful mode that finds the case a worker died on.
#include "host/plugin.hpp"
#include "src/families/point_in_polygon.hpp"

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
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <xmmintrin.h>
#endif

#include "host/library.hpp"
#include "host/wire.hpp"
#include "src/families/plugin_calls.hpp"
#include "src/families/strategies.hpp"
#include "src/family.hpp"

extern char** environ;

namespace graze::plugins {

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
  // The interpreters: python3 and node from PATH, or GRAZE_PYTHON and
  // GRAZE_NODE (a program, not a command line: no shell reads it).
  auto program = [](const char* var, const char* fallback) {
    const char* v = std::getenv(var);
    return std::string(v && *v ? v : fallback);
  };
  if (ends(".py")) return {program("GRAZE_PYTHON", "python3")};
  if (ends(".mjs") || ends(".js")) return {program("GRAZE_NODE", "node")};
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
      if (const std::string why = flags_problem(*find_family(r.family), r.flags); !why.empty()) {
        stop();
        throw PluginError(path_ + ": the worker sent routine " + printable(r.name) + ": " + why);
      }
      t.routines.push_back(r);
    }
    table_ = t;
    return table_;
  }

  // Every case's answer; a case the worker died or hung on gets the fault,
  // and the worker is restarted for the cases after it. The routine's time is
  // the sum over the requests whose end record says it (a request a worker
  // died in says nothing: its cases are not in `timed`).
  BatchAnswers run(std::uint32_t routine, const Encoded& cases) {
    const std::size_t n = cases.offsets.size();
    BatchAnswers batch;
    std::vector<Answer>& out = batch.answers;
    out.resize(n);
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
          if (status & ~(kTimerLeft | kTimed)) {
            garbled = true;
            break;
          }
          if (status & kTimed) {
            std::uint64_t ns = 0;
            if (!in.get(ns) || ns > kMaxRoutineNs) {
              garbled = true;
              break;
            }
            batch.routine_ns += ns;
            batch.timed += end - begin;
          }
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
    return batch;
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

// Every case as the routine of type `type` sees it (encode_seen: a strategy's
// view in place of the case's numbers); a case it cannot be given is left
// out, and ok[i] says which were sent.
Encoded encode_all(const Family& f, Scalar type, const std::vector<const Case*>& cs, std::vector<char>& ok) {
  Encoded e;
  thread_local PluginCase pc;
  e.offsets.reserve(cs.size());
  thread_local PluginCase last;
  e.whole.reserve(cs.size());
  ok.assign(cs.size(), 1);
  const void* last_key = nullptr;  // the family's key of `last`, where it has one
  auto ray_only = [&](const double* ray) {
    e.whole.push_back(e.whole.back());
    const std::uint32_t nr = kRayReals | kRayOnly, ni = 0;
    const std::size_t at = e.bytes.size();
    e.bytes.resize(at + 8 + kRayReals * sizeof(double));
    copy_bytes(e.bytes.data() + at, &nr, 4);
    copy_bytes(e.bytes.data() + at + 4, &ni, 4);
    copy_bytes(e.bytes.data() + at + 8, ray, kRayReals * sizeof(double));
  };
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const Case* c = cs[i];
    double ray[kRayReals];
    const void* key = c->view ? nullptr : f.plugin_body_key(*c, ray);
    if (key && key == last_key && !e.offsets.empty()) {  // the same body as the last whole record's
      e.offsets.push_back(e.bytes.size());
      ray_only(ray);
      continue;
    }
    if (!plugin_abi::encode_seen(f, type, *c, pc)) {
      ok[i] = 0;
      continue;
    }
    const std::size_t index = e.offsets.size();
    e.offsets.push_back(e.bytes.size());
    if (index > 0 && pc.reals.size() > kRayOnlyAbove && pc.reals.size() == last.reals.size() && pc.ints == last.ints &&
        std::equal(pc.reals.begin() + kRayReals, pc.reals.end(), last.reals.begin() + kRayReals)) {
      ray_only(pc.reals.data());
      continue;
    }
    e.whole.push_back(index);
    std::swap(last, pc);
    last_key = key;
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

// Whether a case can be given to a routine of type `type` (a strategy's view
// cannot be given to an f80 routine, nor a world object of another shape).
// A batch with the cases that cannot be given answered "not applicable" and
// the others sent in one request (each case encoded once).
BatchAnswers run_given(const Family& f, Scalar type, const std::vector<const Case*>& cs,
                       const std::function<BatchAnswers(const Encoded&)>& send) {
  std::vector<char> ok;
  const Encoded e = encode_all(f, type, cs, ok);
  if (e.offsets.size() == cs.size()) return send(e);
  BatchAnswers got = e.offsets.empty() ? BatchAnswers{} : send(e);
  BatchAnswers out;
  out.routine_ns = got.routine_ns;
  out.timed = got.timed;
  out.answers.resize(cs.size());
  for (std::size_t i = 0, k = 0; i < cs.size(); ++i) {
    if (ok[i]) out.answers[i] = std::move(got.answers.at(k++));
    else out.answers[i].applicable = false;
  }
  return out;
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
  r.cull_back = (ri.flags & GRAZE_CULL_BACK) != 0;
  r.param = point_in_polygon_param(ri.flags);
  r.plugin = path;
  // A sphere routine takes a centre and a radius, not the world quadric of
  // a transformed sphere.
  r.takes_world_object = std::string_view(f->name()) != "sphere";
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
      const Scalar type = r.type;
      r.run = [f, gr, mu, thread_safe, type](const Case& c) {
        thread_local PluginCase pc;
        if (!plugin_abi::encode_seen(*f, type, c, pc)) {
          Answer none;
          none.applicable = false;
          return none;
        }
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
      const Scalar type = r.type;
      auto send = [path, index, timeout](const Encoded& e) { return thread_worker(path, timeout).run(index, e); };
      r.run = [f, type, send](const Case& c) { return run_given(*f, type, {&c}, send).answers[0]; };
      r.run_batch = [f, type, send](const std::vector<const Case*>& cs) { return run_given(*f, type, cs, send); };
      rs.push_back(std::move(r));
    }
  }
  // Under the transform strategies too, as the built-in routines of a
  // family with a ray are: the routine is given the model-space ray or the
  // world-space object (src/families/strategies.cpp), family by family.
  std::vector<Routine> all;
  for (const Family* f : families()) {
    std::vector<Routine> mine;
    for (auto& r : rs)
      if (r.family == f) mine.push_back(std::move(r));
    if (mine.empty()) continue;
    if (f->transformable()) add_strategies(*f, mine, 0);
    for (auto& r : mine) all.push_back(std::move(r));
  }
  rs = std::move(all);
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