#pragma once
// The byte stream of a checkpoint (apps/checkpoint.hpp, README "Checkpoint and resume"): every
// class whose state a run depends on lists its members once, in a template
//   template <class A> void state(A& a) { a.section("name"); a.key("x").io(x_); ... }
// that a Writer runs to save them and a Reader to load them, so that the two cannot disagree. Raw native bytes (the file's header records the byte order and the
// format version; a checkpoint is read by the binary that wrote it, on the same machine class).
// The Reader checks every size against the bytes left and every count against the one the
// reader expects, so that a truncated or foreign file is refused with the key it failed at,
// never read past its end. Header-only; every folder may include it (tests/layers).

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace archive {

// FNV-1a, 64 bit: the checksum of a checkpoint's payload and the hash of its scene. Not
// cryptographic: it detects corruption and mix-ups, not forgery.
inline std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = 14695981039346656037ull) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

// A read that does not fit: key names the member being read (e.g. "contact.pt_lower").
class Error : public std::runtime_error {
 public:
  Error(std::string key, std::string problem)
      : std::runtime_error(key + ": " + problem), key_(std::move(key)), problem_(std::move(problem)) {}
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string key_, problem_;
};

class Writer {
 public:
  // A section tag: the reader checks it, so that a member added on one side only is found at
  // the section it belongs to, not as garbage further on.
  void section(const char* name) { put_string(name); }
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>, "raw bytes only for trivially copyable types");
    const auto* p = reinterpret_cast<const char*>(&v);
    bytes_.append(p, sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>, "raw bytes only for trivially copyable types");
    put<std::uint64_t>(v.size());
    if (!v.empty()) bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));  // data() may be null
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_.append(s);
  }
  // The shared member list (see the top): io writes; key only names the member for a Reader.
  static constexpr bool reading = false;
  Writer& key(const char*) { return *this; }
  template <class T>
  Writer& io(T& v) {
    put(v);
    return *this;
  }
  template <class T>
  Writer& io(std::vector<T>& v, long long = -1) {
    put_vector(v);
    return *this;
  }
  Writer& io(std::string& s) {
    put_string(s);
    return *this;
  }
  Writer& io_doubles(double* p, int n) {
    for (int i = 0; i < n; ++i) put(p[i]);
    return *this;
  }
  // A member list's checks hold for the object's own values: failing while writing is a bug.
  [[noreturn]] void fail(const std::string& problem) const { throw std::logic_error("checkpoint write: " + problem); }

  const std::string& bytes() const { return bytes_; }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class Reader {
 public:
  Reader(const char* data, std::size_t size) : p_(data), end_(data + size) {}
  void section(const char* name) {
    key_ = name;
    member_.clear();
    std::string got;
    get_string(got);
    if (got != name) throw Error(key_, "section \"" + got.substr(0, 40) + "\" where \"" + name + "\" was expected");
  }
  // The member being read, for the messages (section.member).
  Reader& key(const char* member) {
    member_ = member;
    return *this;
  }
  template <class T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>, "raw bytes only for trivially copyable types");
    need(sizeof(T), "a value");
    std::memcpy(&v, p_, sizeof(T));
    p_ += sizeof(T);
  }
  template <class T>
  T get() {
    T v;
    get(v);
    return v;
  }
  // expected: the count the reader's own model implies (a mesh's nodes, a list it sized), or -1.
  template <class T>
  void get_vector(std::vector<T>& v, long long expected = -1) {
    static_assert(std::is_trivially_copyable_v<T>, "raw bytes only for trivially copyable types");
    const auto n = get<std::uint64_t>();
    if (expected >= 0 && n != static_cast<std::uint64_t>(expected))
      throw Error(where(), std::to_string(n) + " entries where this scene has " + std::to_string(expected));
    if (n > static_cast<std::uint64_t>(end_ - p_) / sizeof(T))
      throw Error(where(), std::to_string(n) + " entries of " + std::to_string(sizeof(T)) + " bytes, only " +
                               std::to_string(end_ - p_) + " bytes left (truncated or corrupt)");
    v.resize(n);
    if (n > 0) std::memcpy(static_cast<void*>(v.data()), p_, n * sizeof(T));  // never memcpy to a null data()
    p_ += n * sizeof(T);
  }
  void get_string(std::string& s) {
    const auto n = get<std::uint64_t>();
    if (n > static_cast<std::uint64_t>(end_ - p_))
      throw Error(where(), "a string of " + std::to_string(n) + " bytes, only " + std::to_string(end_ - p_) +
                               " bytes left (truncated or corrupt)");
    s.assign(p_, n);
    p_ += n;
  }
  std::string get_string() {
    std::string s;
    get_string(s);
    return s;
  }
  // The shared member list (see the top): io reads, each count checked (expected as in get_vector).
  static constexpr bool reading = true;
  template <class T>
  Reader& io(T& v) {
    get(v);
    return *this;
  }
  template <class T>
  Reader& io(std::vector<T>& v, long long expected = -1) {
    get_vector(v, expected);
    return *this;
  }
  Reader& io(std::string& s) {
    get_string(s);
    return *this;
  }
  Reader& io_doubles(double* p, int n) {
    for (int i = 0; i < n; ++i) get(p[i]);
    return *this;
  }

  bool at_end() const { return p_ == end_; }
  std::size_t left() const { return static_cast<std::size_t>(end_ - p_); }
  [[noreturn]] void fail(const std::string& problem) const { throw Error(where(), problem); }

 private:
  void need(std::size_t n, const char* what) const {
    if (static_cast<std::size_t>(end_ - p_) < n)
      throw Error(where(), std::string(what) + " of " + std::to_string(n) + " bytes, only " + std::to_string(end_ - p_) +
                               " bytes left (truncated or corrupt)");
  }
  std::string where() const { return member_.empty() ? key_ : key_ + "." + member_; }
  const char* p_;
  const char* end_;
  std::string key_ = "header", member_;
};

}  // namespace archive
