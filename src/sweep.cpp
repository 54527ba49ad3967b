// src/sweep.cpp: checkpoint log, signal stop and progress display (see sweep.hpp).
#include "orbmaint/io/sweep.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>

namespace orbmaint::sweep {

namespace {

constexpr char kMagic[8] = {'O', 'R', 'B', 'M', 'C', 'K', 'P', '2'};
constexpr char kOldMagic[7] = {'O', 'R', 'B', 'M', 'C', 'K', 'P'};  // any version: "ORBMCKP" + digit
constexpr std::size_t kHeaderBytes = 40;

struct HeaderFields {
  char magic[8];
  std::uint64_t fingerprint, n_points, width;
};
static_assert(sizeof(HeaderFields) == 32);

std::string header_bytes(std::uint64_t fp, std::uint64_t n_points, std::uint64_t width) {
  HeaderFields h{};
  std::memcpy(h.magic, kMagic, 8);
  h.fingerprint = fp;
  h.n_points = n_points;
  h.width = width;
  const std::uint64_t sum = fnv1a(&h, sizeof h);
  std::string out(reinterpret_cast<const char*>(&h), sizeof h);
  out.append(reinterpret_cast<const char*>(&sum), sizeof sum);
  return out;
}

std::runtime_error io_error(const std::string& what, const std::string& path) {
  return std::runtime_error("cannot " + what + " checkpoint '" + path + "': " + std::strerror(errno));
}

// write() until every byte is out (a short write is retried; EINTR is not an error).
bool write_all(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);
struct sigaction g_before_int {
}, g_before_term{};

extern "C" void record_signal(int sig) {
  g_signal.store(sig);
  // A second signal, of either kind, gets the handling from before the sweep (which ends the process).
  (void)sig;
  ::sigaction(SIGINT, &g_before_int, nullptr);
  ::sigaction(SIGTERM, &g_before_term, nullptr);
}

}  // namespace

std::uint64_t fnv1a(const void* data, std::size_t size, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

std::uint64_t fingerprint(const std::string& text) { return fnv1a(text.data(), text.size()); }

std::size_t CheckpointLog::read_at(char* p, std::size_t n, std::size_t at) const {
  std::size_t got = 0;
  while (got < n) {
    const ssize_t r = ::pread(fd_, p + got, n - got, static_cast<off_t>(at + got));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) throw io_error("read", path_);
    if (r == 0) break;
    got += static_cast<std::size_t>(r);
  }
  return got;
}

std::size_t CheckpointLog::scan(std::size_t end, const RecordVisitor* visit) const {
  // Streamed through a buffer of at most 4 MiB, so memory does not grow with the log; smaller for
  // a short log, and not zeroed (a fresh log has no records, and zeroing 4 MiB on every open was a
  // noticeable part of a short catalogue).
  const std::size_t rec_bytes = 8 * (width_ + 2);
  const std::size_t records = end > kHeaderBytes ? (end - kHeaderBytes) / rec_bytes : 0;
  const std::size_t per_read = std::clamp<std::size_t>((4u << 20) / rec_bytes, 1, std::max<std::size_t>(records, 1));
  const std::size_t buf_size = per_read * rec_bytes;
  const std::unique_ptr<char[]> buf(new char[buf_size]);
  std::vector<double> values(width_);
  std::size_t pos = kHeaderBytes;
  while (pos + rec_bytes <= end) {
    const std::size_t got = read_at(buf.get(), std::min(buf_size, (end - pos) / rec_bytes * rec_bytes), pos);
    if (got < rec_bytes) break;
    for (std::size_t off = 0; off + rec_bytes <= got; off += rec_bytes) {
      const char* p = buf.get() + off;
      std::uint64_t index = 0, sum = 0;
      std::memcpy(&index, p, 8);
      std::memcpy(&sum, p + rec_bytes - 8, 8);
      if (fnv1a(p, rec_bytes - 8) != sum || index >= n_points_) return pos;
      if (visit) {
        // (Copied out: the buffer's bytes need not be aligned for doubles.)
        std::memcpy(values.data(), p + 8, 8 * width_);
        (*visit)(index, values.data());
      }
      pos += rec_bytes;
    }
  }
  return pos;
}

CheckpointLog::CheckpointLog(const std::string& path, std::uint64_t fp, std::uint64_t n_points, std::uint64_t width)
    : width_(width), n_points_(n_points), path_(path) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) throw io_error("open", path);
  try {
    struct stat st {};
    if (::fstat(fd_, &st) != 0) throw io_error("read", path);
    const std::size_t file_size = static_cast<std::size_t>(st.st_size);
    const std::string header = header_bytes(fp, n_points, width);
    std::string head(kHeaderBytes, '\0');
    head.resize(read_at(head.data(), kHeaderBytes, 0));
    if (file_size < kHeaderBytes && header.compare(0, head.size(), head) == 0) {
      // Absent, empty, or a header torn by a kill as the log was created: start it afresh.
      if (::ftruncate(fd_, 0) != 0 || !write_all(fd_, header.data(), header.size()) || ::fsync(fd_) != 0)
        throw io_error("write", path);
      size_ = header.size();
      return;
    }
    if (head != header) {
      if (head.size() >= 8 && std::memcmp(head.data(), kOldMagic, 7) == 0 && head[7] != kMagic[7])
        throw std::invalid_argument("checkpoint '" + path + "' is in an older format (" + head.substr(0, 8) +
                                    ") this version cannot resume: remove it, or run with --force instead of --resume");
      if (head.size() < 8 || std::memcmp(head.data(), kMagic, 8) != 0)  // not even our format's mark
        throw std::invalid_argument("checkpoint '" + path +
                                    "' is not an orbmaint checkpoint (its header is damaged, or it is another "
                                    "file); remove it, or run with --force instead of --resume");
      throw std::invalid_argument("checkpoint '" + path +
                                  "' belongs to a different configuration (or an earlier build of orbmaint wrote it); "
                                  "remove it, or run with --force instead of --resume");
    }
    // The longest prefix of whole records with correct checksums; the rest is cut off.
    const std::size_t pos = scan(file_size, nullptr);
    if (pos != file_size && (::ftruncate(fd_, static_cast<off_t>(pos)) != 0 || ::fsync(fd_) != 0))
      throw io_error("repair", path);
    size_ = pos;
    dropped_ = file_size - pos;
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

void CheckpointLog::for_each_record(const RecordVisitor& visit) const { scan(size_, &visit); }

CheckpointLog::~CheckpointLog() {
  if (fd_ >= 0) ::close(fd_);
}

void CheckpointLog::append(const std::vector<std::size_t>& indices, const double* values) {
  const std::size_t rec_bytes = 8 * (width_ + 2);
  std::string batch(indices.size() * rec_bytes, '\0');
  char* p = batch.data();
  for (std::size_t i : indices) {
    const std::uint64_t index = i;
    std::memcpy(p, &index, 8);
    std::memcpy(p + 8, values, 8 * width_);
    values += width_;
    const std::uint64_t sum = fnv1a(p, rec_bytes - 8);
    std::memcpy(p + rec_bytes - 8, &sum, 8);
    p += rec_bytes;
  }
  if (::lseek(fd_, static_cast<off_t>(size_), SEEK_SET) < 0 || !write_all(fd_, batch.data(), batch.size()) ||
      ::fsync(fd_) != 0) {
    const std::runtime_error error = io_error("write", path_);
    // Leave no partial batch behind (the next open would cut it off anyway).
    if (::ftruncate(fd_, static_cast<off_t>(size_)) == 0) ::fsync(fd_);
    throw error;
  }
  size_ += batch.size();
}

void catch_int_and_term(void (*handler)(int), struct sigaction& before_int, struct sigaction& before_term) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);  // the other signal waits until the handler is done
  sigaddset(&sa.sa_mask, SIGINT);
  sigaddset(&sa.sa_mask, SIGTERM);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, nullptr, &before_int);
  ::sigaction(SIGTERM, nullptr, &before_term);
  if (before_int.sa_handler != SIG_IGN) ::sigaction(SIGINT, &sa, nullptr);
  if (before_term.sa_handler != SIG_IGN) ::sigaction(SIGTERM, &sa, nullptr);
}

