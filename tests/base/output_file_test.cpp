// Outputs are written to a temporary file beside the target and renamed only when complete:
// a failed or abandoned output leaves no file behind and an existing target untouched.

#include "lvbrt/base/output_file.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace lvbrt {
namespace {

namespace fs = std::filesystem;

// A fresh, empty folder per test.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("lvbrt_output_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string contents(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(OutputFile, WritesBesideTheTargetAndRenamesOnCommit) {
  const fs::path dir = scratch("commit");
  const fs::path target = dir / "image.png";
  {
    OutputFile out(target);
    out.write(std::string_view("hello "));
    out.stream() << "world";
    EXPECT_FALSE(fs::exists(target)) << "nothing at the target before the commit";
    const std::vector<std::string> names = names_in(dir);
    ASSERT_EQ(names.size(), 1u);
    EXPECT_EQ(names[0].rfind(".image.png.tmp-", 0), 0u) << names[0];
    out.commit();
  }
  EXPECT_EQ(contents(target), "hello world");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"image.png"});
}

TEST(OutputFile, AnUncommittedOutputLeavesTheOldFileAndNoTemporary) {
  const fs::path dir = scratch("abandon");
  const fs::path target = dir / "stats.json";
  std::ofstream(target) << "old";
  {
    OutputFile out(target);
    out.write(std::string_view("new and incomplete"));
  }
  EXPECT_EQ(contents(target), "old");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"stats.json"});
}

TEST(OutputFile, MissingFoldersAreRefusedNotCreated) {
  const fs::path dir = scratch("missing");
  const fs::path target = dir / "no" / "such" / "out.png";
  try {
    OutputFile out(target);
    FAIL() << "created " << target;
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), target.string());
    EXPECT_EQ(std::string(e.what()), "cannot write '" + target.string() + "': no such folder '" + (dir / "no" / "such").string() + "'");
  }
  EXPECT_FALSE(fs::exists(dir / "no"));
}

TEST(OutputFile, ADirectoryInTheWayIsRefused) {
  const fs::path dir = scratch("directory");
  fs::create_directory(dir / "out.png");
  EXPECT_THROW(OutputFile(dir / "out.png"), OutputError);
  std::ofstream(dir / "file") << "x";
  EXPECT_THROW(OutputFile(dir / "file" / "out.png"), OutputError);  // a file where a folder should be
}

TEST(OutputFile, AReadOnlyFolderIsRefusedUpFront) {
  const fs::path dir = scratch("readonly");
  const fs::perms read_only = fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                              fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec;
  fs::permissions(dir, read_only);
  if (::geteuid() != 0) {
    EXPECT_THROW(OutputFile(dir / "out.png"), OutputError);
  } else {
    // Root writes into read-only folders: the check runs as "nobody" in a child process.
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      if (::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(3);
      try {
        OutputFile out(dir / "out.png");
        ::_exit(1);
      } catch (const OutputError&) {
        ::_exit(0);
      } catch (...) {
        ::_exit(2);
      }
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0) << "1: the output was created; 3: could not become nobody";
  }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::permissions(dir, fs::perms::owner_all);
}

TEST(OutputFile, AFullDeviceFailsTheCommitWithItsReason) {
  OutputFile out("/dev/full");  // not a regular file: written in place
  out.write(std::string_view("data"));
  try {
    out.commit();
    FAIL() << "wrote to /dev/full";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.reason(), "No space left on device");
  }
}

TEST(OutputFile, AWriteBeyondTheFileSizeLimitFailsAndLeavesNothing) {
  // RLIMIT_FSIZE stands in for a full disk: the write fails (EFBIG) part way through.
  const fs::path dir = scratch("fsize");
  const fs::path target = dir / "big.bin";
  std::ofstream(target) << "old";
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = saved;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  bool failed = false;
  try {
    OutputFile out(target);
    out.write(std::string(1 << 20, 'x'));
    out.commit();
  } catch (const OutputError& e) {
    failed = true;
    EXPECT_EQ(e.path(), target.string());
    EXPECT_EQ(e.reason(), "File too large");
  }
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
  EXPECT_TRUE(failed);
  EXPECT_EQ(contents(target), "old");
  EXPECT_EQ(names_in(dir), std::vector<std::string>{"big.bin"});
}

TEST(OutputFile, PermissionsFollowTheUmaskOrTheReplacedFile) {
  const fs::path dir = scratch("mode");
  const mode_t mask = ::umask(022);
  write_output_file(dir / "new.txt", std::string_view("a"));
  std::ofstream(dir / "old.txt") << "b";
  ::chmod((dir / "old.txt").c_str(), 0640);
  write_output_file(dir / "old.txt", std::string_view("c"));
  ::umask(mask);
  struct stat st {};
  ASSERT_EQ(::stat((dir / "new.txt").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
  ASSERT_EQ(::stat((dir / "old.txt").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);
  EXPECT_EQ(contents(dir / "old.txt"), "c");
}

TEST(OutputFile, ASymlinkKeepsPointingAtTheReplacedFile) {
  const fs::path dir = scratch("symlink");
  fs::create_directory(dir / "real");
  std::ofstream(dir / "real" / "a.png") << "old";
  fs::create_symlink(dir / "real" / "a.png", dir / "link.png");
  write_output_file(dir / "link.png", std::string_view("new"));
  EXPECT_TRUE(fs::is_symlink(dir / "link.png"));
  EXPECT_EQ(contents(dir / "real" / "a.png"), "new");
}

TEST(OutputFile, DashMeansStandardOutput) {
  OutputFile out(std::string(OutputFile::kStdout));
  EXPECT_TRUE(out.is_stdout());
  EXPECT_FALSE(OutputFile(scratch("dash") / "-x").is_stdout());
}

TEST(OutputFile, AbandoningRemovesEveryTemporaryFile) {
  const fs::path dir = scratch("interrupt");
  OutputFile a(dir / "a.png"), b(dir / "b.json");
  ASSERT_EQ(names_in(dir).size(), 2u);
  // abandon_all_outputs() keeps the registry locked for good, so it runs in a child process.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(abandon_all_outputs() == 2 ? 0 : 1);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(names_in(dir).empty());
}

}  // namespace
}  // namespace lvbrt
