#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <QTemporaryDir>
#include <QtTest>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include "common/atomic_file.h"
#include "export/las.h"
#include "project/project.h"

using namespace umf;
namespace fs = std::filesystem;

namespace {

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Files in `folder` other than `keep`: temporaries a failed or killed write left behind.
std::vector<std::string> strays(const fs::path& folder, const std::set<std::string>& keep) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(folder))
    if (!keep.count(e.path().filename().string())) out.push_back(e.path().filename().string());
  return out;
}

// A project big enough that saving it takes a while (about 3 MB), named after its version.
project::Project bigProject(const std::string& version, int decisions) {
  project::Project p;
  p.name = version;
  p.sessions = {{"/data/flight-01", 1, true, 0, false, false, ""},
                {"/data/flight-02", 2, true, 0, false, false, ""}};
  for (int i = 0; i < decisions; ++i)
    p.loop_decisions.push_back({1, 2, 100.0 + i, 200.0 + i, project::LoopVerdict::Reject,
                                Eigen::Matrix4d::Identity(), "decision " + std::to_string(i)});
  return p;
}

// Runs `work` in a child whose files may not grow beyond `limit_bytes` (a nearly full disk:
// writes fail with EFBIG); returns the child's exit status.
template <class Work>
int inChildWithFileLimit(rlim_t limit_bytes, Work work) {
  const pid_t child = ::fork();
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);  // a failed write, not a signal
    const rlimit limit{limit_bytes, limit_bytes};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    ::_exit(work());
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

class TestAtomicFile : public QObject {
  Q_OBJECT
  QTemporaryDir tmp_;
  fs::path root() const { return fs::path(tmp_.path().toStdString()); }

