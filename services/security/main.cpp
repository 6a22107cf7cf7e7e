// talus-security: the lab's PKI for DDS Security (docs/security.md).
//   talus-security init DIR   identity CA, permissions CA, one key + certificate per process
//                             identity, governance and per-identity permissions (generated from
//                             the topic list and the rig's devices in talus.yaml), signed
//   talus-security check [DIR]  what is missing, expiring, not verifying, or too readable
// CA keys stay in DIR/ca/ (mode 0700): copy DIR without ca/ to the rig's machines.
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

#include "documents.hpp"
#include "openssl.hpp"
#include "talus/process.hpp"
#include "talus/security_policy.hpp"

using namespace talus;
using namespace talus::security;
namespace fs = std::filesystem;

namespace {

struct InitOptions {
  std::string dir;
  double days = 365;      // identity certificates and permissions
  double ca_days = 3650;  // the two CAs
  bool new_ca = false;
  std::vector<std::string> extra;  // NAME=ROLE
};

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void make_key(const fs::path& key) {
  openssl_or_throw("key " + key.string(),
                   {"genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256", "-out", key.string()});
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write);
}

void make_ca(const fs::path& key, const fs::path& cert, const std::string& cn, double days) {
  if (!fs::exists(key)) make_key(key);
  openssl_or_throw("CA " + cert.string(),
                   {"req", "-x509", "-new", "-sha256", "-key", key.string(), "-subj", "/O=Talus Lab/CN=" + cn, "-days",
                    std::to_string(static_cast<int>(days)), "-out", cert.string()});
}

bool verifies(const fs::path& ca, const fs::path& cert) {
  return openssl({"verify", "-CAfile", ca.string(), cert.string()}).rc == 0;
}

void sign(const fs::path& xml, const fs::path& p7s, const fs::path& ca, const fs::path& ca_key) {
  openssl_or_throw("signing " + xml.string(), {"smime", "-sign", "-text", "-in", xml.string(), "-out", p7s.string(),
                                               "-signer", ca.string(), "-inkey", ca_key.string()});
}

std::vector<Grant> with_extras(std::vector<Grant> gs, const std::vector<std::string>& extra) {
  for (const auto& e : extra) {
    const auto eq = e.find('=');
    const std::string name = e.substr(0, eq), role = eq == std::string::npos ? "" : e.substr(eq + 1);
    if (!std::regex_match(name, std::regex("[a-z0-9][a-z0-9-]*")))
      throw config::ConfigError("--add " + e + ": NAME must be [a-z0-9-]+");
    const Grant* base = nullptr;
    for (const auto& g : gs) base = g.identity == role ? &g : base;
    if (!base)
      throw config::ConfigError("--add " + e +
                                ": ROLE must be an identity of this rig (e.g. operator, dashboard, recorder)");
    Grant g = *base;
    g.identity = name;
    gs.push_back(g);
  }
  return gs;
}