StopOnSignal::StopOnSignal() {
  g_signal.store(0);
  catch_int_and_term(record_signal, g_before_int, g_before_term);
}

StopOnSignal::~StopOnSignal() {
  if (!finished_) finish();
}

int StopOnSignal::finish() {
  finished_ = true;
  ::sigaction(SIGINT, &g_before_int, nullptr);
  ::sigaction(SIGTERM, &g_before_term, nullptr);
  return g_signal.exchange(0);  // no later sweep may see this one's signal
}

int StopOnSignal::received() { return g_signal.load(); }

namespace {
std::string interrupted_by(int signal) {
  return std::string("interrupted by ") +
         (signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "a signal") + ": ";
}
}  // namespace

Interrupted::Interrupted(int signal, std::size_t done, std::size_t total, const std::string& checkpoint)
    : std::runtime_error(interrupted_by(signal) + std::to_string(done) + " of " + std::to_string(total) +
                         " points are saved in '" + checkpoint + "'"),
      signal_(signal),
      resumable_(true) {}

Interrupted::Interrupted(int signal, const std::string& what_happened)
    : std::runtime_error(interrupted_by(signal) + what_happened), signal_(signal), resumable_(false) {}

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Progress::Progress(std::size_t total, std::size_t already_done, bool enabled)
    : total_(total), start_done_(already_done), enabled_(enabled), terminal_(::isatty(2) != 0), t0_(wall_seconds()) {
  if (!terminal_) last_ = t0_;  // the first line after 30 s
}

void Progress::update(std::size_t done) {
  if (!enabled_) return;
  const double now = wall_seconds();
  if (terminal_ ? (done < total_ && now - last_ < 0.2) : (now - last_ < 30.0)) return;
  last_ = now;
  const double dt = now - t0_;
  const double rate = dt > 0 ? static_cast<double>(done - start_done_) / dt : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
  if (!terminal_) {
    std::fprintf(stderr, "orbmaint: %zu/%zu points, %.0f points/s, ETA %.0f s\n", done, total_, rate, eta);
    std::fflush(stderr);
    return;
  }
  const int width = 30;
  const int filled = total_ ? static_cast<int>(width * done / total_) : width;
  std::string bar(static_cast<std::size_t>(filled), '=');
  bar.resize(width, ' ');
  std::fprintf(stderr, "\r[%s] %zu/%zu points  %.0f points/s  ETA %.0f s ", bar.c_str(), done, total_, rate, eta);
  std::fflush(stderr);
}

void Progress::finish() {
  if (enabled_ && terminal_) std::fprintf(stderr, "\n");
}

void Progress::note(const std::string& line) {
  std::fprintf(stderr, "%s%s\n", enabled_ && terminal_ ? "\n" : "", line.c_str());
  std::fflush(stderr);
}

}  // namespace orbmaint::sweep
