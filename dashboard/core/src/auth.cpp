#include "talus/dashboard/auth.hpp"

#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>

#include "talus/config.hpp"

namespace talus::dashboard::auth {

namespace {
void init_sodium() {
  static const int rc = sodium_init();
  if (rc < 0) throw std::runtime_error("libsodium failed to initialise (sodium_init)");
}
}  // namespace

std::string hash_password(const std::string& password) {
  init_sodium();
  char out[crypto_pwhash_STRBYTES];
  if (crypto_pwhash_str(out, password.data(), password.size(), crypto_pwhash_OPSLIMIT_INTERACTIVE,
                        crypto_pwhash_MEMLIMIT_INTERACTIVE) != 0) {
    throw std::runtime_error("crypto_pwhash_str failed (out of memory?)");
  }
  return out;
}

bool verify_password(const std::string& hash, const std::string& password) {
  init_sodium();
  if (hash.empty() || hash.size() >= crypto_pwhash_STRBYTES) return false;
  char buf[crypto_pwhash_STRBYTES] = {};
  std::copy(hash.begin(), hash.end(), buf);
  return crypto_pwhash_str_verify(buf, password.data(), password.size()) == 0;
}

bool valid_user_name(const std::string& name) {
  if (name.empty() || name.size() > 32) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
           c == '-';
  });
}

UserStore UserStore::parse(const std::string& text, const std::string& name) {
  using config::ConfigNode;
  UserStore s;
  const ConfigNode root = ConfigNode::load_string(text, name);
  std::set<std::string> seen;
  if (root.has("users") && !root.yaml()["users"].IsNull()) {
    for (const auto& u : root.child_list("users")) {
      User user;
      user.name = u.required<std::string>("name");
      if (!valid_user_name(user.name))
        u.fail("name", "'" + user.name + "' is not a valid operator name (1-32 of A-Z a-z 0-9 . _ -)");
      if (!seen.insert(user.name).second) u.fail("name", "operator '" + user.name + "' is listed twice");
      user.hash = u.required<std::string>("hash");
      if (user.hash.rfind("$argon2", 0) != 0 || user.hash.size() >= crypto_pwhash_STRBYTES) {
        u.fail("hash", "not a crypto_pwhash_str (Argon2) hash: use talus-dashboard-user add " + user.name);
      }
      s.users_.push_back(user);
    }
  }
  root.finish();
  return s;
}

UserStore UserStore::load(const std::string& file) {
  std::ifstream in(file);
  if (!in) return {};
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) return {};
  using config::ConfigNode;
  return parse(text, file);
}

const User* UserStore::find(const std::string& name) const {
  for (const auto& u : users_) {
    if (u.name == name) return &u;
  }
  return nullptr;
}

void UserStore::set(const std::string& name, const std::string& hash) {
  for (auto& u : users_) {
    if (u.name == name) {
      u.hash = hash;
      return;
    }
  }
  users_.push_back({name, hash});
}

bool UserStore::remove(const std::string& name) {
  const auto n = users_.size();
  users_.erase(std::remove_if(users_.begin(), users_.end(), [&](const User& u) { return u.name == name; }),
               users_.end());
  return users_.size() != n;
}

std::string UserStore::to_yaml() const {
  std::string out =
      "# talus-dashboard operators: Argon2id hashes (libsodium crypto_pwhash_str, salt inside).\n"
      "# Managed with ./talus dashboard-user add|remove|list NAME; never put a password here.\n";
  if (users_.empty()) return out + "users: []\n";
  out += "users:\n";
  for (const auto& u : users_) out += "  - name: " + u.name + "\n    hash: \"" + u.hash + "\"\n";
  return out;
}