int init(const SystemConfig& sys, const InitOptions& o) {
  ::umask(077);  // keys are never readable by others, not even for a moment
  const fs::path dir = fs::absolute(o.dir), ca = dir / "ca";
  if (o.new_ca && fs::exists(dir)) {
    // Revocation without CRLs (Fast DDS 2.9 has none): new CAs invalidate every old identity.
    for (const auto& e : fs::directory_iterator(dir)) fs::remove_all(e.path());
  }
  fs::create_directories(ca);
  fs::permissions(dir, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                           fs::perms::others_exec);
  const Files common = files_of(dir.string(), "_");
  const fs::path id_ca_key = ca / "identity_ca_key.pem", perm_ca_key = ca / "permissions_ca_key.pem";
  if (!fs::exists(common.identity_ca)) make_ca(id_ca_key, common.identity_ca, "Talus Identity CA", o.ca_days);
  if (!fs::exists(common.permissions_ca))
    make_ca(perm_ca_key, common.permissions_ca, "Talus Permissions CA", o.ca_days);
  if (!fs::exists(id_ca_key) || !fs::exists(perm_ca_key)) {
    throw std::runtime_error(ca.string() +
                             " lacks the CA keys (this is a rig machine's copy?): run init where the lab's CA lives");
  }
  std::vector<topics::TopicInfo> topics;
  {
    std::vector<msg::DeviceId> ids;
    for (const auto& d : sys.devices) ids.push_back(d.id);
    topics = topics::all(ids);
  }
  write_file(dir / "governance.xml", governance_xml(topics));
  sign(dir / "governance.xml", common.governance, common.permissions_ca, perm_ca_key);
  const std::string not_before = utc_stamp(-1.0 / 24), not_after = utc_stamp(o.days);
  for (const auto& g : with_extras(grants(sys.devices), o.extra)) {
    const Files f = files_of(dir.string(), g.identity);
    fs::create_directories(fs::path(f.certificate).parent_path());
    if (!fs::exists(f.private_key)) make_key(f.private_key);
    if (!fs::exists(f.certificate) || !verifies(common.identity_ca, f.certificate)) {
      const fs::path csr = fs::path(f.certificate).parent_path() / "cert.csr";
      openssl_or_throw("request " + g.identity, {"req", "-new", "-sha256", "-key", f.private_key, "-subj",
                                                 subj_arg_of(g.identity), "-out", csr.string()});
      openssl_or_throw("certificate " + g.identity,
                       {"x509", "-req", "-sha256", "-in", csr.string(), "-CA", common.identity_ca, "-CAkey",
                        id_ca_key.string(), "-CAserial", (ca / "identity_ca.srl").string(), "-CAcreateserial", "-days",
                        std::to_string(static_cast<int>(o.days)), "-out", f.certificate});
      fs::remove(csr);
    }
    const fs::path xml = fs::path(f.permissions).replace_extension(".xml");
    write_file(xml, permissions_xml(g, not_before, not_after));
    sign(xml, f.permissions, common.permissions_ca, perm_ca_key);
    std::cout << "identity " << g.identity << ": publishes " << g.publish.size() << ", subscribes "
              << g.subscribe.size() << " topics; " << fs::path(f.certificate).parent_path().string() << "/\n";
  }
  // Public parts readable (a service user may run the processes); keys stay 0600.
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const bool is_key = e.path().filename().string().find("key") != std::string::npos || e.path().parent_path() == ca;
    if (e.is_directory()) {
      if (e.path() != ca) fs::permissions(e.path(), fs::perms(0755));
    } else {
      fs::permissions(e.path(), is_key ? fs::perms(0600) : fs::perms(0644));
    }
  }
  std::cout << "DDS security files in " << dir.string() << " (permissions valid until " << not_after << " UTC)\n"
            << "The CA keys are in " << ca.string()
            << "/: keep them on this machine; copy the rest to each rig machine.\n"
            << "Switch it on: security.enabled: true in talus.yaml (dir: " << dir.string()
            << ") or security: true in a launch manifest.\n";
  return 0;
}

// ------------------------------------------------------------------ check

struct Report {
  int problems = 0;
  void ok(const std::string& s) { std::cout << "ok       " << s << "\n"; }
  void bad(const std::string& tag, const std::string& s) {
    ++problems;
    std::cout << tag << std::string(tag.size() < 9 ? 9 - tag.size() : 1, ' ') << s << "\n";
  }
};

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

void check_cert(Report& r, const std::string& what, const std::string& file, double warn_days) {
  const auto end = openssl({"x509", "-in", file, "-noout", "-enddate"});
  if (end.rc != 0) return r.bad("BAD", what + " " + file + ": not a certificate");
  const std::string until = trim(end.output.substr(end.output.find('=') + 1));
  if (openssl({"x509", "-in", file, "-noout", "-checkend", "0"}).rc != 0)
    return r.bad("EXPIRED", what + " " + file + " (" + until + ")");
  if (openssl({"x509", "-in", file, "-noout", "-checkend", std::to_string(static_cast<long>(warn_days * 86400))}).rc !=
      0) {
    return r.bad("EXPIRING", what + " " + file + " on " + until);
  }
  r.ok(what + " valid until " + until);
}

bool exists_or_report(Report& r, const std::string& what, const std::string& file) {
  if (fs::exists(file)) return true;
  r.bad("MISSING", what + " " + file);
  return false;
}