 private Q_SLOTS:
  void commitReplacesAndKeepsPermissions() {
    const auto path = root() / "report.json";
    { std::ofstream(path) << "old"; }
    fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    QVERIFY(writeFileAtomically(path.string(), "new contents"));
    QCOMPARE(readAll(path), std::string("new contents"));
    QCOMPARE(fs::status(path).permissions(),
             fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
    QVERIFY(strays(root(), {"report.json"}).empty());
  }

  void abandonedFileLeavesNothing() {
    const auto path = (root() / "abandoned.las").string();
    {
      auto file = AtomicFile::create(path);
      QVERIFY(file);
      std::fputs("half a file", (*file)->stream());
      QVERIFY(fs::exists((*file)->temporaryPath()));
    }  // destroyed without commit: as after a cancelled or failed export
    QVERIFY(!fs::exists(path));
    QVERIFY(strays(root(), {"report.json"}).empty());
  }

  void fullDiskLeavesNoPartialLas() {
    const auto folder = root() / "full";
    fs::create_directories(folder);
    const auto path = (folder / "map.las").string();
    const int status = inChildWithFileLimit(64 * 1024, [&] {
      auto writer = exporter::LasWriter::open(path, exporter::LasOptions{});
      if (!writer) return 2;
      for (int i = 0; i < 100000; ++i) {
        exporter::LasPoint p;
        p.xyz = {i * 0.01, 0.0, 1.0};
        if (!(*writer)->write(p)) return 3;  // the buffered write may fail here ...
      }
      auto closed = (*writer)->close();  // ... or at the final flush
      if (closed) return 0;
      return closed.error().code == ErrorCode::WriteFailed ? 4 : 5;
    });
    QVERIFY2(status == 3 || status == 4, qPrintable(QString::number(status)));
    QVERIFY(!fs::exists(path));
    const auto left = strays(folder, {});
    QVERIFY2(left.empty(), left.empty() ? "" : left.front().c_str());
  }

  void fullDiskKeepsTheSavedProject() {
    const auto folder = root() / "project-full";
    fs::create_directories(folder);
    const auto path = (folder / "survey.umf.json").string();
    QVERIFY(project::saveProject(bigProject("old", 3), path));
    const std::string before = readAll(path);
    const int status = inChildWithFileLimit(16 * 1024, [&] {
      auto saved = project::saveProject(bigProject("new", 5000), path);
      return saved ? 0 : (saved.error().message.find("write failed") != std::string::npos ? 7 : 8);
    });
    QCOMPARE(status, 7);
    QCOMPARE(readAll(path), before);
    QVERIFY(strays(folder, {"survey.umf.json"}).empty());
  }

  // A real full file system: a 256 KB tmpfs (needs root / CAP_SYS_ADMIN, as on the CI machine;
  // elsewhere the RLIMIT_FSIZE cases above stand in for it).
  void tinyFileSystemGivesACleanError() {
    const auto mount_point = root() / "tmpfs";
    fs::create_directories(mount_point);
    if (::mount("tmpfs", mount_point.c_str(), "tmpfs", 0, "size=256k") != 0)
      QSKIP("cannot mount a tmpfs here (not root): the RLIMIT_FSIZE tests cover a full disk");
    struct Unmount {  // also when an assertion below fails
      std::string at;
      ~Unmount() { ::umount(at.c_str()); }
    } unmount{mount_point.string()};
    const auto path = (mount_point / "map.las").string();
    const auto project_path = (mount_point / "survey.umf.json").string();
    QVERIFY(project::saveProject(bigProject("old", 3), project_path));
    const std::string before = readAll(project_path);
    auto writer = exporter::LasWriter::open(path, exporter::LasOptions{});
    QVERIFY(writer);
    bool failed = false;
    for (int i = 0; i < 20000 && !failed; ++i) {
      exporter::LasPoint p;
      p.xyz = {i * 0.01, 0.0, 1.0};
      failed = !(*writer)->write(p);
    }
    auto closed = failed ? Expected<void>{} : (*writer)->close();
    writer->reset();
    QVERIFY(failed || !closed);
    QVERIFY(!fs::exists(path));
    auto saved = project::saveProject(bigProject("new", 5000), project_path);
    QVERIFY(!saved);
    QVERIFY2(saved.error().message.find("No space left on device") != std::string::npos,
             saved.error().message.c_str());
    QCOMPARE(readAll(project_path), before);
    QVERIFY(strays(mount_point, {"survey.umf.json"}).empty());
  }

  // kill -9 at a random moment while a child saves a large project over and over: the file on
  // disk is always one whole version, never a torn one.
  void killDuringSaveNeverCorrupts() {
    const auto folder = root() / "kill";
    fs::create_directories(folder);
    const auto path = (folder / "survey.umf.json").string();
    QVERIFY(project::saveProject(bigProject("a", 20000), path));
    const auto a = bigProject("a", 20000), b = bigProject("b", 15000);
    std::mt19937 random(7);
    int killed_while_writing = 0;
    for (int round = 0; round < 100; ++round) {
      const pid_t child = ::fork();
      if (child == 0)
        for (int k = 0;; ++k) (void)project::saveProject(k % 2 ? a : b, path);
      ::usleep(useconds_t(std::uniform_int_distribution<int>(5000, 150000)(random)));
      ::kill(child, SIGKILL);
      ::waitpid(child, nullptr, 0);
      auto loaded = project::loadProject(path);
      QVERIFY2(loaded, loaded ? "" : loaded.error().describe().c_str());
      QVERIFY(loaded->name == "a" || loaded->name == "b");
      QCOMPARE(loaded->loop_decisions.size(), size_t(loaded->name == "a" ? 20000 : 15000));
      // A killed save leaves its temporary behind (nothing can remove it), never in the way.
      for (const auto& stray : strays(folder, {"survey.umf.json"})) {
        ++killed_while_writing;
        fs::remove(folder / stray);
      }
    }
    qInfo("%d of 100 kills landed between creating the temporary and renaming it",
          killed_while_writing);
    // And deterministically: killed with half the new version written.
    const pid_t child = ::fork();
    if (child == 0) {
      auto file = AtomicFile::create(path);
      std::fputs("{\"name\": \"torn", (*file)->stream());
      std::fflush((*file)->stream());
      ::raise(SIGKILL);
    }
    ::waitpid(child, nullptr, 0);
    auto loaded = project::loadProject(path);
    QVERIFY2(loaded, loaded ? "" : loaded.error().describe().c_str());
    QVERIFY(loaded->name == "a" || loaded->name == "b");
    QCOMPARE(strays(folder, {"survey.umf.json"}).size(), size_t(1));
  }
};

QTEST_APPLESS_MAIN(TestAtomicFile)
#include "test_atomic_file.moc"