void UserStore::save(const std::string& file) const {
  const std::string tmp = file + ".tmp." + std::to_string(::getpid());
  {
    const mode_t old = ::umask(077);
    std::ofstream out(tmp, std::ios::trunc);
    ::umask(old);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << to_yaml();
    out.close();
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  ::chmod(tmp.c_str(), 0600);
  if (std::rename(tmp.c_str(), file.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot replace " + file);
  }
}

// ------------------------------------------------------------------ LoginLimiter

LoginLimiter::LoginLimiter(Params p) : p_(p) {
  if (p_.capacity == 0) throw std::invalid_argument("LoginLimiter: capacity must be > 0");
  entries_.reserve(p_.capacity);
}

int64_t LoginLimiter::wait_ns(const std::string& key, int64_t now_ns) const {
  for (const auto& e : entries_) {
    if (e.key != key) continue;
    if (now_ns - e.last_failure_ns > p_.window_ns) return 0;
    return e.next_allowed_ns > now_ns ? e.next_allowed_ns - now_ns : 0;
  }
  return 0;
}

void LoginLimiter::failure(const std::string& key, int64_t now_ns) {
  Entry* e = nullptr;
  for (auto& x : entries_) {
    if (x.key == key) e = &x;
  }
  if (!e) {
    if (entries_.size() == p_.capacity) {
      auto oldest = std::min_element(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
        return a.last_failure_ns < b.last_failure_ns;
      });
      *oldest = Entry{};
      e = &*oldest;
    } else {
      entries_.push_back({});
      e = &entries_.back();
    }
    e->key = key;
  } else if (now_ns - e->last_failure_ns > p_.window_ns) {
    e->failures = 0;
  }
  ++e->failures;
  e->last_failure_ns = now_ns;
  if (e->failures >= p_.free_attempts) {
    const uint32_t shift = std::min<uint32_t>(e->failures - p_.free_attempts, 30);
    const int64_t delay = std::min<int64_t>(p_.max_delay_ns, p_.base_delay_ns << shift);
    e->next_allowed_ns = now_ns + (delay > 0 ? delay : p_.max_delay_ns);
  } else {
    e->next_allowed_ns = now_ns;
  }
}

void LoginLimiter::success(const std::string& key) {
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.key == key; }),
                 entries_.end());
}

// ------------------------------------------------------------------ SessionTable

SessionTable::SessionTable(std::size_t capacity, int64_t idle_ns, int64_t max_age_ns)
    : capacity_(capacity), idle_ns_(idle_ns), max_age_ns_(max_age_ns) {
  if (capacity == 0) throw std::invalid_argument("SessionTable: capacity must be > 0");
  sessions_.reserve(capacity);
}

void SessionTable::expire(int64_t now_ns) {
  sessions_.erase(std::remove_if(sessions_.begin(), sessions_.end(),
                                 [&](const Session& s) {
                                   return now_ns - s.used_ns > idle_ns_ || now_ns - s.created_ns > max_age_ns_;
                                 }),
                  sessions_.end());
}

void SessionTable::create(const std::string& token, const std::string& user, int64_t now_ns) {
  expire(now_ns);
  if (sessions_.size() == capacity_) {
    auto lru = std::min_element(sessions_.begin(), sessions_.end(),
                                [](const Session& a, const Session& b) { return a.used_ns < b.used_ns; });
    sessions_.erase(lru);
  }
  sessions_.push_back({token, user, now_ns, now_ns});
}

std::optional<std::string> SessionTable::user_of(const std::string& token, int64_t now_ns) {
  expire(now_ns);
  if (token.empty()) return std::nullopt;
  for (auto& s : sessions_) {
    if (equal_ct(s.token, token)) {
      s.used_ns = now_ns;
      return s.user;
    }
  }
  return std::nullopt;
}

void SessionTable::remove(const std::string& token) {
  sessions_.erase(
      std::remove_if(sessions_.begin(), sessions_.end(), [&](const Session& s) { return equal_ct(s.token, token); }),
      sessions_.end());
}

std::string new_token() {
  init_sodium();
  unsigned char b[32];
  randombytes_buf(b, sizeof b);
  char hex[sizeof b * 2 + 1];
  sodium_bin2hex(hex, sizeof hex, b, sizeof b);
  return hex;
}

bool equal_ct(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d |= static_cast<unsigned char>(a[i] ^ b[i]);
  return d == 0;
}

}  // namespace talus::dashboard::auth
