// src/output_file.cpp: see output_file.hpp.
#include "orbmaint/io/output_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <set>
#include <stdexcept>

#include "orbmaint/io/sweep.hpp"
#include "orbmaint/leo/problem.hpp"

namespace orbmaint::io {

using leo::InvalidInput;

namespace {

std::string reason() { return std::strerror(errno); }

std::string base_name(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The directory resolved through symlinks, then the file name: two spellings of one output agree.
std::string canonical(const std::string& path) {
  char buf[PATH_MAX];
  const std::string dir = directory_of(path);
  return std::string(::realpath(dir.c_str(), buf) ? buf : dir.c_str()) + "/" + base_name(path);
}

bool same_inode(const struct stat& a, const struct stat& b) { return a.st_dev == b.st_dev && a.st_ino == b.st_ino; }

// What a SIGINT or SIGTERM that ends the process removes first (only async-signal-safe calls in
// the handler: unlink, sigaction, raise): the temporaries written so far and the locks. Only a
// signal whose handling before was the default one ends the process.
constexpr int kMaxCleanup = 8;
struct Cleanup {
  const char* tmp;
  const char* lock;
  volatile std::sig_atomic_t tmp_written;
};
Cleanup g_cleanup[kMaxCleanup];
volatile std::sig_atomic_t g_cleanup_count = 0;
struct sigaction g_before_int {
}, g_before_term{};

extern "C" void remove_outputs_and_die(int sig) {
  const struct sigaction& before = sig == SIGINT ? g_before_int : g_before_term;
  // Only a signal whose handling before was the default ends the process here. Under a host
  // program with a handler of its own (Python's records the signal and returns) the process goes
  // on writing, so the outputs stay, to be removed as the call unwinds (release()): the host's
  // handler gets the signal (KeyboardInterrupt once the call returns), unless a sweep was already
  // told to stop by an earlier one, which is then absorbed (a KeyboardInterrupt raised into the
  // interruption's own error would garble it).
  if (before.sa_handler != SIG_DFL || (before.sa_flags & SA_SIGINFO)) {
    if (sweep::StopOnSignal::received() != 0) return;
    ::sigaction(sig, &before, nullptr);  // the host's handling from now on, and for this signal:
    ::raise(sig);                        // delivered to it as this handler returns
    return;
  }
  for (int i = 0; i < g_cleanup_count; ++i) {
    if (g_cleanup[i].tmp_written) ::unlink(g_cleanup[i].tmp);
    ::unlink(g_cleanup[i].lock);
  }
  ::sigaction(sig, sig == SIGINT ? &g_before_int : &g_before_term, nullptr);
  ::raise(sig);  // delivered as the handler returns: the process ends as the signal says
}

}  // namespace

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

void write_file_synced(const std::string& path, const std::string& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw std::runtime_error("cannot write '" + path + "': " + reason());
  const char* p = bytes.data();
  std::size_t n = bytes.size();
  bool ok = true;
  while (ok && n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) ok = false;
    else {
      p += w;
      n -= static_cast<std::size_t>(w);
    }
  }
  ok = ok && ::fsync(fd) == 0;
  const std::string why = ok ? "" : reason();
  if (::close(fd) != 0 && ok) {
    ok = false;
  }
  if (!ok) {
    const std::string msg = "cannot write '" + path + "': " + (why.empty() ? reason() : why);
    ::unlink(path.c_str());
    throw std::runtime_error(msg);
  }
}

void sync_directory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const std::string msg = "cannot sync directory '" + dir + "': " + reason();
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(msg);
  }
  ::close(fd);
}

