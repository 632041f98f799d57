// the GOCR backend: Debian ships GOCR as a program only, so each line is written as a PGM
// into a private temporary folder and read by one `gocr` run

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "librarian/common/error.h"
#include "ocr_backends.h"

extern char** environ;

namespace librarian::vision::detail {
namespace {

std::filesystem::path find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string folders = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= folders.size()) {
    const std::size_t end = std::min(folders.find(':', start), folders.size());
    const std::filesystem::path candidate = std::filesystem::path(folders.substr(start, end - start)) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return {};
}

// a folder of our own under $TMPDIR, removed with everything in it
class PrivateFolder {
 public:
  PrivateFolder() {
    std::string pattern = (std::filesystem::temp_directory_path() / "librarian-gocr-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      throw RuntimeError("cannot create a temporary folder for GOCR: " + std::string(std::strerror(errno)));
    }
    path_ = pattern;
  }
  ~PrivateFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  PrivateFolder(const PrivateFolder&) = delete;
  PrivateFolder& operator=(const PrivateFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

class GocrEngine final : public OcrEngine {
 public:
  GocrEngine() : program_(find_program("gocr")) {
    if (program_.empty()) throw RuntimeError("the GOCR program 'gocr' is not on PATH; install the Debian package gocr");
  }

  std::string name() const override { return "gocr"; }

  LineReading read_line(const cv::Mat& line, std::string_view allowed) override {
    LineReading reading;
    if (line.empty() || line.type() != CV_8UC1) return reading;
    const std::filesystem::path image = folder_.path() / "line.pgm";
    const std::filesystem::path text = folder_.path() / "line.txt";
    write_pgm(image, line);
    // -C filters the characters; -u '_' marks the unreadable ones; -a is the certainty
    // below which a character counts as unreadable. gocr 0.52 ignores the options after
    // -f and takes the input file last, hence this order and no -f.
    std::string filter(allowed);
    const std::vector<std::string> args = {program_.string(), "-C", filter,        "-u", "_", "-a", "80", "-o",
                                           text.string(),     "-i", image.string()};
    std::error_code ignored;
    std::filesystem::remove(text, ignored);  // never the previous line's text
    if (!run(args)) return reading;
    std::ifstream in(text);
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (char c : all) {
      if (c == '\n' || c == '\r') c = ' ';
      if (c == ' ' && (reading.text.empty() || reading.text.back() == ' ')) continue;
      reading.text += c;
    }
    while (!reading.text.empty() && reading.text.back() == ' ') reading.text.pop_back();
    int unreadable = 0;
    for (char c : reading.text) {
      unreadable += c == '_' ? 1 : 0;
      reading.character_confidence.push_back(c == '_' ? 0.0 : 1.0);
    }
    // GOCR gives no confidence of its own: the share of characters it could read
    reading.confidence = reading.text.empty() ? 0.0 : 1.0 - static_cast<double>(unreadable) / reading.text.size();
    return reading;
  }

 private:
  static void write_pgm(const std::filesystem::path& path, const cv::Mat& image) {
    std::ofstream out(path, std::ios::binary);
    out << "P5\n" << image.cols << ' ' << image.rows << "\n255\n";
    for (int r = 0; r < image.rows; ++r) out.write(reinterpret_cast<const char*>(image.ptr(r)), image.cols);
    if (!out) throw RuntimeError("cannot write " + path.string() + " for GOCR");
  }

  static bool run(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    // gocr's own messages would mix with ours: its stderr goes to /dev/null
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) return false;
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0) {
      if (errno != EINTR) return false;
    }
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }

  std::filesystem::path program_;
  PrivateFolder folder_;
};

}  // namespace

std::unique_ptr<OcrEngine> make_gocr_engine() { return std::make_unique<GocrEngine>(); }

}  // namespace librarian::vision::detail