int check(const SystemConfig& sys, const std::string& dir_arg, double warn_days) {
  const std::string dir = dir_arg.empty() ? sys.security.dir : fs::absolute(dir_arg).string();
  std::cout << "checking " << dir << " (warning " << warn_days << " days before expiry)\n";
  Report r;
  const Files c = files_of(dir, "_");
  const bool id_ca = exists_or_report(r, "identity CA", c.identity_ca);
  const bool perm_ca = exists_or_report(r, "permissions CA", c.permissions_ca);
  if (id_ca) check_cert(r, "identity CA", c.identity_ca, warn_days);
  if (perm_ca) check_cert(r, "permissions CA", c.permissions_ca, warn_days);
  if (exists_or_report(r, "governance", c.governance) && perm_ca) {
    if (openssl({"smime", "-verify", "-in", c.governance, "-CAfile", c.permissions_ca, "-out", "/dev/null"}).rc == 0) {
      r.ok("governance signature verifies");
    } else {
      r.bad("BAD", "governance " + c.governance + ": signature does not verify against " + c.permissions_ca);
    }
  }
  const std::regex not_after("<not_after>([^<]*)</not_after>");
  const std::string soon = utc_stamp(warn_days), now = utc_stamp(0);
  for (const auto& g : grants(sys.devices)) {
    const Files f = files_of(dir, g.identity);
    const std::string who = g.identity + ": ";
    if (exists_or_report(r, who + "certificate", f.certificate)) {
      check_cert(r, who + "certificate", f.certificate, warn_days);
      if (id_ca && !verifies(c.identity_ca, f.certificate))
        r.bad("BAD", who + "certificate not signed by " + c.identity_ca);
    }
    if (exists_or_report(r, who + "private key", f.private_key)) {
      struct stat st {};
      ::stat(f.private_key.c_str(), &st);
      if ((st.st_mode & 077) != 0)
        r.bad("MODE", who + "private key " + f.private_key + " is readable by group or others (chmod 600)");
      // Compared by public key only: the key itself is never printed.
      if (fs::exists(f.certificate) && openssl({"pkey", "-in", f.private_key, "-pubout"}).output !=
                                           openssl({"x509", "-in", f.certificate, "-noout", "-pubkey"}).output) {
        r.bad("BAD", who + "private key does not belong to its certificate");
      }
    }
    if (exists_or_report(r, who + "permissions", f.permissions) && perm_ca) {
      if (openssl({"smime", "-verify", "-in", f.permissions, "-CAfile", c.permissions_ca, "-out", "/dev/null"}).rc !=
          0) {
        r.bad("BAD", who + "permissions " + f.permissions + ": signature does not verify");
      } else {
        std::smatch m;
        const std::string text = read_text(f.permissions);
        if (!std::regex_search(text, m, not_after)) {
          r.bad("BAD", who + "permissions without a validity");
        } else if (m[1].str() < now) {
          r.bad("EXPIRED", who + "permissions since " + m[1].str() + " UTC");
        } else if (m[1].str() < soon) {
          r.bad("EXPIRING", who + "permissions on " + m[1].str() + " UTC");
        } else {
          r.ok(who + "permissions signed, valid until " + m[1].str() + " UTC");
        }
      }
    }
  }
  if (fs::exists(fs::path(dir) / "ca"))
    std::cout << "note     " << dir << "/ca/ holds the CA keys: a rig machine's copy must not\n";
  std::cout << (r.problems ? std::to_string(r.problems) + " problem(s)" : std::string("all good")) << "\n";
  return r.problems ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"talus-security: DDS Security files for the lab (docs/security.md)"};
  CommonOptions common;
  add_common_options(app, common);
  app.require_subcommand(1);
  InitOptions io;
  auto* init_cmd =
      app.add_subcommand("init", "create the CAs, per-process identities, governance and permissions in DIR");
  init_cmd->add_option("DIR", io.dir, "folder to write (created)")->required();
  init_cmd->add_option("--days", io.days, "validity of certificates and permissions (default 365)")
      ->check(CLI::Range(1.0, 3650.0));
  init_cmd->add_option("--ca-days", io.ca_days, "validity of the two CAs (default 3650)")
      ->check(CLI::Range(1.0, 36500.0));
  init_cmd->add_flag("--new-ca", io.new_ca,
                     "remove everything in DIR first and start new CAs (revokes every old identity)");
  init_cmd->add_option("--add", io.extra,
                       "an extra identity NAME=ROLE with ROLE's permissions (e.g. operator-lab2=operator)");
  std::string check_dir;
  double warn_days = 30;
  auto* check_cmd = app.add_subcommand("check", "say what is missing, expiring, not verifying or too readable");
  check_cmd->add_option("DIR", check_dir, "folder (default: security.dir of talus.yaml)");
  check_cmd->add_option("--warn-days", warn_days, "report what expires within this many days (default 30)");
  return run_cli("talus-security", app, argc, argv, [&]() -> int {
    const SystemConfig sys = load_system(common, "talus-security");
    if (*init_cmd) return init(sys, io);
    return check(sys, check_dir, warn_days);
  });
}
