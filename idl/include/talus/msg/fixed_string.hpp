#pragma once
// A bounded IDL string (string<N>) without allocation: the type of such members in the
// contract types, with the interface of Fast DDS's fixed_string that fastddsgen uses for them
// (c_str(), to_string(), size(), comparisons, truncating assignment), but no DDS.
#include <cstddef>
#include <cstring>
#include <string>

namespace talus::msg {

template <std::size_t N>
class FixedString {
 public:
  static constexpr std::size_t max_size = N;

  FixedString() noexcept = default;
  FixedString(const char* s) noexcept { set(s, s ? std::strlen(s) : 0); }  // NOLINT: implicit, as Fast DDS's
  FixedString(const std::string& s) noexcept { set(s.data(), s.size()); }  // NOLINT
  FixedString(const char* s, std::size_t n) noexcept { set(s, n); }

  // Longer text is cut at N characters.
  FixedString& operator=(const char* s) noexcept { return set(s, s ? std::strlen(s) : 0); }
  FixedString& operator=(const std::string& s) noexcept { return set(s.data(), s.size()); }
  template <std::size_t M>
  FixedString& operator=(const FixedString<M>& s) noexcept {
    return set(s.c_str(), s.size());
  }
  FixedString& assign(const char* s, std::size_t n) noexcept { return set(s, n); }

  const char* c_str() const noexcept { return data_; }
  std::string to_string() const { return std::string(data_, size_); }
  operator const char*() const noexcept { return data_; }  // NOLINT: as Fast DDS's
  std::size_t size() const noexcept { return size_; }

  int compare(const char* s) const noexcept { return std::strncmp(data_, s, N); }
  int compare(const std::string& s) const noexcept { return compare(s.c_str()); }
  template <std::size_t M>
  int compare(const FixedString<M>& s) const noexcept {
    return compare(s.c_str());
  }
  bool operator==(const char* s) const noexcept { return compare(s) == 0; }
  bool operator==(const std::string& s) const noexcept { return compare(s) == 0; }
  template <std::size_t M>
  bool operator==(const FixedString<M>& s) const noexcept {
    return compare(s) == 0;
  }
  bool operator!=(const char* s) const noexcept { return compare(s) != 0; }
  bool operator!=(const std::string& s) const noexcept { return compare(s) != 0; }
  template <std::size_t M>
  bool operator!=(const FixedString<M>& s) const noexcept {
    return compare(s) != 0;
  }

 private:
  FixedString& set(const char* s, std::size_t n) noexcept {
    const char* end = s ? static_cast<const char*>(std::memchr(s, '\0', n)) : nullptr;
    size_ = !s ? 0 : end ? static_cast<std::size_t>(end - s) : n;
    if (size_ > N) size_ = N;
    if (size_) std::memcpy(data_, s, size_);
    data_[size_] = '\0';
    return *this;
  }

  char data_[N + 1] = {};
  std::size_t size_ = 0;
};

}  // namespace talus::msg
