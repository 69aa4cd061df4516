// SPDX-License-Identifier: MIT
#include "stirdem/contact/state_io.hpp"

#include <bit>
#include <cstring>
#include <stdexcept>

namespace stirdem {

static_assert(std::endian::native == std::endian::little,
              "the state's bytes are written as the machine holds them: little-endian");

namespace {

struct Writer {
  std::string& out;
  void operator()(double v) const { out.append(reinterpret_cast<const char*>(&v), sizeof v); }
  void operator()(const Vec3& v) const { (*this)(v.x), (*this)(v.y), (*this)(v.z); }
  void operator()(bool v) const { out.push_back(v ? '\1' : '\0'); }
};

struct Reader {
  std::string_view in;
  std::size_t& at;
  void take(void* to, std::size_t n) const {
    if (at + n > in.size()) throw std::runtime_error("contact state: the bytes end early");
    std::memcpy(to, in.data() + at, n);
    at += n;
  }
  void operator()(double& v) const { take(&v, sizeof v); }
  void operator()(Vec3& v) const { (*this)(v.x), (*this)(v.y), (*this)(v.z); }
  void operator()(bool& v) const {
    char c = 0;
    take(&c, 1);
    v = c != 0;
  }
};

struct Counter {
  std::size_t& bytes;
  void operator()(double) const { bytes += sizeof(double); }
  void operator()(const Vec3&) const { bytes += 3 * sizeof(double); }
  void operator()(bool) const { bytes += 1; }
};

}  // namespace

std::size_t state_bytes(bool rolling) {
  std::size_t bytes = 0;
  const ContactState st;
  ContactState::fields(st, Counter{bytes});
  const RollingState r;
  if (rolling) RollingState::fields(r, Counter{bytes});
  return bytes;
}

void append_state(std::string& out, const ContactState& st, const RollingState* rolling) {
  ContactState::fields(st, Writer{out});
  if (rolling != nullptr) RollingState::fields(*rolling, Writer{out});
}

void read_state(std::string_view in, std::size_t& offset, ContactState& st, RollingState* rolling) {
  ContactState::fields(st, Reader{in, offset});
  if (rolling != nullptr) RollingState::fields(*rolling, Reader{in, offset});
}

}  // namespace stirdem
