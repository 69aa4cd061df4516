// SPDX-License-Identifier: MIT
#pragma once

// A contact's state as bytes, for checkpoints: its history, its event totals and, in a run
// with rolling resistance, its rolling history, field by field in the fixed order of their
// `fields` lists (contact_state.hpp): IEEE-754 doubles and one byte per flag, little-endian.

#include <cstddef>
#include <string>
#include <string_view>

#include "stirdem/contact/contact_state.hpp"

namespace stirdem {

// The bytes of one state (rolling: with a rolling history).
std::size_t state_bytes(bool rolling);
void append_state(std::string& out, const ContactState& st, const RollingState* rolling);
// Reads one state from `in` at `offset`, which moves past it; std::runtime_error when the bytes
// end first.
void read_state(std::string_view in, std::size_t& offset, ContactState& st, RollingState* rolling);

}  // namespace stirdem
