#include "lvbrt/base/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <streambuf>
#include <system_error>
#include <vector>

namespace lvbrt {
namespace fs = std::filesystem;

OutputError::OutputError(std::string path, const std::string& reason)
    : std::runtime_error((path == OutputFile::kStdout ? std::string("cannot write to standard output")
                                                      : "cannot write '" + path + "'") +
                         ": " + reason),
      path_(std::move(path)),
      reason_(reason) {}

namespace {

// The mode a plain creat() would give: 0666 less the umask (read once; umask() can only be
// read by setting it).
mode_t default_file_mode() {
  static const mode_t mode = [] {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    return static_cast<mode_t>(0666 & ~mask);
  }();
  return mode;
}

std::string errno_text(int error) { return std::strerror(error); }

}  // namespace

/// The file descriptor, its buffer (a streambuf, so std::ostream writers can use it) and the
/// first error. Temporary files of live sinks are listed in the registry for the interrupt
/// handler.
class OutputFile::Sink : public std::streambuf {
 public:
  enum class Kind { kTemporary, kInPlace, kStdout };

  Kind kind = Kind::kTemporary;
  int fd = -1;
  std::string target;     ///< where the file ends up (symlinks resolved)
  std::string temporary;  ///< the temporary file (kTemporary only)
  std::string error;      ///< the first failure; empty while every write succeeded
  bool committed = false;

  Sink() : buffer_(std::size_t{1} << 16) { reset_buffer(); }

  // Writes what is buffered; false (and `error` set) on failure.
  bool drain() {
    const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    reset_buffer();
    return write_all(buffer_.data(), n);
  }

