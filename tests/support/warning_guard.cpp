#include "support/warning_guard.h"

#include <spdlog/sinks/base_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <mutex>

namespace librarian::testing {
namespace {

// test-process state: the hooks MuJoCo and spdlog offer are process-wide
struct GuardState {
  std::vector<std::string> warnings;
  int allowed = 0;
  std::vector<std::string> unexpected;
};
GuardState& state() {
  static GuardState s;
  return s;
}

class RecordingSink : public spdlog::sinks::base_sink<std::mutex> {
 protected:
  void sink_it_(const spdlog::details::log_msg& message) override {
    if (message.level >= spdlog::level::warn) {
      record_warning(std::string("log: ") + std::string(message.payload.data(), message.payload.size()));
    }
  }
  void flush_() override {}
};

}  // namespace

void record_warning(const std::string& message) {
  state().warnings.push_back(message);
  if (state().allowed == 0) state().unexpected.push_back(message);
}

const std::vector<std::string>& warnings_seen() { return state().warnings; }

AllowWarnings::AllowWarnings() { ++state().allowed; }
AllowWarnings::~AllowWarnings() { --state().allowed; }

void WarningGuard::OnTestStart(const ::testing::TestInfo&) {
  state().warnings.clear();
  state().unexpected.clear();
}

void WarningGuard::OnTestEnd(const ::testing::TestInfo&) {
  for (const std::string& w : state().unexpected) ADD_FAILURE() << "unexpected warning: " << w;
  state().unexpected.clear();
}

void install_warning_guard() {
  auto logger = std::make_shared<spdlog::logger>(
      "test", spdlog::sinks_init_list{std::make_shared<spdlog::sinks::stderr_color_sink_mt>(),
                                      std::make_shared<RecordingSink>()});
  logger->set_level(spdlog::level::info);
  spdlog::set_default_logger(logger);
  ::testing::UnitTest::GetInstance()->listeners().Append(new WarningGuard);
}

}  // namespace librarian::testing

#include <unistd.h>

#include <fstream>
#include <sstream>

#include "support/paths.h"

namespace librarian::testing {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TempDir::TempDir(const std::string& tag) {
  path_ = std::filesystem::temp_directory_path() / ("librarian_" + tag + "_" + std::to_string(::getpid()) + "_" +
                                                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

}  // namespace librarian::testing
