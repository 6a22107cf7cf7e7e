// talus-deploy: systemd units from a deployment manifest (config/deploy/*.yaml), one folder
// per host, so a lab machine runs its part of Talus from boot with the standard service
// manager. Install on a host: copy DIR/<host>/* to /etc/systemd/system/, then
// systemctl daemon-reload && systemctl enable --now talus-<host>.target (docs/deployment.md).
#include <filesystem>
#include <fstream>
#include <iostream>

#include "deploy_manifest.hpp"
#include "deploy_systemd.hpp"
#include "talus/process.hpp"

using namespace talus;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  CLI::App app{"talus-deploy: systemd units per host from a deployment manifest"};
  CommonOptions common;
  add_common_options(app, common);
  std::string manifest, out_dir, bin_dir, trials_dir = "/var/lib/talus/trials", user;
  app.add_option("manifest", manifest, "deployment manifest: a file, or a name in config/deploy/")->required();
  app.add_option("--systemd", out_dir, "write the units here, one folder per host")->required();
  app.add_option("--bin-dir", bin_dir, "where talus-* are installed (default: next to talus-deploy)");
  app.add_option("--trials-dir", trials_dir, "recordings go to <this>/<manifest name> (default /var/lib/talus/trials)");
  app.add_option("--user", user, "User= of every unit (default: none, root)");
  return run_cli("talus-deploy", app, argc, argv, [&]() -> int {
    const std::string config_dir = fs::absolute(common.config_dir.empty() ? default_config_dir() : common.config_dir);
    std::string file = manifest;
    if (!fs::is_regular_file(file)) file = config_dir + "/deploy/" + manifest + ".yaml";
    if (!fs::is_regular_file(file)) throw config::ConfigError(manifest + ": no such manifest (nor " + file + ")");
    const deploy::DeployManifest m = deploy::load_deploy_manifest(file, config_dir);
    deploy::SystemdOptions o;
    o.bin_dir =
        bin_dir.empty() ? fs::canonical("/proc/self/exe").parent_path().string() : fs::absolute(bin_dir).string();
    o.config_dir = config_dir;
    o.trials_dir = trials_dir;
    o.user = user;
    for (const auto& [host, units] : deploy::systemd_units(m, o)) {
      const fs::path dir = fs::path(out_dir) / host;
      fs::create_directories(dir);
      for (const auto& u : units) {
        std::ofstream(dir / u.file) << u.text;
        std::cout << (dir / u.file).string() << "\n";
      }
    }
    std::cerr << "talus-deploy: on each host copy <dir>/<host>/* to /etc/systemd/system/, then\n"
                 "  systemctl daemon-reload && systemctl enable --now talus-<host>.target\n";
    return 0;
  });
}
