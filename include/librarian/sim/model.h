#pragma once
/// @file
/// A loaded MuJoCo model: read-only once built and shared by every mjData that runs it.

#include <mujoco/mujoco.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

namespace librarian::sim {

/// Owns an mjModel (MuJoCo's model/data split: many runs share one model).
class Model {
 public:
  /// Loads MJCF text named `main_file` from memory, with `files` (name -> contents) for
  /// includes, meshes and textures. Names are matched as MuJoCo's VFS does: path stripped,
  /// lowercased. @throws InputError with MuJoCo's message and `source_name`.
  static std::shared_ptr<const Model> from_xml(const std::string& main_file, const std::string& main_xml,
                                               const std::map<std::string, std::string>& files,
                                               const std::string& source_name);
  /// Loads an MJCF (or URDF) file from disk. @throws InputError naming the file.
  static std::shared_ptr<const Model> from_file(const std::filesystem::path& path);

  const mjModel* get() const { return model_.get(); }
  const mjModel& operator*() const { return *model_; }
  const mjModel* operator->() const { return model_.get(); }

  /// Id of the named object. @throws InputError when the model has no such object.
  int id(mjtObj type, const std::string& name) const;

 private:
  struct Deleter {
    void operator()(mjModel* m) const { mj_deleteModel(m); }
  };
  explicit Model(mjModel* model) : model_(model) {}
  std::unique_ptr<mjModel, Deleter> model_;
};

/// Owns an mjData for one run of a Model.
class Data {
 public:
  explicit Data(std::shared_ptr<const Model> model);
  mjData* get() { return data_.get(); }
  const mjData* get() const { return data_.get(); }
  mjData* operator->() { return data_.get(); }
  const mjData* operator->() const { return data_.get(); }
  const Model& model() const { return *model_; }

  /// Total of MuJoCo's warning counters (instability, contact overflow, ...) so far.
  int warning_count() const;

 private:
  struct Deleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };
  std::shared_ptr<const Model> model_;
  std::unique_ptr<mjData, Deleter> data_;
};

}  // namespace librarian::sim