OutputFiles::OutputFiles(const std::vector<OutputPath>& outputs, const std::vector<std::string>& inputs) {
  std::vector<struct stat> input_stats;
  for (const std::string& in : inputs) {
    struct stat st {};
    if (!in.empty() && ::stat(in.c_str(), &st) == 0) input_stats.push_back(st);
  }
  std::set<std::string> seen;
  try {
    for (const OutputPath& o : outputs) {
      if (o.path.empty()) throw InvalidInput(o.param, "must name a file, not be empty");
      // orbmaint's own side files: writing one would replace another run's temporary, lock or
      // checkpoint under its feet.
      for (const char* side : {".tmp", ".lock", ".checkpoint"}) {
        const std::string end = side;
        if (o.path.size() > end.size() && o.path.compare(o.path.size() - end.size(), end.size(), end) == 0)
          throw InvalidInput(o.param, "'" + o.path + "' ends in " + end +
                                          ": that is the name of orbmaint's temporary, lock or checkpoint files");
      }
      const std::string dir = directory_of(o.path);
      struct stat st {};
      if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || ::access(dir.c_str(), W_OK | X_OK) != 0)
        throw InvalidInput(o.param, "directory of '" + o.path + "' does not exist or is not writable");
      Entry e{o, o.path + ".tmp", o.path + ".lock"};
      std::vector<std::string> family = {o.path, e.tmp, e.lock};
      for (const std::string& c : o.companions) family.push_back(c);
      for (const std::string& f : family) {
        if (!seen.insert(canonical(f)).second)
          throw InvalidInput(o.param, "'" + o.path + "' is also another output of this command");
        if (::stat(f.c_str(), &st) != 0) continue;
        if (S_ISDIR(st.st_mode)) throw InvalidInput(o.param, "'" + f + "' is a directory, not a file");
        if (!S_ISREG(st.st_mode)) throw InvalidInput(o.param, "'" + f + "' exists and is not a regular file");
        for (const struct stat& in : input_stats)
          if (same_inode(st, in)) throw InvalidInput(o.param, "'" + f + "' is an input of this command");
      }
      entries_.push_back(e);
    }
    // Locks last, and in order, once every path is known to be usable.
    for (Entry& e : entries_) {
      for (;;) {
        e.lock_fd = ::open(e.lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
        if (e.lock_fd < 0) throw InvalidInput(e.out.param, "cannot create the lock '" + e.lock + "': " + reason());
        if (::flock(e.lock_fd, LOCK_EX | LOCK_NB) != 0) {
          const bool busy = errno == EWOULDBLOCK;
          const std::string why = reason();
          ::close(e.lock_fd);
          e.lock_fd = -1;
          if (busy)
            throw InvalidInput(
                e.out.param,
                "'" + e.out.path + "' is being written by another orbmaint process (lock '" + e.lock + "')");
          throw InvalidInput(e.out.param, "cannot lock '" + e.lock + "': " + why);
        }
        // The holder before us may have removed the file we locked: then lock the new one.
        struct stat held {
        }, now{};
        if (::fstat(e.lock_fd, &held) == 0 && ::stat(e.lock.c_str(), &now) == 0 && same_inode(held, now)) break;
        ::close(e.lock_fd);
        e.lock_fd = -1;
      }
    }
  } catch (...) {
    release();
    throw;
  }
  if (g_cleanup_count == 0 && entries_.size() <= static_cast<std::size_t>(kMaxCleanup)) {
    for (std::size_t k = 0; k < entries_.size(); ++k)
      g_cleanup[k] = {entries_[k].tmp.c_str(), entries_[k].lock.c_str(), 0};
    g_cleanup_count = static_cast<int>(entries_.size());
    registered_ = true;
    sweep::catch_int_and_term(remove_outputs_and_die, g_before_int, g_before_term);
  }
}

OutputFiles::~OutputFiles() { release(); }

void OutputFiles::release() noexcept {
  if (registered_) {
    ::sigaction(SIGINT, &g_before_int, nullptr);
    ::sigaction(SIGTERM, &g_before_term, nullptr);
    g_cleanup_count = 0;
    registered_ = false;
  }
  for (Entry& e : entries_) {
    if (e.written) ::unlink(e.tmp.c_str());
    e.written = false;
    if (e.lock_fd >= 0) {
      ::unlink(e.lock.c_str());  // while still holding it, so no one waits on a removed file
      ::close(e.lock_fd);
      e.lock_fd = -1;
    }
  }
}

bool OutputFiles::exists(std::size_t k) const {
  struct stat st {};
  return ::stat(entries_.at(k).out.path.c_str(), &st) == 0;
}

void OutputFiles::refuse_existing(bool force) const {
  if (force) return;
  for (std::size_t k = 0; k < entries_.size(); ++k)
    if (exists(k))
      throw InvalidInput(entries_[k].out.param, "'" + entries_[k].out.path + "' exists: use --force to replace it");
}

void OutputFiles::write(std::size_t k, const std::string& bytes) {
  Entry& e = entries_.at(k);
  e.written = true;  // from here a failure must remove it
  if (registered_) g_cleanup[k].tmp_written = 1;
  write_file_synced(e.tmp, bytes);
}

const std::string& OutputFiles::begin_in_place(std::size_t k) {
  Entry& e = entries_.at(k);
  e.written = true;
  if (registered_) g_cleanup[k].tmp_written = 1;
  return e.tmp;
}

void OutputFiles::sync_in_place(std::size_t k) {
  const Entry& e = entries_.at(k);
  const int fd = ::open(e.tmp.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error("cannot write '" + e.tmp + "': " + reason());
  const bool ok = ::fsync(fd) == 0;
  const std::string why = ok ? "" : reason();
  ::close(fd);
  if (!ok) throw std::runtime_error("cannot write '" + e.tmp + "': " + why);
}

void OutputFiles::commit() {
  for (const Entry& e : entries_)
    if (!e.written) throw std::logic_error("OutputFiles::commit: '" + e.out.path + "' was not written");
  std::set<std::string> dirs;
  for (Entry& e : entries_) {
    if (::rename(e.tmp.c_str(), e.out.path.c_str()) != 0)
      throw std::runtime_error("cannot rename '" + e.tmp + "' to '" + e.out.path + "': " + reason());
    e.written = false;
    if (registered_) g_cleanup[&e - entries_.data()].tmp_written = 0;
    dirs.insert(directory_of(e.out.path));
  }
  for (const std::string& d : dirs) sync_directory(d);
}

}  // namespace orbmaint::io