  bool write_all(const char* p, std::size_t n) {
    if (!error.empty()) return false;
    if (kind == Kind::kStdout) std::fflush(stdout);  // text printed before us comes first
    while (n > 0) {
      const ssize_t w = ::write(fd, p, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        error = errno_text(errno);
        return false;
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    return true;
  }

 protected:
  int_type overflow(int_type ch) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }

  std::streamsize xsputn(const char* s, std::streamsize n) override {
    const auto count = static_cast<std::size_t>(n);
    if (count <= static_cast<std::size_t>(epptr() - pptr())) {
      std::memcpy(pptr(), s, count);
      pbump(static_cast<int>(count));
      return n;
    }
    // Larger than the room left: drain, then write big blocks straight through.
    if (!drain()) return 0;
    if (count >= buffer_.size()) return write_all(s, count) ? n : 0;
    std::memcpy(pptr(), s, count);
    pbump(static_cast<int>(count));
    return n;
  }

  int sync() override { return drain() ? 0 : -1; }

 private:
  void reset_buffer() { setp(buffer_.data(), buffer_.data() + buffer_.size()); }
  std::vector<char> buffer_;
};

namespace {

// Temporary files of uncommitted outputs. The mutex also orders a commit's rename against
// the interrupt handler: a file is either renamed into place or removed, never both.
struct Registry {
  std::mutex mutex;
  std::vector<const std::string*> temporaries;
};

Registry& registry() {
  static Registry* r = new Registry;  // never destroyed: the handler may run during exit
  return *r;
}

void unregister(const std::string* temporary) {
  auto& list = registry().temporaries;
  list.erase(std::remove(list.begin(), list.end(), temporary), list.end());
}

// `.NAME.tmp-XXXXXX` in the target's folder (hidden; a short name if NAME is very long).
std::string temporary_template(const fs::path& target) {
  const std::string name = target.filename().string();
  const fs::path folder = target.parent_path();
  const std::string base = name.size() <= 200 ? "." + name + ".tmp-XXXXXX" : ".lvbrt.tmp-XXXXXX";
  return (folder.empty() ? fs::path(base) : folder / base).string();
}

}  // namespace

bool OutputFile::is_stdout() const { return sink_->kind == Sink::Kind::kStdout; }

OutputFile::OutputFile(const fs::path& path) : path_(path), sink_(std::make_unique<Sink>()) {
  Sink& s = *sink_;
  const std::string name = path.string();
  if (name == kStdout) {
    s.kind = Sink::Kind::kStdout;
    s.fd = STDOUT_FILENO;
  } else {
    if (name.empty()) throw OutputError(name, "empty file name");
    fs::path target = path;
    std::error_code ec;
    if (fs::is_symlink(path, ec)) {  // replace the file the link points to, not the link
      const fs::path resolved = fs::canonical(path, ec);
      if (!ec) target = resolved;
    }
    s.target = target.string();
    const fs::file_status status = fs::status(target, ec);
    const bool exists = !ec && fs::exists(status);
    if (exists && fs::is_directory(status)) throw OutputError(name, "is a directory");
    if (exists && !fs::is_regular_file(status)) {
      // A device or FIFO: written in place. O_NONBLOCK keeps a FIFO without a reader from
      // blocking here (ENXIO); writes then block as usual.
      s.kind = Sink::Kind::kInPlace;
      s.fd = ::open(s.target.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC | O_NONBLOCK);
      if (s.fd < 0) throw OutputError(name, errno == ENXIO ? "no process reads this FIFO" : errno_text(errno));
      ::fcntl(s.fd, F_SETFL, ::fcntl(s.fd, F_GETFL) & ~O_NONBLOCK);
    } else {
      const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
      const fs::file_status folder_status = fs::status(folder, ec);
      if (ec || !fs::exists(folder_status)) throw OutputError(name, "no such folder '" + folder.string() + "'");
      if (!fs::is_directory(folder_status)) throw OutputError(name, "'" + folder.string() + "' is not a folder");
      std::string temporary = temporary_template(target);
      {
        const std::lock_guard lock(registry().mutex);
        s.fd = ::mkostemp(temporary.data(), O_CLOEXEC);
        if (s.fd < 0) throw OutputError(name, errno_text(errno));
        s.temporary = std::move(temporary);
        registry().temporaries.push_back(&s.temporary);
      }
      // An existing file keeps its permissions; a new one gets what creat() would give it.
      struct stat old {};
      const mode_t mode = exists && ::stat(s.target.c_str(), &old) == 0 ? (old.st_mode & 07777) : default_file_mode();
      ::fchmod(s.fd, mode);
    }
  }
  stream_ = std::make_unique<std::ostream>(sink_.get());
}

OutputFile::~OutputFile() {
  Sink& s = *sink_;
  if (s.kind != Sink::Kind::kStdout && s.fd >= 0) ::close(s.fd);
  if (s.kind == Sink::Kind::kTemporary && !s.committed && !s.temporary.empty()) {
    const std::lock_guard lock(registry().mutex);
    ::unlink(s.temporary.c_str());
    unregister(&s.temporary);
  }
}

void OutputFile::write(std::string_view bytes) {
  if (static_cast<std::size_t>(sink_->sputn(bytes.data(), static_cast<std::streamsize>(bytes.size()))) != bytes.size() ||
      !sink_->error.empty())
    throw OutputError(path_.string(), sink_->error.empty() ? "write failed" : sink_->error);
}

void OutputFile::write(std::span<const std::uint8_t> bytes) {
  write(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

std::ostream& OutputFile::stream() { return *stream_; }

void OutputFile::commit() {
  Sink& s = *sink_;
  if (s.committed) throw std::logic_error("OutputFile::commit called twice");
  const auto fail = [&](const std::string& reason) {
    if (s.kind != Sink::Kind::kStdout && s.fd >= 0) ::close(s.fd);
    s.fd = -1;
    throw OutputError(path_.string(), reason);  // the destructor removes the temporary file
  };
  stream_->flush();
  if (!s.drain() || !*stream_) fail(s.error.empty() ? "write failed" : s.error);
  if (s.kind == Sink::Kind::kStdout) {
    s.committed = true;
    return;  // the CLI checks standard output's flush and close at exit
  }
  // fsync reports write errors the file system deferred (NFS, quotas); devices need none.
  if (s.kind == Sink::Kind::kTemporary && ::fsync(s.fd) != 0) fail(errno_text(errno));
  const int fd = s.fd;
  s.fd = -1;
  if (::close(fd) != 0) fail(errno_text(errno));
  if (s.kind == Sink::Kind::kTemporary) {
    const std::lock_guard lock(registry().mutex);
    if (::rename(s.temporary.c_str(), s.target.c_str()) != 0) {
      const int error = errno;
      ::unlink(s.temporary.c_str());
      unregister(&s.temporary);
      s.committed = true;  // nothing left to remove
      throw OutputError(path_.string(), errno_text(error));
    }
    unregister(&s.temporary);
  }
  s.committed = true;
}

void write_output_file(const fs::path& path, std::string_view bytes) {
  OutputFile out(path);
  out.write(bytes);
  out.commit();
}

void write_output_file(const fs::path& path, std::span<const std::uint8_t> bytes) {
  write_output_file(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

int abandon_all_outputs() {
  Registry& r = registry();
  r.mutex.lock();  // deliberately never unlocked: the process ends next
  int removed = 0;
  for (const std::string* temporary : r.temporaries) removed += ::unlink(temporary->c_str()) == 0 ? 1 : 0;
  r.temporaries.clear();
  return removed;
}

}  // namespace lvbrt
