// Input files are read whole, so only regular files are read, and one larger than the memory
// available is refused with its size instead of ending in the OOM killer.

#include "lvbrt/base/file_bytes.h"

#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "lvbrt/base/host_memory.h"

namespace lvbrt {
namespace {

namespace fs = std::filesystem;

TEST(HostMemory, AvailableMemoryIsPositiveAndAtMostPhysical) {
  const auto physical = physical_memory_bytes();
  const auto available = available_memory_bytes();
  ASSERT_TRUE(physical && available);
  EXPECT_GT(*available, 0u);
  EXPECT_LE(*available, *physical);
  EXPECT_EQ(memory_text(3ull << 30), "3.0 GiB");
  EXPECT_EQ(memory_text(512ull << 20), "512.0 MiB");
}

TEST(FileBytes, DevicesFifosAndDirectoriesAreRefused) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("lvbrt_file_bytes_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "folder");
  ASSERT_EQ(::mkfifo((dir / "pipe").c_str(), 0600), 0);
  for (const fs::path& p : {fs::path("/dev/zero"), dir / "pipe", dir / "folder"}) {
    try {
      read_file_bytes(p);
      FAIL() << "read " << p;
    } catch (const InputError& e) {
      EXPECT_EQ(e.loc().file, p.string());
    }
  }
  fs::remove_all(dir);
}

#if !defined(__SANITIZE_ADDRESS__)
TEST(FileBytes, AFileLargerThanTheMemoryAvailableIsRefused) {
  // A sparse 3 GiB file read under a 2 GiB address-space limit (in a child process, so the
  // limit does not outlive the test): refused up front, not a failed 3 GiB allocation.
  const fs::path file = fs::path(::testing::TempDir()) / ("lvbrt_big_" + std::to_string(::getpid()) + ".ply");
  {
    const int fd = ::open(file.c_str(), O_CREAT | O_TRUNC | O_WRONLY, 0600);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::ftruncate(fd, off_t{3} << 30), 0);
    ::close(fd);
  }
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    rlimit limit{rlim_t{2} << 30, rlim_t{2} << 30};
    if (::setrlimit(RLIMIT_AS, &limit) != 0) ::_exit(3);
    try {
      read_file_bytes(file);
    } catch (const InputError& e) {
      ::_exit(std::string(e.what()).find("the file is 3.0 GiB, more than the") != std::string::npos ? 0 : 1);
    } catch (...) {
      ::_exit(2);  // e.g. std::bad_alloc: the size was not checked
    }
    ::_exit(4);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  fs::remove(file);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "1: other message, 2: other exception, 3: setrlimit, 4: read it";
}
#endif

}  // namespace
}  // namespace lvbrt
