// scenegen: writes the meshes, scene.yaml and keyframes.yaml of the shipped scenes.
//   scenegen SCENES_DIR [--only die-set|pendulum|bridge]
// regenerates SCENES_DIR/die-set, SCENES_DIR/pendulum and SCENES_DIR/bridge (normally the
// repository's scenes/).

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

#include "tools/base/error.h"
#include "tools/scenegen/shipped_scenes.h"

int main(int argc, char** argv) {
  CLI::App app{"scenegen: regenerates the shipped scenes (meshes, scene.yaml, keyframes.yaml)"};
  std::string scenes_dir;
  std::string only;
  app.add_option("SCENES_DIR", scenes_dir, "Folder holding the scene folders (scenes/)")
      ->required();
  app.add_option("--only", only, "Regenerate one scene only")
      ->check(CLI::IsMember({"die-set", "pendulum", "bridge"}));
  CLI11_PARSE(app, argc, argv);
  try {
    for (const auto& design : {asmv::scenegen::MakeDieSet(), asmv::scenegen::MakePendulum(),
                               asmv::scenegen::MakeBridge()}) {
      if (!only.empty() && only != design.name) continue;
      const std::string folder = (std::filesystem::path(scenes_dir) / design.name).string();
      asmv::scenegen::WriteSceneFolder(design, folder);
      std::cout << "wrote " << folder << " (" << design.parts.size() << " parts)\n";
    }
  } catch (const asmv::Error& e) {
    std::cerr << "scenegen: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
