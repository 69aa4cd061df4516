// SPDX-License-Identifier: MIT
#pragma once

// The bytes of a checkpoint, written and read back in one fixed order: numbers as the machine
// holds them (little-endian IEEE-754, checked at compile time), so that a value comes back bit
// for bit. Only types without padding go in whole (numbers, Vec3, arrays of them); a struct
// with padding is written field by field, so that equal states give equal bytes.

#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "stirdem/core/vec3.hpp"

namespace stirdem {

static_assert(std::endian::native == std::endian::little, "checkpoints are little-endian");

// What goes in whole: numbers (not bool), Vec3 and arrays of them, which have no padding.
template <class T>
struct IsPacked : std::bool_constant<std::is_arithmetic_v<T> && !std::is_same_v<T, bool>> {};
template <>
struct IsPacked<Vec3> : std::true_type {};
template <class T, std::size_t N>
struct IsPacked<std::array<T, N>> : IsPacked<T> {};
template <class T>
concept Packed = IsPacked<T>::value;
static_assert(sizeof(Vec3) == 3 * sizeof(double));

class ByteWriter {
 public:
  template <Packed T>
  void put(const T& v) {
    bytes_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void put(bool v) { bytes_.push_back(v ? '\1' : '\0'); }
  template <Packed T>
  void put_vector(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    bytes_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_string(std::string_view s) {
    put(static_cast<std::uint64_t>(s.size()));
    bytes_.append(s);
  }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

// Reads what a ByteWriter wrote; std::runtime_error ("<what>: ...") when the bytes end early or
// a length is more than the bytes left.
class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::string what) : in_(bytes), what_(std::move(what)) {}
  template <Packed T>
  void get(T& v) {
    take(&v, sizeof(T));
  }
  void get(bool& v) {
    char c = 0;
    take(&c, 1);
    v = c != 0;
  }
  template <class T>
  T get() {
    T v{};
    get(v);
    return v;
  }
  template <Packed T>
  void get_vector(std::vector<T>& v) {
    const std::uint64_t n = length(sizeof(T));
    v.resize(n);
    take(v.data(), n * sizeof(T));
  }
  std::string get_string() {
    const std::uint64_t n = length(1);
    std::string s(in_.substr(at_, n));
    at_ += n;
    return s;
  }
  // A count of items of `item_bytes` each, that the bytes left can hold.
  std::uint64_t length(std::size_t item_bytes) {
    const auto n = get<std::uint64_t>();
    if (item_bytes > 0 && n > (in_.size() - at_) / item_bytes) fail("a length past the end");
    return n;
  }
  std::string_view all() const { return in_; }
  std::size_t& offset() { return at_; }
  bool at_end() const { return at_ == in_.size(); }
  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error(what_ + ": " + why);
  }

 private:
  void take(void* to, std::size_t n) {
    if (n > in_.size() - at_) fail("the bytes end early");
    if (n == 0) return;  // (an empty vector's data() may be null, which memcpy may not take)
    std::memcpy(to, in_.data() + at_, n);
    at_ += n;
  }
  std::string_view in_;
  std::string what_;
  std::size_t at_ = 0;
};

// One list of fields for both directions. A state's `fields(self, f)` calls f(field) for each
// field in order, and f is a FieldPut (which writes them) or a FieldGet (which reads them back
// into the same fields): a field added to the list is saved and loaded alike. A field is a
// packed value, a bool, a vector of packed values, or a value with save(ByteWriter&) and
// load(ByteReader&). `f.check(ok, why)` fails a load whose bytes do not fit (`ok()` false);
// `f.either(self, put, get)` runs put(out, self) or get(in, self) for what the two directions
// do differently (generic lambdas: the other is never instantiated).
struct FieldPut {
  ByteWriter& out;
  template <class T>
  void operator()(const T& v) const {
    if constexpr (requires { v.save(out); })
      v.save(out);
    else if constexpr (requires { out.put_vector(v); })
      out.put_vector(v);
    else
      out.put(v);
  }
  template <class Ok>
  void check(Ok&&, const char*) const {}
  template <class Self, class Put, class Get>
  void either(Self& self, Put&& put, Get&&) const {
    put(out, self);
  }
};
struct FieldGet {
  ByteReader& in;
  template <class T>
  void operator()(T& v) const {
    if constexpr (requires { v.load(in); })
      v.load(in);
    else if constexpr (requires { in.get_vector(v); })
      in.get_vector(v);
    else
      in.get(v);
  }
  template <class Ok>
  void check(Ok&& ok, const char* why) const {
    if (!ok()) in.fail(why);
  }
  template <class Self, class Put, class Get>
  void either(Self& self, Put&&, Get&& get) const {
    get(in, self);
  }
};

}  // namespace stirdem
