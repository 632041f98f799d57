#include "librarian/app/scene_command.h"

#include <chrono>
#include <iostream>
#include <memory>

#include <unistd.h>

#include "librarian/app/cli.h"
#include "librarian/common/atomic_file.h"
#include "librarian/common/embedded_resources.h"
#include "librarian/common/error.h"
#include "librarian/evaluation/fetch_referee.h"
#include "librarian/evaluation/grasp_referee.h"
#include "librarian/scene/manifest.h"

namespace librarian::app {

namespace {

// the library's database beside the scene's files, unless one is there: made under another
// name and renamed, so that a failure leaves no half-made database to be kept next time
void write_database(const std::filesystem::path& path, const library::LibraryDescription& description,
                    const scene::GeneratedLibrary& generated, SceneReport& report) {
  report.database = path;
  report.database_kept = std::filesystem::exists(path);
  if (report.database_kept) return;
  const std::filesystem::path making = path.string() + ".making-" + std::to_string(::getpid());
  std::filesystem::remove(making);
  try {
    evaluation::create_library_database(making, description, generated);
  } catch (...) {
    std::filesystem::remove(making);
    throw;
  }
  std::filesystem::rename(making, path);
}

}  // namespace

SceneReport generate_scene(const std::filesystem::path& scene_file, std::uint64_t seed,
                           const std::filesystem::path& out) {
  const auto start = std::chrono::steady_clock::now();
  const scene::SceneDescription scene =
      scene::load_scene_or_default(scene_file.empty() ? std::nullopt : std::optional(scene_file));
  std::error_code error;
  if (std::filesystem::exists(out, error) && !std::filesystem::is_directory(out, error)) {
    throw InputError(out.string() + ": --out names a file; it must be a folder");
  }
  const scene::World world = scene::build_world(scene, seed);
  SceneReport report;
  report.mjcf = out / "scene.xml";
  report.manifest = out / "manifest.json";
  report.books = world.library.books.size();
  report.atlas_pages = world.files.size();
  std::vector<std::pair<std::filesystem::path, std::string>> files = {
      {report.mjcf, world.mjcf},
      {out / scene::kRobotModelFile, std::string(resources::robot_mjcf())},
      {report.manifest, scene::manifest_json(scene, world, seed).dump(1) + "\n"},
      {out / "catalog.tsv", tasks::catalog_file_text(evaluation::library_catalog(world.library))}};
  for (const auto& [name, bytes] : world.files) files.emplace_back(out / name, bytes);
  write_files_atomically(files);
  if (scene.library) write_database(out / "library.sqlite", *scene.library, world.library, report);
  report.generation_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::function<int()> add_scene_command(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto seed = std::make_shared<int>(1);
  auto out = std::make_shared<std::string>();
  CLI::App* command = app.add_subcommand(
      "scene",
      "Generate a scene from a seed: DIR/scene.xml (loads in MuJoCo's own tools, e.g. mujoco-simulate), its\n"
      "label atlases and robot model, DIR/manifest.json with the ground truth of every book, and\n"
      "DIR/catalog.tsv, the library's catalog as a robot on other drivers reads it (grasp --catalog). For a\n"
      "scene with a library, DIR/library.sqlite too: its database as the library's records have it (fetch\n"
      "--database), unless that file exists (the robot's memory: it is kept).");
  command->add_option("--scene", *file, "Scene YAML file (default: the built-in default scene)");
  command->add_option("--seed", *seed, "Seed of the procedural books; the same seed gives the same files")
      ->check(CLI::NonNegativeNumber);
  command->add_option("--out", *out, "Output folder (created if missing)")->required();
  return [file, seed, out]() -> int {
    const SceneReport report = generate_scene(*file, static_cast<std::uint64_t>(*seed), *out);
    std::cout << nlohmann::json{{"mjcf", report.mjcf.string()},
                                {"manifest", report.manifest.string()},
                                {"books", report.books},
                                {"atlas_pages", report.atlas_pages},
                                {"database", report.database.string()},
                                {"database_kept", report.database_kept},
                                {"generation_s", report.generation_seconds}}
                     .dump()
              << std::endl;
    return kSuccess;
  };
}

}  // namespace librarian::app
