#pragma once
// Where a writer's bytes go. FileSink turns every failure into an IoError that names the
// path and the system's reason (ENOSPC, EACCES, ...), so a full disk is never silent.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace talus::mcap {

class IoError : public std::runtime_error {
 public:
  IoError(const std::string& message, int err) : std::runtime_error(message), errno_(err) {}
  int error_number() const { return errno_; }

 private:
  int errno_;
};

// "No space left on device (ENOSPC)"
std::string describe_errno(int err);

class Sink {
 public:
  virtual ~Sink() = default;
  virtual void write(const uint8_t* data, std::size_t size) = 0;
  virtual void sync() {}
  virtual void close() {}
  virtual std::string name() const = 0;
};

class FileSink : public Sink {
 public:
  // Creates `path`. An existing regular file is refused unless `overwrite` (recordings are
  // research data: never clobber one by accident); devices and pipes are opened as they are.
  FileSink(const std::string& path, bool overwrite = false);
  ~FileSink() override;
  void write(const uint8_t* data, std::size_t size) override;
  void sync() override;
  void close() override;
  std::string name() const override { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

class MemorySink : public Sink {
 public:
  explicit MemorySink(std::vector<uint8_t>& out) : out_(out) {}
  void write(const uint8_t* data, std::size_t size) override { out_.insert(out_.end(), data, data + size); }
  std::string name() const override { return "<memory>"; }

 private:
  std::vector<uint8_t>& out_;
};

}  // namespace talus::mcap
