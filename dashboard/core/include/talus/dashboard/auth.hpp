#pragma once
// Operator login for the dashboard: salted password hashes, failed-login rate limiting and
// session tokens. Pure: no sockets, no clocks (every call takes `now_ns`), fixed capacities.
//
// Hashes are libsodium's crypto_pwhash_str (Argon2id, a random 16-byte salt per hash, the
// cost parameters inside the string), stored in the users file (config/dashboard_users.yaml):
//   users:
//     - name: alice
//       hash: "$argon2id$v=19$m=65536,t=2,p=1$...$..."
// The E-STOP never goes through anything here.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace talus::dashboard::auth {

// Argon2id with libsodium's "interactive" limits (2 passes, 64 MiB): ~0.1 s per hash here.
std::string hash_password(const std::string& password);
// Constant-time check of `password` against a crypto_pwhash_str string. False for a malformed hash.
bool verify_password(const std::string& hash, const std::string& password);
// Operator names: 1..32 of [A-Za-z0-9._-] (they go into OperatorRequest.operator_id and logs).
bool valid_user_name(const std::string& name);

struct User {
  std::string name;
  std::string hash;
};

// The users file. load() errors are config::ConfigError with file:line:key.
class UserStore {
 public:
  static UserStore load(const std::string& file);  // a missing file is an empty store
  static UserStore parse(const std::string& yaml_text, const std::string& name);
  const User* find(const std::string& name) const;
  void set(const std::string& name, const std::string& hash);  // adds or replaces
  bool remove(const std::string& name);
  const std::vector<User>& users() const { return users_; }
  std::string to_yaml() const;
  // Writes to `file` atomically (temporary file + rename), mode 0600.
  void save(const std::string& file) const;

 private:
  std::vector<User> users_;
};

// Failed logins per key (an operator name, a client address). After `free_attempts` failures
// within `window_ns`, each further attempt must wait base * 2^(n - free_attempts), capped at
// `max_delay_ns`; a success clears the key. The table holds `capacity` keys: when full, the
// key whose last failure is oldest is forgotten.
class LoginLimiter {
 public:
  struct Params {
    uint32_t free_attempts = 3;
    int64_t window_ns = 300'000'000'000;  // failures older than this are forgotten
    int64_t base_delay_ns = 1'000'000'000;
    int64_t max_delay_ns = 60'000'000'000;
    std::size_t capacity = 1024;
  };
  explicit LoginLimiter(Params p);
  // 0 when an attempt for `key` is allowed now, else the nanoseconds to wait.
  int64_t wait_ns(const std::string& key, int64_t now_ns) const;
  void failure(const std::string& key, int64_t now_ns);
  void success(const std::string& key);
  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    std::string key;
    uint32_t failures = 0;
    int64_t last_failure_ns = 0;
    int64_t next_allowed_ns = 0;
  };
  Params p_;
  std::vector<Entry> entries_;
};

// Logged-in sessions: a random token (made by the caller) -> operator name. A session ends
// after `idle_ns` without use or `max_age_ns` after login. At most `capacity`: a new login
// then ends the least recently used session.
class SessionTable {
 public:
  SessionTable(std::size_t capacity, int64_t idle_ns, int64_t max_age_ns);
  void create(const std::string& token, const std::string& user, int64_t now_ns);
  // The operator of a live session (and marks it used), or nothing.
  std::optional<std::string> user_of(const std::string& token, int64_t now_ns);
  void remove(const std::string& token);
  std::size_t size() const { return sessions_.size(); }

 private:
  struct Session {
    std::string token, user;
    int64_t created_ns = 0, used_ns = 0;
  };
  void expire(int64_t now_ns);
  std::size_t capacity_;
  int64_t idle_ns_, max_age_ns_;
  std::vector<Session> sessions_;
};

// A new session token: 32 random bytes (libsodium randombytes_buf), hex.
std::string new_token();
// Constant-time string comparison.
bool equal_ct(const std::string& a, const std::string& b);

}  // namespace talus::dashboard::auth
