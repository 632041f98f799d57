#include "librarian/sim/model.h"

#include <array>
#include <cstring>

#include "librarian/common/error.h"

namespace librarian::sim {
namespace {

struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};

// the VFS is about 2 MB, so it lives on the heap
std::unique_ptr<mjVFS, VfsDeleter> make_vfs() {
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  return vfs;
}

void add_file(mjVFS& vfs, const std::string& name, const std::string& contents, const std::string& source_name) {
  const int status = mj_makeEmptyFileVFS(&vfs, name.c_str(), static_cast<int>(contents.size()));
  if (status != 0) {
    throw InputError(source_name + ": cannot add '" + name + "' to MuJoCo's VFS (" +
                     (status == 1 ? "VFS full" : "duplicate name") + ")");
  }
  const int index = mj_findFileVFS(&vfs, name.c_str());
  std::memcpy(vfs.filedata[index], contents.data(), contents.size());
}

}  // namespace

std::shared_ptr<const Model> Model::from_xml(const std::string& main_file, const std::string& main_xml,
                                             const std::map<std::string, std::string>& files,
                                             const std::string& source_name) {
  auto vfs = make_vfs();
  add_file(*vfs, main_file, main_xml, source_name);
  for (const auto& [name, contents] : files) add_file(*vfs, name, contents, source_name);
  std::array<char, 1024> error{};
  mjModel* model = mj_loadXML(main_file.c_str(), vfs.get(), error.data(), static_cast<int>(error.size()));
  if (model == nullptr) throw InputError(source_name + ": MuJoCo cannot load the model: " + error.data());
  return std::shared_ptr<const Model>(new Model(model));
}

std::shared_ptr<const Model> Model::from_file(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw InputError(path.string() + ": no such model file");
  std::array<char, 1024> error{};
  mjModel* model = mj_loadXML(path.c_str(), nullptr, error.data(), static_cast<int>(error.size()));
  if (model == nullptr) throw InputError(path.string() + ": MuJoCo cannot load the model: " + error.data());
  return std::shared_ptr<const Model>(new Model(model));
}

int Model::id(mjtObj type, const std::string& name) const {
  const int found = mj_name2id(model_.get(), type, name.c_str());
  if (found < 0) {
    throw InputError("MuJoCo model has no " + std::string(mju_type2Str(type)) + " named '" + name + "'");
  }
  return found;
}

Data::Data(std::shared_ptr<const Model> model) : model_(std::move(model)), data_(mj_makeData(model_->get())) {
  if (!data_) throw RuntimeError("MuJoCo could not allocate mjData");
}

int Data::warning_count() const {
  int total = 0;
  for (int i = 0; i < mjNWARNING; ++i) total += data_->warning[i].number;
  return total;
}

}  // namespace librarian::sim
