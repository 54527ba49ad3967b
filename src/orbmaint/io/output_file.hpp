// orbmaint/io/output_file.hpp: how every orbmaint command writes its output files.
//
// A command names its outputs before any computation, and each is checked then: a non-empty path
// whose directory exists and is writable, not a directory or device, not one of the command's
// input files (same inode) and not another of its outputs. Each is locked against a second
// orbmaint writing it (flock on PATH.lock, removed at the end), so two runs on one output cannot
// interleave. The contents, built in memory, go to PATH.tmp beside the output and are fsync'd;
// only when every temporary is complete are they renamed into place and their directories
// fsync'd, so the outputs of one command appear together or not at all, never partially written.
// Whatever fails, the temporaries are removed, and a SIGINT or SIGTERM that ends the process
// removes them and the locks before it does (a catalogue's sweep stops more gently: sweep.hpp).
#pragma once

#include <string>
#include <vector>

namespace orbmaint::io {

// The folder a path would be written in ("." for a bare name).
std::string directory_of(const std::string& path);

// Writes `bytes` to `path` (created or truncated) and fsyncs it; on failure removes it and throws
// std::runtime_error naming `path` and the reason.
void write_file_synced(const std::string& path, const std::string& bytes);

// fsync of a directory, so a rename or removal in it is on disk.
void sync_directory(const std::string& dir);

struct OutputPath {
  std::string param;  // the flag that named it, for messages ("out", "series")
  std::string path;
  std::vector<std::string> companions = {};  // other files kept beside it (e.g. PATH.checkpoint)
};

class OutputFiles {
 public:
  // Checks every output and takes its lock; leo::InvalidInput (exit status 2) naming the flag if a
  // path is unusable, is an input, repeats another output, or is locked by another process.
  OutputFiles(const std::vector<OutputPath>& outputs, const std::vector<std::string>& inputs);
  ~OutputFiles();  // removes uncommitted temporaries, releases and removes the locks
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  bool exists(std::size_t k) const;
  // leo::InvalidInput unless no output exists yet or `force` allows replacing them.
  void refuse_existing(bool force) const;
  // The contents of output k, written to its temporary and fsync'd.
  void write(std::size_t k, const std::string& bytes);
  // Output k written in place by the caller (a file too large to build in memory): the path of its
  // temporary, to create and fill; from here a failure removes it. Then sync_in_place(k), once it
  // is complete and closed.
  const std::string& begin_in_place(std::size_t k);
  void sync_in_place(std::size_t k);
  // Every output written: renames each temporary into place, then fsyncs the directories.
  void commit();

 private:
  struct Entry {
    OutputPath out;
    std::string tmp, lock;
    int lock_fd = -1;
    bool written = false;
  };
  std::vector<Entry> entries_;
  bool registered_ = false;  // its files are removed by a SIGINT/SIGTERM that ends the process
  void release() noexcept;
};

}  // namespace orbmaint::io
