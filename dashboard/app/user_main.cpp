// talus-dashboard-user: manages the dashboard's operators (config/dashboard_users.yaml).
//   talus-dashboard-user add NAME [--password-stdin]   asks twice on the terminal, or reads one line
//   talus-dashboard-user remove NAME
//   talus-dashboard-user list
// Only Argon2id hashes (libsodium crypto_pwhash_str, a random salt each) are written.
#include <termios.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>

#include "talus/dashboard/auth.hpp"
#include "talus/dashboard/dashboard_config.hpp"
#include "talus/process.hpp"

using namespace talus;
using namespace talus::dashboard;
namespace fs = std::filesystem;

namespace {

std::string read_secret(const std::string& prompt) {
  std::cerr << prompt << std::flush;
  termios old{};
  const bool tty = isatty(STDIN_FILENO) && tcgetattr(STDIN_FILENO, &old) == 0;
  if (tty) {
    termios quiet = old;
    quiet.c_lflag &= ~static_cast<tcflag_t>(ECHO);
    tcsetattr(STDIN_FILENO, TCSANOW, &quiet);
  }
  std::string s;
  std::getline(std::cin, s);
  if (tty) {
    tcsetattr(STDIN_FILENO, TCSANOW, &old);
    std::cerr << "\n";
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"talus-dashboard-user: add, remove or list the dashboard's operators (salted Argon2id hashes)"};
  CommonOptions common;
  add_common_options(app, common);
  std::string config_file, users_file, name;
  bool password_stdin = false;
  app.add_option("--config", config_file, "dashboard configuration (default: <config-dir>/dashboard.yaml)");
  app.add_option("--users-file", users_file, "users file (default: dashboard.users_file of the configuration)");
  auto* add = app.add_subcommand("add", "add an operator or set a new password");
  add->add_option("name", name, "operator name (1-32 of A-Z a-z 0-9 . _ -)")->required();
  add->add_flag("--password-stdin", password_stdin,
                "read the password as one line from standard input (scripts, tests)");
  auto* remove = app.add_subcommand("remove", "remove an operator");
  remove->add_option("name", name, "operator name")->required();
  app.add_subcommand("list", "list the operators");
  app.require_subcommand(1);
  return run_cli("talus-dashboard-user", app, argc, argv, [&]() -> int {
    if (users_file.empty()) {
      const std::string cfg_path = config_path(common, config_file, "dashboard.yaml");
      const DashboardConfig cfg = load_dashboard_config(cfg_path);
      users_file = fs::path(cfg.users_file).is_absolute()
                       ? cfg.users_file
                       : (fs::path(cfg_path).parent_path() / cfg.users_file).string();
    }
    auto store = auth::UserStore::load(users_file);
    if (app.got_subcommand("list")) {
      for (const auto& u : store.users()) std::cout << u.name << "\n";
      return 0;
    }
    if (!auth::valid_user_name(name)) {
      throw config::ConfigError("'" + name + "' is not a valid operator name (1-32 of A-Z a-z 0-9 . _ -)");
    }
    if (app.got_subcommand("remove")) {
      if (!store.remove(name)) {
        std::cerr << "talus-dashboard-user: no operator '" << name << "' in " << users_file << "\n";
        return 1;
      }
      store.save(users_file);
      std::cout << "removed " << name << " from " << users_file << "\n";
      return 0;
    }
    std::string pw;
    if (password_stdin) {
      std::getline(std::cin, pw);
    } else {
      pw = read_secret("password for " + name + ": ");
      if (read_secret("again: ") != pw) {
        std::cerr << "talus-dashboard-user: the passwords differ; nothing changed\n";
        return 1;
      }
    }
    if (pw.size() < 8) {
      std::cerr << "talus-dashboard-user: a password needs at least 8 characters; nothing changed\n";
      return 1;
    }
    const bool existed = store.find(name) != nullptr;
    store.set(name, auth::hash_password(pw));
    store.save(users_file);
    std::cout << (existed ? "new password for " : "added ") << name << " in " << users_file
              << " (a running dashboard reads it at the next login)\n";
    return 0;
  });
}
