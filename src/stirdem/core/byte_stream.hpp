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
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "stirdem/core/error.hpp"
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

// One list of fields for both directions. A state's walk (`fields(self, io)`) calls io for each
// of its fields in order, and io is a FieldPut, which writes them, or a FieldGet, which reads
// them back into the same fields: a field added to the walk is saved and loaded alike.
//   io(field, ...)          numbers, bools, strings, vectors of numbers, and values with a
//                           save(ByteWriter&) and a load(ByteReader&) of their own
//   io.passed(s)            written; read past (the caller reads it, before the state)
//   io.same(s, why)         written; read back, it must be the same (else InputError(why))
//   io.check(ok, why)       nothing written; read back, refused ("<what>: why") unless ok
//   io.property(get, set)   get()'s value written; read back, handed to set
//   io.part(p[, make])      a part with save and load of its own, held by p (a pointer, an
//                           optional): make(p) makes it before it is read
//   io.maybe(p, make)       an optional part: whether it is there, then the part
//   io.each(v, least, f)    a vector's size, then f(element) for each (least: the fewest bytes
//                           an element takes, against a length past the end)
//   io.either(x, put, get)  put(out, x) or get(in, x): what the two directions do their own way
//                           (generic lambdas: the one not taken is never instantiated)
static_assert(sizeof(std::size_t) == sizeof(std::uint64_t), "counts are written as 8 bytes");

class FieldPut {
 public:
  explicit FieldPut(ByteWriter& w) : w_(w) {}
  template <class... T>
  void operator()(const T&... v) {
    (put(v), ...);
  }
  void passed(const std::string& s) { w_.put_string(s); }
  void same(const std::string& s, const char*) { w_.put_string(s); }
  void check(bool, const char*) {}
  template <class Get, class Set>
  void property(Get&& get, Set&&) {
    put(get());
  }
  template <class P>
  void part(P& p) {
    p->save(w_);
  }
  template <class P, class Make>
  void part(P& p, Make&&) {
    p->save(w_);
  }
  template <class T, class Make>
  void maybe(std::optional<T>& p, Make&&) {
    put(p.has_value());
    if (p) p->save(w_);
  }
  template <class T, class F>
  void each(std::vector<T>& v, std::size_t, F&& f) {
    put(static_cast<std::uint64_t>(v.size()));
    for (T& x : v) f(x);
  }
  template <class X, class Put, class Get>
  void either(X& x, Put&& put_x, Get&&) {
    put_x(w_, x);
  }

 private:
  template <Packed T>
  void put(const T& v) {
    w_.put(v);
  }
  void put(bool v) { w_.put(v); }
  void put(const std::string& s) { w_.put_string(s); }
  template <Packed T>
  void put(const std::vector<T>& v) {
    w_.put_vector(v);
  }
  template <class T>
  requires requires(const T& v, ByteWriter& w) { v.save(w); }
  void put(const T& v) { v.save(w_); }
  ByteWriter& w_;
};

class FieldGet {
 public:
  explicit FieldGet(ByteReader& r) : r_(r) {}
  template <class... T>
  void operator()(T&... v) {
    (get(v), ...);
  }
  void passed(const std::string&) { r_.get_string(); }
  void same(const std::string& s, const char* why) {
    if (r_.get_string() != s) throw InputError(why);
  }
  void check(bool ok, const char* why) {
    if (!ok) r_.fail(why);
  }
  template <class Get, class Set>
  void property(Get&&, Set&& set) {
    std::remove_cvref_t<std::invoke_result_t<Get&>> v{};
    get(v);
    set(v);
  }
  template <class P>
  void part(P& p) {
    p->load(r_);
  }
  template <class P, class Make>
  void part(P& p, Make&& make) {
    make(p);
    p->load(r_);
  }
  template <class T, class Make>
  void maybe(std::optional<T>& p, Make&& make) {
    if (r_.get<bool>()) part(p, make);
  }
  template <class T, class F>
  void each(std::vector<T>& v, std::size_t least_bytes, F&& f) {
    v.resize(r_.length(least_bytes));
    for (T& x : v) f(x);
  }
  template <class X, class Put, class Get>
  void either(X& x, Put&&, Get&& get_x) {
    get_x(r_, x);
  }

 private:
  template <Packed T>
  void get(T& v) {
    r_.get(v);
  }
  void get(bool& v) { r_.get(v); }
  void get(std::string& s) { s = r_.get_string(); }
  template <Packed T>
  void get(std::vector<T>& v) {
    r_.get_vector(v);
  }
  template <class T>
  requires requires(T& v, ByteReader& r) { v.load(r); }
  void get(T& v) { v.load(r_); }
  ByteReader& r_;
};

}  // namespace stirdem
