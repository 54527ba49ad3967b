// src/sweep.cpp: checkpoint log and progress display (see sweep.hpp).
#include "sweep.hpp"

#include <unistd.h>

#include <chrono>
#include <cstring>
#include <stdexcept>

namespace orbmaint::sweep {

namespace {
constexpr char kMagic[8] = {'O', 'R', 'B', 'M', 'C', 'K', 'P', '1'};
struct Header {
  char magic[8];
  std::uint64_t fingerprint, n_points, width;
};
}  // namespace

std::uint64_t fingerprint(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

CheckpointLog::CheckpointLog(const std::string& path, std::uint64_t fp, std::uint64_t n_points, std::uint64_t width)
    : width_(width), path_(path) {
  std::FILE* existing = std::fopen(path.c_str(), "rb");
  if (existing) std::fclose(existing);
  f_ = std::fopen(path.c_str(), "ab");
  if (!f_) throw std::runtime_error("cannot write checkpoint '" + path + "'");
  if (!existing) {
    Header h{};
    std::memcpy(h.magic, kMagic, 8);
    h.fingerprint = fp;
    h.n_points = n_points;
    h.width = width;
    if (std::fwrite(&h, sizeof h, 1, f_) != 1) throw std::runtime_error("cannot write checkpoint '" + path + "'");
    sync();
  }
}

CheckpointLog::~CheckpointLog() {
  if (f_) std::fclose(f_);
}

std::vector<std::pair<std::uint64_t, std::vector<double>>> CheckpointLog::load(const std::string& path,
                                                                               std::uint64_t fp,
                                                                               std::uint64_t n_points,
                                                                               std::uint64_t width) {
  std::vector<std::pair<std::uint64_t, std::vector<double>>> out;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return out;
  Header h{};
  const bool header_ok = std::fread(&h, sizeof h, 1, f) == 1 && std::memcmp(h.magic, kMagic, 8) == 0;
  if (!header_ok || h.fingerprint != fp || h.n_points != n_points || h.width != width) {
    std::fclose(f);
    throw std::invalid_argument("checkpoint '" + path + "' belongs to a different configuration; "
                                "remove it or run with --force");
  }
  std::vector<double> rec(width);
  std::uint64_t index = 0;
  while (std::fread(&index, sizeof index, 1, f) == 1) {
    if (std::fread(rec.data(), sizeof(double), width, f) != width) break;  // torn last record
    if (index < n_points) out.emplace_back(index, rec);
  }
  std::fclose(f);
  return out;
}

void CheckpointLog::append(std::uint64_t index, const double* values) {
  if (std::fwrite(&index, sizeof index, 1, f_) != 1 || std::fwrite(values, sizeof(double), width_, f_) != width_)
    throw std::runtime_error("cannot write checkpoint '" + path_ + "'");
}

void CheckpointLog::sync() {
  if (std::fflush(f_) != 0) throw std::runtime_error("cannot write checkpoint '" + path_ + "'");
  ::fsync(::fileno(f_));
}

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

Progress::Progress(std::size_t total, std::size_t already_done, bool enabled)
    : total_(total), start_done_(already_done), enabled_(enabled && ::isatty(2)), t0_(wall_seconds()) {}

void Progress::update(std::size_t done) {
  if (!enabled_) return;
  const double now = wall_seconds();
  if (done < total_ && now - last_ < 0.2) return;
  last_ = now;
  const double dt = now - t0_;
  const double rate = dt > 0 ? static_cast<double>(done - start_done_) / dt : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
  const int width = 30;
  const int filled = total_ ? static_cast<int>(width * done / total_) : width;
  std::string bar(static_cast<std::size_t>(filled), '=');
  bar.resize(width, ' ');
  std::fprintf(stderr, "\r[%s] %zu/%zu points  %.0f points/s  ETA %.0f s ", bar.c_str(), done, total_, rate, eta);
  std::fflush(stderr);
}

void Progress::finish() {
  if (enabled_) std::fprintf(stderr, "\n");
}

}  // namespace orbmaint::sweep
